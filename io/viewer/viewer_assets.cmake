# The viewer of report.html (issue 7): three.js from the npm package that
# scripts/install-viewer-deps.sh installs, and the files of io/viewer/, inlined at build time
# into one generated source (nothing is downloaded here). Included from io/sources.cmake;
# appends the generated source to HEXWEB_IO_HTML_SOURCES.
set(HEXWEB_NPM_MODULES "${PROJECT_SOURCE_DIR}/.deps/npm/node_modules"
    CACHE PATH "node_modules folder filled by scripts/install-viewer-deps.sh")
set(_hexweb_three "${HEXWEB_NPM_MODULES}/three")
# ES modules in dependency order, name=file; the page rewrites imports by these names.
set(_hexweb_viewer_modules
    "three=${_hexweb_three}/build/three.module.min.js"
    "LineSegmentsGeometry.js=${_hexweb_three}/examples/jsm/lines/LineSegmentsGeometry.js"
    "LineMaterial.js=${_hexweb_three}/examples/jsm/lines/LineMaterial.js"
    "LineSegments2.js=${_hexweb_three}/examples/jsm/lines/LineSegments2.js"
    "OrbitControls.js=${_hexweb_three}/examples/jsm/controls/OrbitControls.js"
    "viewer.js=${CMAKE_CURRENT_LIST_DIR}/viewer.js")
set(_hexweb_viewer_files ${CMAKE_CURRENT_LIST_DIR}/report_template.html
    ${CMAKE_CURRENT_LIST_DIR}/viewer.css ${CMAKE_CURRENT_LIST_DIR}/embed_assets.cmake)
foreach(m ${_hexweb_viewer_modules})
  string(REGEX REPLACE "^[^=]*=" "" f "${m}")
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "report.html viewer: ${f} is missing. Run `bash scripts/install-viewer-deps.sh` "
                        "(npm install of three.js into .deps/npm), then configure again.")
  endif()
  list(APPEND _hexweb_viewer_files "${f}")
endforeach()
string(REPLACE ";" "|" _hexweb_viewer_arg "${_hexweb_viewer_modules}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp
  COMMAND ${CMAKE_COMMAND} "-DMODULES=${_hexweb_viewer_arg}"
          -DTEMPLATE=${CMAKE_CURRENT_LIST_DIR}/report_template.html
          -DSTYLE=${CMAKE_CURRENT_LIST_DIR}/viewer.css
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp
          -P ${CMAKE_CURRENT_LIST_DIR}/embed_assets.cmake
  DEPENDS ${_hexweb_viewer_files}
  COMMENT "Inlining three.js and the report.html viewer"
  VERBATIM)
list(APPEND HEXWEB_IO_HTML_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
# hexweb-render: PNG stills of a report.html. The same layout in the build tree and an install
# prefix: bin/hexweb-render finds ../share/hexweb/render/render_still.mjs and node_modules there.
configure_file(${CMAKE_CURRENT_LIST_DIR}/hexweb-render ${PROJECT_BINARY_DIR}/bin/hexweb-render
               COPYONLY)
configure_file(${CMAKE_CURRENT_LIST_DIR}/render_still.mjs
               ${PROJECT_BINARY_DIR}/share/hexweb/render/render_still.mjs COPYONLY)
if(EXISTS ${HEXWEB_NPM_MODULES}/playwright-core
   AND NOT EXISTS ${PROJECT_BINARY_DIR}/share/hexweb/render/node_modules)
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/hexweb/render/node_modules)
  file(CREATE_LINK ${HEXWEB_NPM_MODULES}/playwright-core
       ${PROJECT_BINARY_DIR}/share/hexweb/render/node_modules/playwright-core SYMBOLIC)
endif()
install(PROGRAMS ${CMAKE_CURRENT_LIST_DIR}/hexweb-render DESTINATION bin)
install(FILES ${CMAKE_CURRENT_LIST_DIR}/render_still.mjs DESTINATION share/hexweb/render)
if(EXISTS ${HEXWEB_NPM_MODULES}/playwright-core)
  install(DIRECTORY ${HEXWEB_NPM_MODULES}/playwright-core
          DESTINATION share/hexweb/render/node_modules USE_SOURCE_PERMISSIONS)
endif()
