# hexweb-ceres-peer (apps/bench/ceres_peer.cpp): the job's functional written directly on Ceres
# Solver (Debian libceres-dev), the peer of issues 15 and 18; built when Ceres is found.
# `bench-ceres-peer` runs it against hexweb side by side (apps/bench/bench_ceres_peer.py).
find_package(Ceres CONFIG QUIET)
if(HEXWEB_BUILD_BENCHMARKS AND Ceres_FOUND)
  add_executable(hexweb-ceres-peer ceres_peer.cpp)
  target_link_libraries(hexweb-ceres-peer PRIVATE hexweb::pipeline Ceres::ceres
                        nlohmann_json::nlohmann_json hexweb_warnings)
  set_target_properties(hexweb-ceres-peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        ${PROJECT_BINARY_DIR}/bin)
  add_custom_target(bench-ceres-peer
    COMMAND python3 ${CMAKE_CURRENT_LIST_DIR}/bench_ceres_peer.py $<TARGET_FILE:hexweb>
            $<TARGET_FILE:hexweb-ceres-peer>
    USES_TERMINAL
    COMMENT "hexweb vs a Ceres build of the same functional, same start")
  add_dependencies(bench-ceres-peer hexweb hexweb-ceres-peer)
elseif(HEXWEB_BUILD_BENCHMARKS)
  message(STATUS "Ceres not found: no hexweb-ceres-peer (Debian: libceres-dev)")
endif()
