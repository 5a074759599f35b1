#!/bin/sh
# The CLI is a thin layer over the pipeline library: `hexweb run|planar|deform` and
# hexweb-pipeline-run (the library alone, the input from its text) write the same files, byte
# for byte but the measured times (same_outputs.py), on bundled models. Both run on one CPU
# (taskset): threaded reductions are not bitwise reproducible.
# usage: same_outputs.sh SOURCE_DIR HEXWEB PIPELINE_RUN WORK_DIR
set -eu
src=$1 hexweb=$2 lib=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
pin=""
if command -v taskset >/dev/null 2>&1; then pin="taskset -c 0"; fi
status=0
check() {  # KIND FILE
  name=$(basename "$2" .json)
  $pin "$hexweb" "$1" "$2" -o "$work/cli-$name" -q
  $pin "$lib" "$1" "$2" "$work/lib-$name"
  if python3 "$src/tests/io/pipeline/same_outputs.py" "$work/cli-$name" "$work/lib-$name"; then
    echo "same: $1 $name ($(ls "$work/cli-$name" | wc -l) files)"
  else
    status=1
  fi
}
cd "$src"
check run models/jobs/fig06_planar_web.json
check run models/jobs/fig07_geodesic_boundary.json
check run models/jobs/fig15_evolution.json
check planar models/planar/fig05_normal_planes.json
check planar models/planar/fig03_pencils.json
check deform models/planar/fig13_b1_euclidean.json
check deform models/planar/fig13_c2_parametric.json
exit $status
