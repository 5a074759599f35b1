hexweb_add_test(test_lattice SOURCES lattice_test.cpp LIBS hexweb_lattice)
