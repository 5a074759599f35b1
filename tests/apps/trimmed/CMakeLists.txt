# A trimming job's deliverable (label cli): web.json, the STEP export, report.html and the
# figures are those of the web trimmed to the boundary curve; web-untrimmed.json keeps the rest.
hexweb_add_test(test_trimmed_export SOURCES trimmed_export_test.cpp
                LIBS hexweb::io hexweb::kernel nlohmann_json::nlohmann_json LABELS cli)
add_dependencies(test_trimmed_export hexweb)
