#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the main job on the bundled tower-top model
# (paper Fig. 6 / Fig. 11 row "4, 6"): results in out/fig06/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --no-freecad
bash scripts/build.sh
build=${HEXWEB_BUILD_DIR:-build}
"$build/bin/hexweb" run models/jobs/fig06_planar_web.json -o out/fig06
echo
cat out/fig06/report.md
