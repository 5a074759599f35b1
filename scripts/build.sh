#!/usr/bin/env bash
# Configures and builds hexweb (Release, Ninja, -j2) into build/ (or $HEXWEB_BUILD_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${HEXWEB_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build" -j2
