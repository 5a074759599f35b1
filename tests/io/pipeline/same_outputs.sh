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
# A job's copy in $work whose wall-clock limit cannot bind (references made absolute): a limit
# that ends the two runs at different iterations makes them differ, and the sanitizer build is
# some 60 times slower on one CPU (the fig15 evolution took more than its 120 s there).
unbounded() {  # JOB -> prints the copy's path
  python3 - "$1" "$work/$(basename "$1")" <<'PY'
import json, os, sys
src, dst = sys.argv[1:3]
j = json.load(open(src))
here = os.path.dirname(os.path.abspath(src))
ref = j.get("reference", {})
# Only the files relative to the job; keywords such as "surface-boundary" stay as they are.
def absolute(x):
    p = os.path.join(here, x)
    return p if os.path.exists(p) else x
for k, v in ref.items():
    ref[k] = absolute(v) if isinstance(v, str) else [absolute(x) for x in v]
j.setdefault("solver", {})["time_limit_s"] = 36000
json.dump(j, open(dst, "w"), indent=1)
print(dst)
PY
}
check() {  # KIND FILE
  name=$(basename "$2" .json)
  job=$2
  if [ "$1" = run ]; then job=$(unbounded "$2"); fi
  $pin "$hexweb" "$1" "$job" -o "$work/cli-$name" -q
  $pin "$lib" "$1" "$job" "$work/lib-$name"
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
