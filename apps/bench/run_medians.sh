# Sourced by the job benchmarks (bench_untuned.sh, bench_evolution.sh, bench_solver_paths.sh):
# run_medians HEXWEB JOB OUT REPS runs `hexweb run JOB -o OUT --quiet` REPS times and sets
# median_wall (wall time of the command) and median_solve (quality.json solver.time_s.total), in
# seconds; OUT keeps the last run's output.
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
run_medians() {
  local hexweb=$1 job=$2 out=$3 reps=$4 k t0 t1
  local walls=() solves=()
  for ((k = 0; k < reps; ++k)); do
    rm -rf "$out"
    t0=$(date +%s.%N)
    "$hexweb" run "$job" -o "$out" --quiet
    t1=$(date +%s.%N)
    walls+=("$(python3 -c "print($t1 - $t0)")")
    solves+=("$(python3 -c "import json;print(json.load(open('$out/quality.json'))['solver']['time_s']['total'])")")
  done
  median_wall=$(median "${walls[@]}")
  median_solve=$(median "${solves[@]}")
}
