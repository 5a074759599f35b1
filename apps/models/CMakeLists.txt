# hexweb-make-models: writes the bundled reference surfaces of models/surfaces/.
add_executable(hexweb-make-models make_models.cpp)
target_link_libraries(hexweb-make-models PRIVATE hexweb::deps::occt hexweb_warnings)
