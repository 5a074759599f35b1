# `hexweb table` end to end (label cli): the real binary on a two-row Fig. 11 manifest.
hexweb_add_test(test_table SOURCES table_test.cpp LIBS nlohmann_json::nlohmann_json LABELS cli)
add_dependencies(test_table hexweb)

# The bundled Fig. 11 table (models/fig11.json): every row meets the paper (label fig11, ~10 s).
# Figures recomputed from web.json by the test oracles (tests/oracles.h).
hexweb_add_test(test_fig11 SOURCES fig11_test.cpp LIBS nlohmann_json::nlohmann_json Eigen3::Eigen
                LABELS fig11)
add_dependencies(test_fig11 hexweb)
target_include_directories(test_fig11 PRIVATE ${PROJECT_SOURCE_DIR})
