#!/usr/bin/env bash
# The sanitizer build (issue 12): clang-14 with AddressSanitizer + UBSan and the fuzz harnesses
# as libFuzzer programs, in build-asan/ (or $HEXWEB_ASAN_BUILD_DIR), then the ctest labels given
# (default: unit|cli|fuzz) with the LeakSanitizer suppressions of tests/sanitizers/lsan.supp.
#   scripts/sanitize.sh                 build and run unit, cli and fuzz
#   scripts/sanitize.sh 'unit'          one label (a ctest -L regex)
# Needs clang-14, libclang-rt-14-dev and libfuzzer-14-dev (scripts/install-deps.sh installs them).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${HEXWEB_ASAN_BUILD_DIR:-build-asan}
labels=${1:-unit|cli|fuzz}
# The environment of every instrumented process, the build's test discovery included (the
# CLI tests' hexweb children inherit it).
export ASAN_OPTIONS="detect_leaks=1:handle_segv=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
start=$(date +%s)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHEXWEB_BUILD_PYTHON=OFF \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DHEXWEB_SANITIZE=ON -DHEXWEB_FUZZ=ON -DHEXWEB_BUILD_BENCHMARKS=OFF
cmake --build "$build" -j2
built=$(date +%s)
# readme_commands (label cli) is left out by default: it reruns the bundled jobs at full size and
# a 6-variant sweep (the code paths of the other cli tests), over 5 minutes under the sanitizers.
exclude=${HEXWEB_SANITIZE_EXCLUDE-^readme_commands\$}
ctest --test-dir "$build" -L "$labels" ${exclude:+-E "$exclude"} --output-on-failure -j2 \
  --timeout 1800
echo "sanitize: build $((built - start)) s, tests ($labels) $(($(date +%s) - built)) s"
