# `cmake --build build --target bench-untuned`: untuned 8k-vertex geodesic jobs through a closed
# curve with the program's defaults (apps/bench/bench_untuned.sh); medians of 5 runs.
add_custom_target(bench-untuned
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/bench_untuned.sh $<TARGET_FILE:hexweb>
  USES_TERMINAL
  COMMENT "hexweb run: untuned 8k geodesic jobs, defaults only")
add_dependencies(bench-untuned hexweb)
