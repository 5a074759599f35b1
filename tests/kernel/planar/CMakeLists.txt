hexweb_add_test(test_planar SOURCES planar_test.cpp triviality_test.cpp LIBS hexweb_planar)
