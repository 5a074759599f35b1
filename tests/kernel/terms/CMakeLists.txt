hexweb_add_test(test_terms SOURCES terms_test.cpp geodesic_circular_test.cpp
                LIBS hexweb_terms hexweb_reference hexweb_analysis)
hexweb_add_test(test_jacobian_check SOURCES jacobian_check_test.cpp LIBS hexweb_solve)
hexweb_add_test(test_curve_on_web SOURCES curve_on_web_test.cpp
                LIBS hexweb_terms hexweb_reference hexweb_lattice)
hexweb_add_test(test_local_planar SOURCES local_planar_test.cpp
                LIBS hexweb_terms hexweb_analysis)
hexweb_add_test(test_congruent SOURCES congruent_test.cpp
                LIBS hexweb_terms hexweb_reference hexweb_lattice)
