#!/usr/bin/env bash
# Benchmark of the defaults (issue 11): untuned 8,000-vertex geodesic jobs through a closed
# non-planar curve, written as a user writes them from io/README.md (properties, weights, the
# fairing and the curve; no solver, init, margin or boundary mode). Each job runs
# BENCH_REPS times (default 5) as `hexweb run`; prints the median wall time, the median solve
# time and the figures (target: wall <= 5 s, max kappa_g <= 0.05 relative).
#   bench_untuned.sh HEXWEB
set -euo pipefail
hexweb=$(readlink -f "${1:?usage: bench_untuned.sh HEXWEB}")
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/hexweb-bench-untuned.XXXXXX")
trap 'rm -rf "$work"' EXIT
reps=${BENCH_REPS:-5}
source "$(dirname "$0")/run_medians.sh"
# A curve nobody tuned for: a rim 26 m across, going up and down 2.5 m twice around.
python3 - "$work/curve-rim.json" <<'PY'
import json, math, sys
pts = [[13 * math.cos(t), 13 * math.sin(t), 2.5 * math.sin(2 * t)]
       for t in (2 * math.pi * k / 400 for k in range(400))]
json.dump({"closed": True, "points": pts}, open(sys.argv[1], "w"))
PY
job() {  # job NAME CURVE
  cat >"$work/$1.json" <<JOB
{ "format": "hexweb-job/1", "name": "$1",
  "reference": { "boundary": "$2" },
  "lattice": { "vertices": 8000 },
  "properties": [ { "family": 1, "property": "geodesic", "weight": 8e-5 },
                  { "family": 2, "property": "geodesic", "weight": 8e-5 },
                  { "family": 3, "property": "geodesic", "weight": 8e-5 } ],
  "fairing": [ { "family": [1, 2, 3], "order": 2, "weight": 1 } ],
  "boundary": { "weight": 1 } }
JOB
}
job fig07-curve "$src/models/surfaces/fig07_boundary.json"
job rim "$work/curve-rim.json"
echo "machine: $(nproc) cores, $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1), load $(cut -d' ' -f1 /proc/loadavg)"
printf '%-12s %6s %10s %10s %11s %10s %10s %6s\n' job '#V' 'wall [s]' 'solve [s]' 'max kappa_g' 'fair II' 'm_bdry' iters
for name in fig07-curve rim; do
  run_medians "$hexweb" "$work/$name.json" "$work/out" "$reps"
  python3 - "$work/out/quality.json" "$name" "$median_wall" "$median_solve" <<'PY'
import json, sys
q = json.load(open(sys.argv[1])); f = q["figures"]
print("%-12s %6d %10.2f %10.2f %11.4g %10.3g %10.3g %6d" % (sys.argv[2], q["vertices"],
      float(sys.argv[3]), float(sys.argv[4]), f["max_kappa_g"]["relative"],
      f["fairness_ii"]["relative"], f["boundary"]["relative"], q["solver"]["iterations"]))
PY
done
