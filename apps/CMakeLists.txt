foreach(dir hexweb bench models python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# hexweb-bench: the main job's benchmark (medians; not a test).
if(HEXWEB_BUILD_BENCHMARKS)
  add_executable(hexweb-bench bench/bench_run.cpp)
  target_link_libraries(hexweb-bench PRIVATE hexweb_app hexweb_warnings)
  target_compile_definitions(hexweb-bench PRIVATE HEXWEB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(hexweb-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()

# The FreeCAD macro (copy HexWeb.FCMacro and hexweb_freecad.py into FreeCAD's macro folder).
install(FILES freecad/HexWeb.FCMacro freecad/hexweb_freecad.py freecad/README.md
        DESTINATION share/hexweb/freecad)
