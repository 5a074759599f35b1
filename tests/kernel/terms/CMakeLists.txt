hexweb_add_test(test_terms SOURCES terms_test.cpp geodesic_circular_test.cpp
                LIBS hexweb_terms hexweb_reference hexweb_analysis)
