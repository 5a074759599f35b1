# hexweb-bench-export: fabrication export benchmark (issue 5). Included by the lead from
# apps/bench/CMakeLists.txt (or apps/CMakeLists.txt); compiles the export command itself.
if(HEXWEB_BUILD_BENCHMARKS)
  add_executable(hexweb-bench-export ${CMAKE_CURRENT_LIST_DIR}/bench_export.cpp
                 ${PROJECT_SOURCE_DIR}/apps/hexweb/export_command.cpp)
  target_include_directories(hexweb-bench-export PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(hexweb-bench-export PRIVATE hexweb::io hexweb_warnings)
  set_target_properties(hexweb-bench-export PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        ${PROJECT_BINARY_DIR}/bin)
endif()
