# FreeCAD opens what `hexweb export` writes (issue 5): label "freecad".
# The fixture compiles the export command itself over the pipeline library.
add_executable(hexweb-export-fixture export_fixture.cpp
               ${PROJECT_SOURCE_DIR}/apps/hexweb/export_command.cpp)
target_include_directories(hexweb-export-fixture PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hexweb-export-fixture PRIVATE hexweb::pipeline hexweb_warnings)
set(_fc_dir ${CMAKE_CURRENT_BINARY_DIR}/freecad_export)
# Without FreeCAD's Python module run_freecad.sh prints what is missing and exits 77: ctest
# reports the test as skipped (scripts/install-deps.sh installs FreeCAD, so CI runs it).
add_test(NAME freecad_opens_export
         COMMAND sh -c "rm -rf '${_fc_dir}' && '$<TARGET_FILE:hexweb-export-fixture>' '${_fc_dir}' && sh '${CMAKE_CURRENT_SOURCE_DIR}/run_freecad.sh' '${CMAKE_CURRENT_SOURCE_DIR}/check_export.py' '${_fc_dir}'")
set_tests_properties(freecad_opens_export PROPERTIES LABELS freecad TIMEOUT 120
                     SKIP_RETURN_CODE 77)
