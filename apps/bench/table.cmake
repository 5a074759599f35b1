# `cmake --build build --target bench-table`: the paper's Fig. 11 table (models/fig11.json), every
# row run 5 times by `hexweb table`; prints FIG11.md with the median times and the speed-ups.
add_custom_target(bench-table
  COMMAND $<TARGET_FILE:hexweb> table ${PROJECT_SOURCE_DIR}/models/fig11.json
          -o ${PROJECT_BINARY_DIR}/bench-table --repeat 5
  USES_TERMINAL
  COMMENT "hexweb table models/fig11.json --repeat 5")
add_dependencies(bench-table hexweb)
