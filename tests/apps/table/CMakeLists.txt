# `hexweb table` end to end (label cli): the real binary on a two-row Fig. 11 manifest.
hexweb_add_test(test_table SOURCES table_test.cpp LIBS nlohmann_json::nlohmann_json LABELS cli)
add_dependencies(test_table hexweb)
