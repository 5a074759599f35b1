# `hexweb variants` end to end (label cli). hexweb_variants_cli is the variants command behind the
# same arguments as `hexweb variants`, so that the command is tested on its own; its children
# are the real `hexweb run` (HEXWEB_BIN).
add_executable(hexweb_variants_cli variants_cli.cpp
                                   ${PROJECT_SOURCE_DIR}/apps/hexweb/variants_command.cpp)
target_link_libraries(hexweb_variants_cli PRIVATE hexweb::io CLI11::CLI11 hexweb_warnings)
hexweb_add_test(test_variants SOURCES variants_test.cpp
                LIBS hexweb::io nlohmann_json::nlohmann_json LABELS cli)
target_compile_definitions(test_variants PRIVATE
                           HEXWEB_VARIANTS_CLI="$<TARGET_FILE:hexweb_variants_cli>")
add_dependencies(test_variants hexweb hexweb_variants_cli)
hexweb_add_test(test_sweep SOURCES sweep_test.cpp LIBS hexweb::io)
