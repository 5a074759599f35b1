# End-to-end tests of the `hexweb` command line (label cli).
hexweb_add_test(test_cli SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json Eigen3::Eigen
                LABELS cli)
add_dependencies(test_cli hexweb)
add_subdirectory(variants)
add_subdirectory(table)
add_subdirectory(report_html)
add_subdirectory(freecad_macro)
add_subdirectory(freecad)
add_subdirectory(unseen)
add_subdirectory(run_job)
add_subdirectory(minimal)
