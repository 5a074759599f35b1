# `hexweb variants` end to end (label cli): the real binary, whose children are `hexweb run`.
hexweb_add_test(test_variants SOURCES variants_test.cpp
                LIBS hexweb::io nlohmann_json::nlohmann_json LABELS cli)
add_dependencies(test_variants hexweb)
hexweb_add_test(test_sweep SOURCES sweep_test.cpp LIBS hexweb::io)
