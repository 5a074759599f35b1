#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the whole test suite (all ctest labels: unit,
# cli, freecad, figures). The command .ci/run calls.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
build=${HEXWEB_BUILD_DIR:-build}
ctest --test-dir "$build" --output-on-failure -j2 --timeout 900
