# Web evolution from a base curve and guide curves (paper Fig. 15, issue 13 part 3) through the
# `hexweb` binary (label cli): the bundled Fig. 15 job and an untuned one with three guides,
# measured by the test oracles from web.json; bad inputs exit 2 naming the field.
hexweb_add_test(test_evolution_cli SOURCES evolution_cli_test.cpp
                LIBS nlohmann_json::nlohmann_json Eigen3::Eigen LABELS cli)
add_dependencies(test_evolution_cli hexweb)
target_include_directories(test_evolution_cli PRIVATE ${PROJECT_SOURCE_DIR})
