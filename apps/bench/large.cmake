# `cmake --build build --target bench-large`: the bundled 100k-vertex planar job
# (models/jobs/tower_top_planar_100k.json) through `hexweb run` (apps/bench/bench_large.sh);
# medians of 5, about 2.5 min. BENCH_FORMER=1 adds the former solver default.
add_custom_target(bench-large
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/bench_large.sh $<TARGET_FILE:hexweb>
  USES_TERMINAL
  COMMENT "hexweb run: the 100k-vertex planar web on the tower top")
add_dependencies(bench-large hexweb)
