hexweb_add_test(test_terms SOURCES terms_test.cpp LIBS hexweb_terms hexweb_reference)
