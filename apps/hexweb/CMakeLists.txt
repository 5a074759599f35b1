# hexweb_app: the CLI's subcommands over the pipeline library (io/pipeline, hexweb::pipeline).
set(HEXWEB_APP_SOURCES commands.cpp planar_commands.cpp variants_command.cpp
    export_command.cpp table_command.cpp)
add_library(hexweb_app STATIC ${HEXWEB_APP_SOURCES})
target_include_directories(hexweb_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hexweb_app PUBLIC hexweb::pipeline hexweb::io hexweb::kernel
                      PRIVATE hexweb_warnings)

add_executable(hexweb main.cpp)
target_link_libraries(hexweb PRIVATE hexweb_app CLI11::CLI11 hexweb_warnings)
set_target_properties(hexweb PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS hexweb RUNTIME DESTINATION bin)
