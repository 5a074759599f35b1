#!/usr/bin/env bash
# Benchmark of `hexweb variants` (issue 6): a 16-variant sweep (4 x 4 grid) of a ~2k-vertex job
# on the bundled saddle, run with -j 1 and with -j 2 from scratch; prints the wall times and the
# speed-up (target >= 1.8x on a 2-core machine) and checks that both give the same figures.
# Fastest of BENCH_REPS (default 3) alternating repetitions.
#   bench_variants.sh HEXWEB
set -euo pipefail
hexweb=$(readlink -f "${1:?usage: bench_variants.sh HEXWEB}")
cli=$hexweb
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/hexweb-bench-variants.XXXXXX")
trap 'rm -rf "$work"' EXIT
cat >"$work/job.json" <<JOB
{ "format": "hexweb-job/1", "name": "bench-saddle-2k", "units": "m",
  "reference": { "surface": "$src/models/surfaces/saddle.obj" },
  "lattice": { "domain": "footprint", "vertices": 2000 },
  "init": { "method": "project" },
  "properties": [ { "family": 1, "property": "planar", "weight": 5 },
                  { "family": 2, "property": "planar", "weight": 5 },
                  { "family": 3, "property": "planar", "every": 2, "weight": 5 } ],
  "fairing": [ { "family": [1, 2, 3], "order": 3, "weight": 0.01 } ],
  "proximity": { "mode": "web-to-reference", "weight": 1 },
  "solver": { "max_iterations": 40, "time_limit_s": 120 } }
JOB
cat >"$work/sweep.json" <<SWEEP
{ "format": "hexweb-sweep/1", "base": "job.json",
  "grid": { "properties[2].every": [1, 2, 3, 4], "fairing[0].weight": [0.005, 0.01, 0.02, 0.04] } }
SWEEP
dof=$("$hexweb" dof "$work/job.json" --json)
vertices=$(sed -n 's/^  "vertices": \([0-9]*\).*/\1/p' <<<"$dof")
# Repetitions alternate -j 1 and -j 2 from scratch; the fastest of each counts (a shared
# machine only ever slows a run down). BENCH_REPS sets their number.
reps=${BENCH_REPS:-3}
declare -A wall cpu
load0=$(cut -d' ' -f1 /proc/loadavg)
for ((rep = 1; rep <= reps; rep++)); do
  for j in 1 2; do
    rm -rf "$work/j$j"
    t0=$(date +%s.%N)
    c0=$(awk '{print $14+$15+$16+$17}' /proc/$$/stat)  # children's CPU ticks so far
    if ! HEXWEB_BIN=$hexweb "$cli" variants "$work/sweep.json" -o "$work/j$j" -j "$j" --quiet; then
      echo "bench_variants: the sweep with -j $j failed:" >&2
      grep -v ',ok,' "$work/j$j/summary.csv" >&2 || true
      exit 1
    fi
    t1=$(date +%s.%N)
    c1=$(awk '{print $14+$15+$16+$17}' /proc/$$/stat)
    w=$(echo "$t1 - $t0" | bc -l)
    printf '  run %d, -j %d: %.2f s\n' "$rep" "$j" "$w"
    if [[ -z "${wall[$j]:-}" ]] || (($(echo "$w < ${wall[$j]}" | bc -l))); then
      wall[$j]=$w
      cpu[$j]=$(echo "($c1 - $c0) / $(getconf CLK_TCK)" | bc -l)
    fi
  done
done
# Same figures whatever -j (each variant runs single-threaded): compare all but the time columns.
strip() { awk -F, 'NR==1{for(i=1;i<=NF;i++) if($i=="time_s"||$i=="solver_time_s") d[i]=1}
                   {s=""; for(i=1;i<=NF;i++) if(!d[i]) s=s $i ","; print s}' "$1"; }
if diff <(strip "$work/j1/summary.csv") <(strip "$work/j2/summary.csv") >/dev/null; then
  same=yes
else
  same=NO
fi
rows=$(($(wc -l <"$work/j2/summary.csv") - 1))
ok=$(grep -c ',ok,' "$work/j2/summary.csv" || true)
printf 'bench_variants: %d variants (%d ok) of a %s-vertex job on %d CPUs (load average %s before, %s after)\n' \
  "$rows" "$ok" "$vertices" "$(nproc)" "$load0" "$(cut -d' ' -f1 /proc/loadavg)"
printf '  fastest -j 1: %.2f s wall, %.2f s CPU\n  fastest -j 2: %.2f s wall, %.2f s CPU\n' "${wall[1]}" "${cpu[1]}" \
  "${wall[2]}" "${cpu[2]}"
printf '  speed-up: %.2fx (target >= 1.8x; meaningful only on an otherwise idle machine)\n' \
  "$(echo "${wall[1]} / ${wall[2]}" | bc -l)"
printf '  same figures with -j 1 and -j 2: %s\n' "$same"
[[ $same == yes ]]
