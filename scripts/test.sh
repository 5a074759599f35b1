#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the whole test suite (every ctest label), then the
# sanitizer build's unit, cli and fuzz labels. The command .ci/run calls.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
build=${HEXWEB_BUILD_DIR:-build}
# The tests that need FreeCAD, Node or Chromium fail (not skip) when one is missing: this script
# has installed them.
export HEXWEB_REQUIRE_TEST_TOOLS=1
ctest --test-dir "$build" --output-on-failure -j2 --timeout 900
# The sanitizer build (clang-14, AddressSanitizer + UBSan, the fuzz harnesses under libFuzzer)
# and its unit, cli and fuzz labels, in build-asan/. HEXWEB_SANITIZER_STAGE=0 skips it.
if [[ "${HEXWEB_SANITIZER_STAGE:-1}" != 0 ]]; then
  bash scripts/sanitize.sh
fi
