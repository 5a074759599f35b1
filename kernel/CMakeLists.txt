# hexweb::kernel — geometry and optimization; knows no file format.
# Each area is a static library hexweb_<area> defined in its own CMakeLists.txt (so that the
# areas build and test independently); hexweb::kernel links them all.
add_library(hexweb_kernel INTERFACE)
add_library(hexweb::kernel ALIAS hexweb_kernel)

# hexweb_kernel_area(NAME SOURCES ... DEPS ...): one area library.
function(hexweb_kernel_area name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(hexweb_${name} STATIC ${A_SOURCES})
  target_include_directories(hexweb_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(hexweb_${name} PUBLIC Eigen3::Eigen ${A_DEPS}
                        PRIVATE hexweb_warnings ${A_PRIVATE_DEPS})
  set_target_properties(hexweb_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(hexweb_kernel INTERFACE hexweb_${name})
endfunction()

foreach(area lattice terms solve reference analysis planar deform)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
