# hexweb::io — job files, mesh and CAD files, reports. Includes kernel/, never apps/.
# Sources are listed in sources.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)
add_library(hexweb_io STATIC ${HEXWEB_IO_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/io.cpp)
add_library(hexweb::io ALIAS hexweb_io)
target_include_directories(hexweb_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hexweb_io PUBLIC hexweb::kernel nlohmann_json::nlohmann_json
                      PRIVATE hexweb_warnings)
# The pipeline library on top of io/ (its own target: io/ itself never runs a solve).
add_subdirectory(pipeline)
