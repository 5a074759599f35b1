hexweb_add_test(test_deform SOURCES deform_test.cpp LIBS hexweb_deform)
target_include_directories(test_deform PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../planar)
