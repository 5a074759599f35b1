# The FreeCAD macro's module (apps/freecad/hexweb_freecad.py) in real headless FreeCAD 0.20,
# with the built hexweb (label freecad). Always registered: without FreeCAD's Python module
# tests/apps/freecad/run_freecad.sh prints what is missing and exits 77, which ctest reports as
# skipped (scripts/install-deps.sh installs FreeCAD, so CI runs it).
add_test(NAME freecad_macro
         COMMAND sh ${PROJECT_SOURCE_DIR}/tests/apps/freecad/run_freecad.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_freecad_macro.py
                 --hexweb $<TARGET_FILE:hexweb> --source ${PROJECT_SOURCE_DIR})
set_tests_properties(freecad_macro PROPERTIES LABELS freecad TIMEOUT 300 SKIP_RETURN_CODE 77
                     ENVIRONMENT "HOME=${CMAKE_CURRENT_BINARY_DIR}")
