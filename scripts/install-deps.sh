#!/usr/bin/env bash
# Installs hexweb's build and test dependencies from Debian 12 packages (OpenBLAS is the BLAS
# behind CHOLMOD's supernodal factorization, several times faster than the reference BLAS;
# Chromium runs the report.html tests; clang-14 with its sanitizer and libFuzzer runtimes builds
# scripts/sanitize.sh; pybind11 with python3-dev, numpy and pytest build and test the Python
# module; Ceres Solver builds hexweb-ceres-peer, the benchmarks' peer on the same functional), then the pinned npm packages of report.html.
# Idempotent: what is present is skipped, so a second run costs a few seconds.
#   scripts/install-deps.sh            everything, FreeCAD included (needed by the FreeCAD tests)
#   scripts/install-deps.sh --no-freecad   build dependencies only
set -euo pipefail

pkgs=(build-essential cmake ninja-build pkg-config
      libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
      libocct-data-exchange-dev libtbb-dev libeigen3-dev libsuitesparse-dev libnlopt-cxx-dev
      libopenblas0-pthread
      nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev libceres-dev chromium chromium-driver
      clang-14 libclang-rt-14-dev libfuzzer-14-dev
      pybind11-dev python3-dev python3-numpy python3-pytest)
# xvfb and xauth: xvfb-run gives the FreeCAD GUI test (tests/apps/freecad_gui) its X display.
[[ "${1:-}" == "--no-freecad" ]] || pkgs+=(freecad xvfb xauth)
# npm fetches three.js for report.html (install-viewer-deps.sh); Debian's when there is none.
command -v npm >/dev/null 2>&1 || pkgs+=(nodejs npm)

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#pkgs[@]} packages present"
else
  SUDO=""
  [[ $(id -u) -eq 0 ]] || SUDO="sudo"
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# report.html's three.js and the browser tests' playwright-core, from the npm registry (issue 7).
if ! command -v npm >/dev/null 2>&1; then
  echo "install-deps: error: npm is missing (needed for scripts/install-viewer-deps.sh)" >&2
  exit 1
fi
bash "$(dirname "$0")/install-viewer-deps.sh"
