hexweb_add_test(test_io_job
  SOURCES job_test.cpp web_io_test.cpp output_dir_test.cpp
  LIBS hexweb::io)
hexweb_add_test(test_io_report SOURCES report_test.cpp LIBS hexweb::io)
add_subdirectory(cad)
add_subdirectory(pipeline)
