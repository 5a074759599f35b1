# io/ sources, one list per part (kept apart so that parts can be worked on independently).
set(HEXWEB_IO_JOB_SOURCES job.cpp json_reader.cpp web_io.cpp output_dir.cpp)
set(HEXWEB_IO_REFERENCE_SOURCES reference_io.cpp) # reference_io.cpp
set(HEXWEB_IO_PLANAR_SOURCES planar_file.cpp)
set(HEXWEB_IO_CAD_SOURCES cad/export_options.cpp cad/members.cpp cad/profiles.cpp cad/layout.cpp
    cad/export.cpp cad/repetition.cpp) # cad export (issue 5), repetition classes (issue 13)
set(HEXWEB_IO_REPORT_SOURCES report.cpp)
set(HEXWEB_IO_HTML_SOURCES report_html.cpp)
include(${CMAKE_CURRENT_LIST_DIR}/viewer/viewer_assets.cmake) # report.html viewer (issue 7)
set(HEXWEB_IO_SWEEP_SOURCES sweep.cpp) # sweep files (issue 6)
set(HEXWEB_IO_SOURCES ${HEXWEB_IO_JOB_SOURCES} ${HEXWEB_IO_REFERENCE_SOURCES}
    ${HEXWEB_IO_PLANAR_SOURCES} ${HEXWEB_IO_CAD_SOURCES} ${HEXWEB_IO_REPORT_SOURCES}
    ${HEXWEB_IO_SWEEP_SOURCES} ${HEXWEB_IO_HTML_SOURCES})
set(HEXWEB_IO_FIG11_SOURCES fig11_manifest.cpp) # Fig. 11 manifest of `hexweb table`
list(APPEND HEXWEB_IO_SOURCES ${HEXWEB_IO_FIG11_SOURCES})
list(APPEND HEXWEB_IO_SOURCES curve_file.cpp) # master curves of the congruent property (issue 13)
