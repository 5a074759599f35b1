hexweb_add_test(test_reference
  SOURCES reference_test.cpp reference_io_test.cpp guided_sweep_test.cpp
  LIBS hexweb_reference hexweb::io)
