# Issue 11, item 4: minimal jobs (properties, weights, reference; nothing else) on closed-form
# references the code was never tuned on, one table row each, checked against the Fig. 11 row of
# their kind (label minimal). Writes minimal_table.md here. Not through hexweb_add_test: that
# function has no way to pass the long TIMEOUT the whole table needs.
add_executable(test_minimal minimal_test.cpp)
target_link_libraries(test_minimal PRIVATE nlohmann_json::nlohmann_json Eigen3::Eigen
                      hexweb::deps::occt GTest::gtest GTest::gtest_main hexweb_warnings)
target_compile_definitions(test_minimal PRIVATE
  HEXWEB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HEXWEB_BINARY_DIR="${PROJECT_BINARY_DIR}"
  HEXWEB_MINIMAL_TABLE="${CMAKE_CURRENT_BINARY_DIR}/minimal_table.md")
add_dependencies(test_minimal hexweb)
gtest_discover_tests(test_minimal DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS minimal TIMEOUT 3600)
target_include_directories(test_minimal PRIVATE ${PROJECT_SOURCE_DIR})
