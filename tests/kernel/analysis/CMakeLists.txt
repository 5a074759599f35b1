hexweb_add_test(test_analysis SOURCES analysis_test.cpp LIBS hexweb_analysis)
