#!/usr/bin/env bash
# Benchmark of the web evolution (paper Fig. 15, issue 13 part 3): the bundled job
# models/jobs/fig15_evolution.json and the untuned three-guide job of the tests
# (tests/apps/evolution/trefoil_job.json), each run BENCH_REPS times (default 5) as
# `hexweb run`; prints the median wall time, the median solve time (levels included) and the
# figures (targets for Fig. 15: wall <= 5 s, max kappa_g <= 0.1, m_planar of the horizontal rings
# and m_guides <= 1e-3, relative).
#   bench_evolution.sh HEXWEB
set -euo pipefail
hexweb=$(readlink -f "${1:?usage: bench_evolution.sh HEXWEB}")
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/hexweb-bench-evolution.XXXXXX")
trap 'rm -rf "$work"' EXIT
reps=${BENCH_REPS:-5}
source "$(dirname "$0")/run_medians.sh"
echo "machine: $(nproc) cores, $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1), load $(cut -d' ' -f1 /proc/loadavg)"
printf '%-10s %6s %9s %9s %11s %9s %9s %9s %9s %6s\n' job '#V' 'wall [s]' 'solve [s]' \
  'max kappa_g' 'm_planar' 'm_guides' 'm_bdry' 'start kg' iters
for job in "$src/models/jobs/fig15_evolution.json" "$src/tests/apps/evolution/trefoil_job.json"; do
  run_medians "$hexweb" "$job" "$work/out" "$reps"
  python3 - "$work/out/quality.json" "$(basename "$job" .json)" "$median_wall" "$median_solve" <<'PY'
import json, sys
q = json.load(open(sys.argv[1])); f = q["figures"]; i = q["initial_figures"]
print("%-10s %6d %9.2f %9.2f %11.3g %9.3g %9.3g %9.3g %9.3g %6d" % (sys.argv[2][:10],
      q["vertices"], float(sys.argv[3]), float(sys.argv[4]), f["max_kappa_g"]["relative"],
      f["planarity"]["relative"], f["guides"]["relative"], f["boundary"]["relative"],
      i["max_kappa_g"]["relative"], q["solver"]["iterations"]))
PY
done
