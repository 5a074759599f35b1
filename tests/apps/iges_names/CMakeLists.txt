# web.igs opened by FreeCAD 0.20's IGES import shows every member and rib by its cut-list name
# (issue 14 part 4; label freecad). Skipped (77) without FreeCAD, failing in CI instead, as the
# other FreeCAD tests (tests/apps/freecad/run_freecad.sh).
add_test(NAME freecad_iges_names
         COMMAND sh ${PROJECT_SOURCE_DIR}/tests/apps/freecad/run_freecad.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_iges_names.py --hexweb $<TARGET_FILE:hexweb>
                 --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(freecad_iges_names PROPERTIES LABELS freecad TIMEOUT 300
                     SKIP_RETURN_CODE 77 ENVIRONMENT "HOME=${CMAKE_CURRENT_BINARY_DIR}")
