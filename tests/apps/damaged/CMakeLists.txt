# Damaged and unusual reference files through `hexweb run` (issue 12): each is refused with exit 2,
# a message naming the file, and no output folder, within seconds (label cli).
hexweb_add_test(test_damaged SOURCES damaged_test.cpp LIBS nlohmann_json::nlohmann_json LABELS cli)
add_dependencies(test_damaged hexweb)

# The FreeCAD macro's reads of damaged output folders (label freecad; Debian's FreeCAD 0.20;
# skipped with the reason when FreeCAD is missing, see tests/apps/freecad/run_freecad.sh).
add_test(NAME freecad_damaged_reads
         COMMAND sh ${PROJECT_SOURCE_DIR}/tests/apps/freecad/run_freecad.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/freecad_damaged_reads.py
                 --hexweb $<TARGET_FILE:hexweb> --source ${PROJECT_SOURCE_DIR})
set_tests_properties(freecad_damaged_reads PROPERTIES LABELS freecad TIMEOUT 300
                     SKIP_RETURN_CODE 77 ENVIRONMENT "HOME=${CMAKE_CURRENT_BINARY_DIR}")
