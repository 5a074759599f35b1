# Issue 13's polyline properties through the `hexweb` binary (label cli): the local planarity
# functional (planar "form": "local") and congruence to a master curve ("congruent").
hexweb_add_test(test_local_planar_cli SOURCES local_planar_cli_test.cpp
                LIBS nlohmann_json::nlohmann_json Eigen3::Eigen LABELS cli)
add_dependencies(test_local_planar_cli hexweb)
hexweb_add_test(test_congruent_cli SOURCES congruent_cli_test.cpp
                LIBS nlohmann_json::nlohmann_json Eigen3::Eigen LABELS cli)
add_dependencies(test_congruent_cli hexweb)
