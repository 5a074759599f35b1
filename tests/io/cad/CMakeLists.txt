hexweb_add_test(test_cad SOURCES cad_test.cpp LIBS hexweb::io)
# Repetition classes (issue 13, part 2); runs bin/hexweb for the file tests.
hexweb_add_test(test_cad_repetition SOURCES repetition_test.cpp LIBS hexweb::io)
add_dependencies(test_cad_repetition hexweb)
