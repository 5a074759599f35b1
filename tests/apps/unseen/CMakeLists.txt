# Fig. 11 row jobs, copied unchanged but for the reference, on boundary curves and surfaces the
# project never bundled (label cli): the real binary, figures recomputed from web.json.
hexweb_add_test(test_unseen SOURCES unseen_test.cpp
                LIBS nlohmann_json::nlohmann_json Eigen3::Eigen LABELS cli)
add_dependencies(test_unseen hexweb)
target_include_directories(test_unseen PRIVATE ${PROJECT_SOURCE_DIR})
