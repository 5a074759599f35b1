#!/bin/sh
# cmake --install into a temporary prefix, then the installed copy alone: hexweb on a bundled
# job, hexweb-render --help (also after moving the prefix), the FreeCAD macro files.
# Usage: install_test.sh CMAKE BINARY_DIR
set -eu
cmake=$1
build=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/hexweb_install.XXXXXX")
"$cmake" --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
P=$tmp/prefix
for f in bin/hexweb bin/hexweb-render share/hexweb/render/render_still.mjs \
         share/hexweb/render/node_modules/playwright-core/package.json \
         share/hexweb/freecad/HexWeb.FCMacro share/hexweb/freecad/hexweb_freecad.py \
         share/hexweb/models/jobs/fig07_geodesic_boundary.json share/hexweb/models/sweeps/fig06_grid.json; do
  [ -e "$P/$f" ] || { echo "install_test: $f not installed" >&2; cat "$tmp/install.log" >&2; exit 1; }
done
cd "$tmp"
"$P/bin/hexweb" --version
"$P/bin/hexweb" run "$P/share/hexweb/models/jobs/fig06_planar_web.json" -o "$tmp/out" --quiet
[ -s "$tmp/out/web.json" ] && [ -s "$tmp/out/report.html" ] || { echo "install_test: no outputs" >&2; exit 1; }
"$P/bin/hexweb-render" --help | grep -q "usage: hexweb-render" || { echo "install_test: render --help" >&2; exit 1; }
# The Python module, when it was built: imported from the prefix alone, run on an installed job.
pydir=$(ls -d "$P"/lib/python3*/dist-packages 2>/dev/null | head -1 || true)
if [ -n "$pydir" ]; then
  [ -e "$pydir/hexweb/__init__.py" ] || { echo "install_test: hexweb/__init__.py not installed" >&2; exit 1; }
  PYTHONPATH="$pydir" /usr/bin/python3 -c "
import hexweb, sys
assert hexweb.__file__.startswith('$pydir'), hexweb.__file__
r = hexweb.run('$P/share/hexweb/models/jobs/fig15_evolution.json')
print('install_test: python', r)
sys.exit(0 if r.iterations > 0 and r.quality['format'] == 'hexweb-quality/1' else 1)" ||
    { echo "install_test: the installed Python module failed" >&2; exit 1; }
  [ -e "$P/share/hexweb/python/sweep.py" ] || { echo "install_test: sweep.py not installed" >&2; exit 1; }
fi
# Moved elsewhere, the renderer still finds its assets (relative to itself).
mv "$P" "$tmp/moved"
"$tmp/moved/bin/hexweb-render" --help | grep -q "usage: hexweb-render" || { echo "install_test: moved render --help" >&2; exit 1; }
ln -s "$tmp/moved/bin/hexweb-render" "$tmp/hr"
"$tmp/hr" --help >/dev/null
cd /
rm -rf "$tmp"
echo "install_test: ok"
