# `hexweb deform --drag`, the interactive loop (issue 15): answers, warm starts, bad lines (cli).
hexweb_add_test(test_deform_drag SOURCES deform_drag_test.cpp LIBS nlohmann_json::nlohmann_json
                LABELS cli)
add_dependencies(test_deform_drag hexweb)
