# hexweb-bench-repetition: repetition classes of a 13k-vertex export (issue 13, part 2),
# included from apps/bench/CMakeLists.txt.
if(HEXWEB_BUILD_BENCHMARKS)
  add_executable(hexweb-bench-repetition ${CMAKE_CURRENT_LIST_DIR}/bench_repetition.cpp)
  target_link_libraries(hexweb-bench-repetition PRIVATE hexweb_app hexweb_warnings)
  set_target_properties(hexweb-bench-repetition PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        ${PROJECT_BINARY_DIR}/bin)
endif()
