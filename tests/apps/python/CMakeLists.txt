# The Python module's pytest suite (label python; issue 14 part 2), when the module is built.
if(TARGET hexweb_python)
  add_test(NAME python_module
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_hexweb.py)
  set_tests_properties(python_module PROPERTIES
    LABELS python TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HEXWEB_SOURCE_DIR=${PROJECT_SOURCE_DIR};HEXWEB_BIN=$<TARGET_FILE:hexweb>")
endif()
