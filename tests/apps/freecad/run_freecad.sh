#!/bin/sh
# ctest's command for a FreeCAD test script: run_freecad.sh SCRIPT.py ARGS... runs it with the
# Python that Debian's FreeCAD 0.20 module is built for. HEXWEB_FREECAD_PYTHON (default
# /usr/bin/python3) and HEXWEB_FREECAD_LIB (default /usr/lib/freecad-python3/lib, the folder of
# FreeCAD.so, read by the scripts) override the locations. Without them it prints why and exits
# 77, which ctest reports as skipped (SKIP_RETURN_CODE 77); with HEXWEB_REQUIRE_TEST_TOOLS set
# (scripts/test.sh, CI) it fails instead. scripts/install-deps.sh installs FreeCAD.
python=${HEXWEB_FREECAD_PYTHON:-/usr/bin/python3}
lib=${HEXWEB_FREECAD_LIB:-/usr/lib/freecad-python3/lib}
script=$(basename "$1")
if [ ! -x "$python" ]; then
  echo "SKIPPED $script: no Python for FreeCAD at $python (apt-get install freecad, scripts/install-deps.sh)"
  [ -n "$HEXWEB_REQUIRE_TEST_TOOLS" ] && exit 1
  exit 77
fi
if [ ! -f "$lib/FreeCAD.so" ]; then
  echo "SKIPPED $script: FreeCAD 0.20's Python module $lib/FreeCAD.so not found (apt-get install freecad, scripts/install-deps.sh)"
  [ -n "$HEXWEB_REQUIRE_TEST_TOOLS" ] && exit 1
  exit 77
fi
HEXWEB_FREECAD_LIB=$lib
export HEXWEB_FREECAD_LIB
exec "$python" "$@"
