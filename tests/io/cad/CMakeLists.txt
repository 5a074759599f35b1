hexweb_add_test(test_cad SOURCES cad_test.cpp LIBS hexweb::io)
