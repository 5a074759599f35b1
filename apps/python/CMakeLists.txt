# The Python module `hexweb` (pybind11, Debian's python3): src/hexweb/__init__.py over _core, the
# pipeline library. Built into ${PROJECT_BINARY_DIR}/python (PYTHONPATH=build/python), installed
# into lib/python3.X/dist-packages (HEXWEB_PYTHON_INSTALL_DIR), which Debian's python3 searches
# under /usr/local.
if(NOT HEXWEB_BUILD_PYTHON)
  return()
endif()
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Debian's python3 (the module's Python)")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "hexweb: no Python module (needs python3-dev and pybind11-dev: "
                 "scripts/install-deps.sh installs them)")
  return()
endif()
set(HEXWEB_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where cmake --install puts the hexweb Python package (relative to the prefix)")

pybind11_add_module(hexweb_python MODULE NO_EXTRAS hexweb_core.cpp)  # no LTO: a quick link
target_link_libraries(hexweb_python PRIVATE hexweb::pipeline ${CMAKE_DL_LIBS} hexweb_warnings)
set_target_properties(hexweb_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/hexweb)
# The package's Python part beside _core (copied on every build, when it changed).
add_custom_target(hexweb_python_files ALL
                  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/python/hexweb
                  COMMAND ${CMAKE_COMMAND} -E copy_if_different
                          ${CMAKE_CURRENT_SOURCE_DIR}/src/hexweb/__init__.py
                          ${PROJECT_BINARY_DIR}/python/hexweb/__init__.py)
add_dependencies(hexweb_python hexweb_python_files)
install(TARGETS hexweb_python LIBRARY DESTINATION ${HEXWEB_PYTHON_INSTALL_DIR}/hexweb)
install(FILES src/hexweb/__init__.py DESTINATION ${HEXWEB_PYTHON_INSTALL_DIR}/hexweb)
install(FILES sweep.py README.md DESTINATION share/hexweb/python)
# `cmake --build build --target bench-python`: four variants in a thread pool against one
# (apps/bench/bench_python_threads.py; medians).
add_custom_target(bench-python
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
          ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/apps/bench/bench_python_threads.py
  USES_TERMINAL
  COMMENT "hexweb Python module: variants in a thread pool")
add_dependencies(bench-python hexweb_python)
