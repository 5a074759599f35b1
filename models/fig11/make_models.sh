#!/usr/bin/env bash
# Regenerates the Fig. 11 design surfaces and curves in models/surfaces (models/fig11/README.md).
# Usage: bash models/fig11/make_models.sh [path/to/hexweb]   (default: build/bin/hexweb)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
hexweb="${1:-$here/../../build/bin/hexweb}"
python3 "$here/make_models.py"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# The Fig. 1 shell: a surface that carries a geodesic web, found by hexweb from a boundary curve.
"$hexweb" run "$here/fig01_shell.json" -o "$tmp/shell" --quiet
{ echo "# Fig. 1 shell: geodesic web spanned by fig01_shell_curve.json (models/fig11/fig01_shell.json)"
  grep -v '^#' "$tmp/shell/web.obj"; } > "$here/../surfaces/fig01_shell.obj"
python3 "$here/make_models.py" --lift-fig01 "$here/../surfaces/fig01_shell.obj"
ls -l "$here/../surfaces"
