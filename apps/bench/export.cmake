# hexweb-bench-export: fabrication export benchmark (issue 5), included from
# apps/bench/CMakeLists.txt.
if(HEXWEB_BUILD_BENCHMARKS)
  add_executable(hexweb-bench-export ${CMAKE_CURRENT_LIST_DIR}/bench_export.cpp)
  target_link_libraries(hexweb-bench-export PRIVATE hexweb_app hexweb_warnings)
  set_target_properties(hexweb-bench-export PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        ${PROJECT_BINARY_DIR}/bin)
endif()
