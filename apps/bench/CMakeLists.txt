# Benchmarks (Google Benchmark; medians over repetitions, not tests).
if(HEXWEB_BUILD_BENCHMARKS)
  # hexweb-bench-planar: one deformation solve per Fig. 12 setup (models/planar/fig13_*),
  # and sampling + writing a 100x100 continuous planar web.
  add_executable(hexweb-bench-planar bench_planar.cpp)
  target_link_libraries(hexweb-bench-planar PRIVATE hexweb::io hexweb_deform benchmark::benchmark
                        hexweb_warnings)
  target_compile_definitions(hexweb-bench-planar PRIVATE HEXWEB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(hexweb-bench-planar PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        ${PROJECT_BINARY_DIR}/bin)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/export.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/repetition.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/variants.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/table.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/untuned.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/report_load.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/evolution.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/solver_paths.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/large.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/ceres_peer.cmake)
