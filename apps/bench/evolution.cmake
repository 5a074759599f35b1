# `cmake --build build --target bench-evolution`: the web evolution jobs (paper Fig. 15, the
# untuned three-guide job) through `hexweb run` (apps/bench/bench_evolution.sh); medians of 5.
add_custom_target(bench-evolution
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/bench_evolution.sh $<TARGET_FILE:hexweb>
  USES_TERMINAL
  COMMENT "hexweb run: web evolution (Fig. 15)")
add_dependencies(bench-evolution hexweb)
