# `cmake --build build --target bench-solver-paths`: the planar dome web from the closest start
# (the case of the Ceres comparison), default and truncated solver paths, to planarity 1e-5 and
# to convergence (apps/bench/bench_solver_paths.sh); medians of 3. BENCH_SIZES adds 80000.
add_custom_target(bench-solver-paths
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/bench_solver_paths.sh $<TARGET_FILE:hexweb>
  USES_TERMINAL
  COMMENT "hexweb run: planar dome web, default vs truncated steps")
add_dependencies(bench-solver-paths hexweb)
