hexweb_add_test(test_solve SOURCES solve_test.cpp LIBS hexweb_solve hexweb_terms)
