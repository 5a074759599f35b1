#!/usr/bin/env bash
# Benchmark of the bundled 100k-vertex job (issue 15, item 2): models/jobs/tower_top_planar_100k.json
# (a non-trivial planar web on the tower top, the program's defaults: closest start, 4 levels),
# run BENCH_REPS times (default 5) as `hexweb run`; prints the median wall time, the median solve
# time (levels included), the finest level's iterations and the figures against the Fig. 11 row
# "4, 6" (m_planar <= 0.009, m_fair,III <= 0.01, m_prox <= 0.002, relative) and the Fig. 4 test
# (target: wall <= 30 s). With BENCH_FORMER=1 also the former solver default (vertex-decoupled,
# pcg_model_tolerance 0).
#   bench_large.sh HEXWEB
set -euo pipefail
hexweb=$(readlink -f "${1:?usage: bench_large.sh HEXWEB}")
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/hexweb-bench-large.XXXXXX")
trap 'rm -rf "$work"' EXIT
reps=${BENCH_REPS:-5}
source "$(dirname "$0")/run_medians.sh"
job=$src/models/jobs/tower_top_planar_100k.json
jobs=(default)
if [[ "${BENCH_FORMER:-0}" == 1 ]]; then
  jobs+=(former)
  python3 - "$job" "$work/former.json" <<'PY'
import json, os, sys
j = json.load(open(sys.argv[1]))
j["reference"]["surface"] = os.path.join(os.path.dirname(sys.argv[1]), j["reference"]["surface"])
j["solver"] = {"pcg_preconditioner": "vertex-decoupled", "pcg_model_tolerance": 0}
json.dump(j, open(sys.argv[2], "w"))
PY
fi
echo "machine: $(nproc) cores, $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1), load $(cut -d' ' -f1 /proc/loadavg); medians of $reps"
printf '%-8s %7s %9s %9s %6s %10s %10s %10s %10s  %s\n' solver '#V' 'wall [s]' 'solve [s]' iters \
  m_planar 'm_fair,III' m_prox energy 'Fig. 4'
for which in "${jobs[@]}"; do
  f=$job
  [[ $which == former ]] && f=$work/former.json
  run_medians "$hexweb" "$f" "$work/out" "$reps"
  python3 - "$work/out/quality.json" "$which" "$median_wall" "$median_solve" <<'PY'
import json, sys
q = json.load(open(sys.argv[1])); f = q["figures"]; s = q["solver"]; t = q["triviality"]
print("%-8s %7d %9.2f %9.2f %6d %10.3g %10.3g %10.3g %10.3g  %s (spread %.3g)" % (sys.argv[2],
      q["vertices"], float(sys.argv[3]), float(sys.argv[4]), s["iterations"],
      f["planarity"]["relative"], f["fairness_iii"]["relative"], f["proximity"]["relative"],
      s["final_energy"], "trivial" if t["trivial"] else "not trivial", t["quantile_spread"]))
PY
done
