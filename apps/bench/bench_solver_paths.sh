#!/usr/bin/env bash
# Benchmark of the solver paths (issues 15 and 18) on a planar web from a non-trivial start: the
# dome z = 0.9 - 0.25x^2 - 0.18y^2 + 0.05xy over [-1.3, 1.3] x [-1, 1] (a 121 x 93 grid mesh;
# the case on which a Ceres build of the same functional was measured, issue 18), a footprint
# lattice of N vertices, init `closest`, three planar families (w = 9), fairing III (0.01),
# proximity (1). Per N and solver path, BENCH_REPS runs (default 3) of `hexweb run`, medians of
# wall and solve time (the other columns: the last run):
#   target   stop at planarity <= 1e-5 (relative), one level and the default levels (with
#            levels, iterations and solve time are the finest level's; wall covers all)
#   100 it   at most 100 iterations, one level, to convergence (`stop: energy`)
# Paths: `default` (the job's defaults: block-Jacobi PCG, truncated steps, the exact finish) and
# `former` (the default until the exact finish: vertex-decoupled, pcg_model_tolerance 0).
#   bench_solver_paths.sh HEXWEB            BENCH_SIZES="5000 20000" (add 80000: ~10 min more)
set -euo pipefail
hexweb=$(readlink -f "${1:?usage: bench_solver_paths.sh HEXWEB}")
work=$(mktemp -d "${TMPDIR:-/tmp}/hexweb-bench-solver.XXXXXX")
trap 'rm -rf "$work"' EXIT
reps=${BENCH_REPS:-3}
sizes=${BENCH_SIZES:-5000 20000}
source "$(dirname "$0")/run_medians.sh"
python3 "$(dirname "$0")/make_dome.py" "$work/dome.obj"
job() {  # job FILE VERTICES SOLVER-JSON
  cat >"$1" <<JOB
{ "format": "hexweb-job/1", "name": "dome", "units": "m",
  "reference": { "surface": "$work/dome.obj" },
  "lattice": { "domain": "footprint", "vertices": $2 },
  "init": { "method": "closest" },
  "properties": [ { "family": 1, "property": "planar", "weight": 9 },
                  { "family": 2, "property": "planar", "weight": 9 },
                  { "family": 3, "property": "planar", "weight": 9 } ],
  "fairing": [ { "family": [1, 2, 3], "order": 3, "weight": 0.01 } ],
  "proximity": { "mode": "web-to-reference", "weight": 1 },
  "solver": { "time_limit_s": 300, "stop": "energy" $3 } }
JOB
}
declare -A path=([default]="" [former]=', "pcg_preconditioner": "vertex-decoupled", "pcg_model_tolerance": 0')
echo "machine: $(nproc) cores, $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1), load $(cut -d' ' -f1 /proc/loadavg); medians of $reps"
printf '%6s %-10s %-14s %9s %9s %6s %10s %10s %10s  %s\n' '#V' path run 'wall [s]' 'solve [s]' iters planarity 'fair III' 'm_prox' 'message'
for n in $sizes; do
  for p in default former; do
    for run in target-1level target-levels 100it-1level; do
      case $run in
        target-1level) s=', "levels": 1, "max_iterations": 200, "targets": { "planarity": 1e-5 }' ;;
        target-levels) s=', "max_iterations": 200, "targets": { "planarity": 1e-5 }' ;;
        100it-1level) s=', "levels": 1, "max_iterations": 100' ;;
      esac
      job "$work/job.json" "$n" "$s${path[$p]}"
      run_medians "$hexweb" "$work/job.json" "$work/out" "$reps"
      python3 - "$work/out/quality.json" "$p" "$run" "$median_wall" "$median_solve" <<'PY'
import json, sys
q = json.load(open(sys.argv[1])); f = q["figures"]; s = q["solver"]
print("%6d %-10s %-14s %9.2f %9.2f %6d %10.3g %10.3g %10.3g  %s" % (q["vertices"], sys.argv[2],
      sys.argv[3], float(sys.argv[4]), float(sys.argv[5]), s["iterations"],
      f["planarity"]["relative"], f["fairness_iii"]["relative"], f["proximity"]["relative"],
      s["message"]))
PY
    done
  done
done
