# End-to-end tests of the `hexweb` command line (label cli).
hexweb_add_test(test_cli SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json Eigen3::Eigen
                LABELS cli)
add_dependencies(test_cli hexweb)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR})  # tests/oracles.h
add_subdirectory(variants)
add_subdirectory(table)
add_subdirectory(report_html)
add_subdirectory(freecad_macro)
add_subdirectory(freecad)
add_subdirectory(freecad_gui)
add_subdirectory(unseen)
add_subdirectory(minimal)
add_subdirectory(trimmed)
add_subdirectory(damaged)
add_subdirectory(web_properties)
add_subdirectory(deform_drag)
add_subdirectory(evolution)
add_subdirectory(iges_names)
add_subdirectory(ceres_peer)
add_subdirectory(large)
# README.md's "Using it" block, run as it stands (label cli).
add_test(NAME readme_commands COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.sh
                                      ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# The README's commands run the bundled jobs at full size: minutes under the sanitizers.
if(HEXWEB_SANITIZE)
  set_tests_properties(readme_commands PROPERTIES LABELS cli TIMEOUT 2400)
else()
  set_tests_properties(readme_commands PROPERTIES LABELS cli TIMEOUT 300)
endif()
# cmake --install into a temporary prefix and the installed copy run from there (label cli).
add_test(NAME install_prefix COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
                                     ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR})
set_tests_properties(install_prefix PROPERTIES LABELS cli TIMEOUT 300)
add_subdirectory(python)
