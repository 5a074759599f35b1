# GoogleTest executables mirroring kernel/, io/ and apps/: tests/<dir>/<area>/CMakeLists.txt.
include(GoogleTest)
function(hexweb_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main hexweb_warnings)
  target_compile_definitions(${name} PRIVATE
    HEXWEB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HEXWEB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()
foreach(dir kernel/lattice kernel/terms kernel/solve kernel/reference kernel/analysis
            kernel/planar kernel/deform io apps fuzz sanitizers)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
