# The CLI-level mutation test (issue 12): damaged copies of the bundled references and jobs
# through `hexweb run`; every outcome exit 0, or exit 2/3 with a message (label fuzz). 300 cases
# here (about 45 s); a longer run: tests/fuzz/cli_mutation.py build/bin/hexweb --cases 10000.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME cli_mutation
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_mutation.py
                 $<TARGET_FILE:hexweb> --cases 300 --seed 1)
set_tests_properties(cli_mutation PROPERTIES LABELS fuzz TIMEOUT 1800)
