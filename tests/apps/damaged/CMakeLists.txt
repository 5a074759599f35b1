# Damaged and unusual reference files through `hexweb run` (issue 12): each is refused with exit 2,
# a message naming the file, and no output folder, within seconds (label cli).
hexweb_add_test(test_damaged SOURCES damaged_test.cpp LIBS nlohmann_json::nlohmann_json LABELS cli)
add_dependencies(test_damaged hexweb)
