#!/usr/bin/env bash
# Benchmark of report.html (issue 7): `hexweb run` of the 13k-vertex job of the browser test
# (tests/apps/report_html/web_13k_job.json) into OUT_DIR/web13k (skipped when its report.html is
# already there), then BENCH_LOADS (default 7) loads of the page in headless Chromium; prints the
# load times and their median against the 2 s budget. Reports, never fails on a slow load.
#   bench_report_load.sh HEXWEB OUT_DIR
set -euo pipefail
hexweb=$(readlink -f "${1:?usage: bench_report_load.sh HEXWEB OUT_DIR}")
out=${2:?usage: bench_report_load.sh HEXWEB OUT_DIR}
src=$(cd "$(dirname "$0")/../.." && pwd)
if [[ ! -f "$out/web13k/report.html" ]]; then
  echo "bench-report-load: hexweb run tests/apps/report_html/web_13k_job.json -o $out/web13k"
  "$hexweb" run "$src/tests/apps/report_html/web_13k_job.json" -o "$out/web13k" --quiet
fi
exec node "$src/apps/bench/bench_report_load.mjs" "$out/web13k/report.html" "${BENCH_LOADS:-7}"
