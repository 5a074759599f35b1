#!/usr/bin/env bash
# Installs the JavaScript packages of report.html (issue 7) from the npm registry into
# .deps/npm/ (gitignored): three.js, which the build inlines into every report.html, and
# playwright-core, which drives Debian's chromium in the browser tests and the PNG renderer.
# Versions are pinned; idempotent: nothing is fetched when the pinned versions are present.
# The build never downloads: io/viewer/viewer_assets.cmake only reads what this script put here.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
prefix="${HEXWEB_NPM_PREFIX:-$root/.deps/npm}"
pins=(three@0.170.0 playwright-core@1.57.0)

if ! command -v npm >/dev/null 2>&1; then
  echo "install-viewer-deps: error: npm not found; install Node.js and npm (Debian: apt-get install nodejs npm)," >&2
  echo "  then run: bash scripts/install-viewer-deps.sh" >&2
  exit 1
fi
missing=()
for pin in "${pins[@]}"; do
  name="${pin%@*}" version="${pin##*@}"
  have=""
  [[ -f "$prefix/node_modules/$name/package.json" ]] &&
    have="$(node -p "require('$prefix/node_modules/$name/package.json').version" 2>/dev/null || true)"
  [[ "$have" == "$version" ]] || missing+=("$pin")
done
if ((${#missing[@]} == 0)); then
  echo "install-viewer-deps: ${pins[*]} present in $prefix"
  exit 0
fi
mkdir -p "$prefix"
echo "install-viewer-deps: installing ${missing[*]} into $prefix"
npm install --prefix "$prefix" --no-audit --no-fund --save-exact "${pins[@]}"
