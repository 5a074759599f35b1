hexweb_add_test(test_deform SOURCES deform_test.cpp LIBS hexweb_deform)
target_include_directories(test_deform PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../planar)
# The Gauss-Newton SQP against SLSQP on the bundled Fig. 12 setups (reads models/planar).
hexweb_add_test(test_deform_fig12 SOURCES fig12_result_test.cpp LIBS hexweb_deform hexweb_io)
