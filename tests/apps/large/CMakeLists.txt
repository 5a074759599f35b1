# The bundled 100k-vertex job (issue 15, item 2; label large, about 30 s; not in the sanitizer
# stage, which runs the unit, cli and fuzz labels).
hexweb_add_test(test_large SOURCES large_test.cpp LIBS nlohmann_json::nlohmann_json Eigen3::Eigen
                LABELS large)
add_dependencies(test_large hexweb)
target_include_directories(test_large PRIVATE ${PROJECT_SOURCE_DIR})
