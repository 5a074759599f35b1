# `cmake --build build --target bench-variants`: the 16-variant sweep of a 2k-vertex job with
# -j 2 against -j 1 (apps/bench/bench_variants.sh), with `hexweb variants`.
add_custom_target(bench-variants
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/bench_variants.sh $<TARGET_FILE:hexweb>
  USES_TERMINAL
  COMMENT "hexweb variants: -j 2 against -j 1")
add_dependencies(bench-variants hexweb)
