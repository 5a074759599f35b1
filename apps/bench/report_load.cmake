# `cmake --build build --target bench-report-load`: load time of a 13k-vertex report.html in
# headless Chromium (issue 7's 2 s budget; issue 17: measured and reported here, never asserted
# in a test). apps/bench/bench_report_load.sh runs the browser test's 13k job
# (tests/apps/report_html/web_13k_job.json) with `hexweb run`, then loads its report.html
# BENCH_LOADS times (default 7) and prints every time and the median. Needs node, Chromium and
# playwright-core (scripts/install-deps.sh).
add_custom_target(bench-report-load
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/bench_report_load.sh $<TARGET_FILE:hexweb>
          ${PROJECT_BINARY_DIR}/bench-report-load
  USES_TERMINAL
  COMMENT "report.html of a 13k-vertex web: median load time in headless Chromium")
add_dependencies(bench-report-load hexweb)
