# The FreeCAD macro's module (apps/freecad/hexweb_freecad.py) in real headless FreeCAD 0.20,
# with the built hexweb (label freecad).
find_program(HEXWEB_FREECAD_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(HEXWEB_FREECAD_PYTHON AND EXISTS /usr/lib/freecad-python3/lib/FreeCAD.so)
  add_test(NAME freecad_macro
           COMMAND ${HEXWEB_FREECAD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_freecad_macro.py
                   --hexweb $<TARGET_FILE:hexweb> --source ${PROJECT_SOURCE_DIR})
  set_tests_properties(freecad_macro PROPERTIES LABELS freecad TIMEOUT 300
                       ENVIRONMENT "HOME=${CMAKE_CURRENT_BINARY_DIR}")
else()
  message(STATUS "FreeCAD 0.20 Python module not found: test freecad_macro skipped")
endif()
