cmake_minimum_required(VERSION 3.20)
project(hexweb VERSION 0.1.0 LANGUAGES CXX)

option(HEXWEB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HEXWEB_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(HEXWEB_BUILD_PYTHON "Build the Python module hexweb (pybind11-dev, python3-dev)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries also go into the Python module (apps/python), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HexwebDependencies)
include(HexwebSanitizers)

add_subdirectory(kernel)
add_subdirectory(io)
add_subdirectory(apps)

# The bundled models (jobs, planar webs, sweeps, surfaces) for the examples of README.md.
install(DIRECTORY models/ DESTINATION share/hexweb/models PATTERN "*.py" EXCLUDE)
install(FILES README.md DESTINATION share/doc/hexweb)
install(CODE "message(STATUS \"hexweb installed: \${CMAKE_INSTALL_PREFIX}/bin/hexweb and \
bin/hexweb-render (assets in share/hexweb/render), FreeCAD macro in share/hexweb/freecad \
(copy both files into FreeCAD's macro folder), examples in share/hexweb/models\")")
if(HEXWEB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
