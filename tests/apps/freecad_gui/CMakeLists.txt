# The FreeCAD macro in FreeCAD 0.20's real window under Xvfb (issue 14 part 3, label freecad):
# the dialog driven, hexweb run as the macro's child process, the imported group checked, and a
# screenshot kept as ${CMAKE_CURRENT_BINARY_DIR}/freecad_gui.png. Always registered: without
# freecad or xvfb-run, run_freecad_gui.sh prints what is missing and exits 77 (ctest: skipped);
# under HEXWEB_REQUIRE_TEST_TOOLS (scripts/test.sh, CI) it fails instead.
add_test(NAME freecad_gui
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_freecad_gui.sh $<TARGET_FILE:hexweb>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(freecad_gui PROPERTIES LABELS freecad TIMEOUT 240 SKIP_RETURN_CODE 77)
