# report.html in headless Chromium (issue 7, label browser): finished runs of the bundled Fig. 6
# job and of a 13k-vertex web, loaded through playwright-core (scripts/install-viewer-deps.sh)
# in Debian's chromium; PNG stills through bin/hexweb-render.
add_executable(report_html_run report_html_run.cpp)
target_link_libraries(report_html_run PRIVATE hexweb_app hexweb_warnings)
# Not REQUIRED: without node (or Chromium, or playwright-core) report_html.browser is still
# registered and ctest reports it as skipped, with the reason in its output (exit code 77 of
# run_node_test.sh or report_html_test.mjs). scripts/install-deps.sh installs all three.
find_program(HEXWEB_NODE node)
set(runs ${CMAKE_CURRENT_BINARY_DIR}/runs)
add_test(NAME report_html.run_fig06
         COMMAND report_html_run ${PROJECT_SOURCE_DIR}/models/jobs/fig06_planar_web.json
                 ${runs}/fig06)
add_test(NAME report_html.run_13k
         COMMAND report_html_run ${CMAKE_CURRENT_SOURCE_DIR}/web_13k_job.json ${runs}/web13k)
set_tests_properties(report_html.run_fig06 report_html.run_13k PROPERTIES
                     FIXTURES_SETUP report_html_runs LABELS browser TIMEOUT 300)
add_test(NAME report_html.browser
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_node_test.sh "${HEXWEB_NODE}"
                 ${CMAKE_CURRENT_SOURCE_DIR}/report_html_test.mjs)
set_tests_properties(report_html.browser PROPERTIES
  FIXTURES_REQUIRED report_html_runs LABELS browser TIMEOUT 600 SKIP_RETURN_CODE 77
  ENVIRONMENT "HEXWEB_NPM_MODULES=${HEXWEB_NPM_MODULES};HEXWEB_RUNS=${runs};HEXWEB_RENDER=${PROJECT_BINARY_DIR}/bin/hexweb-render;HEXWEB_SHOTS=${CMAKE_CURRENT_BINARY_DIR}/shots")
