#!/bin/sh
# ctest's command for the FreeCAD GUI test: run_freecad_gui.sh HEXWEB SOURCE_DIR OUT_DIR runs
# test_freecad_gui.py in FreeCAD 0.20's real window (`freecad script.py`) on a virtual X display
# (xvfb-run, 1400x1000x24), HOME, TMPDIR and so the user macro folder in OUT_DIR/run; kept in
# OUT_DIR: freecad_gui.png (the screenshot), freecad_gui.FCStd, test.log, freecad.log.
# HEXWEB_FREECAD_GUI (default: freecad on PATH) overrides the FreeCAD executable. Without
# FreeCAD or xvfb-run it prints why and exits 77 (ctest: skipped); with HEXWEB_REQUIRE_TEST_TOOLS
# set (scripts/test.sh, CI) it fails instead.
# scripts/install-deps.sh installs freecad, xvfb and xauth.
hexweb=$1
source=$2
out=$3
freecad=${HEXWEB_FREECAD_GUI:-$(command -v freecad)}
skip() {
  echo "SKIPPED test_freecad_gui.py: $1 (apt-get install freecad xvfb xauth, scripts/install-deps.sh)"
  [ -n "$HEXWEB_REQUIRE_TEST_TOOLS" ] && exit 1
  exit 77
}
[ -n "$freecad" ] || skip "no FreeCAD GUI executable (freecad) on PATH"
[ -x "$freecad" ] || skip "FreeCAD GUI executable $freecad not found"
command -v xvfb-run >/dev/null 2>&1 || skip "no xvfb-run (Debian package xvfb)"
command -v xauth >/dev/null 2>&1 || skip "no xauth (needed by xvfb-run)"
# A fresh FreeCAD profile (HOME) and TMPDIR (the macro's run folder) per run in OUT_DIR/run;
# QtWebEngine (FreeCAD's start page) refuses to run as root with its sandbox on.
rm -rf "$out/run" "$out/test.log" "$out/freecad.log" "$out/freecad_gui.png" "$out/freecad_gui.FCStd"
mkdir -p "$out/run/home" "$out/run/tmp" || exit 1
HOME=$out/run/home TMPDIR=$out/run/tmp QTWEBENGINE_DISABLE_SANDBOX=1 \
  HEXWEB_BIN=$hexweb HEXWEB_GUI_SOURCE=$source HEXWEB_GUI_OUT=$out \
  timeout -k 10 170 xvfb-run -a -s "-screen 0 1400x1000x24" \
  "$freecad" "$source/tests/apps/freecad_gui/test_freecad_gui.py" >"$out/freecad.log" 2>&1
code=$?
# FreeCAD's own output (banner, report view echo) in the log; the test's lines on top.
cat "$out/test.log" 2>/dev/null
# FreeCAD exits 0 when it could not run the script at all: only the script's PASSED counts.
if [ $code -eq 0 ] && ! grep -q '^PASSED' "$out/test.log" 2>/dev/null; then
  echo "test_freecad_gui.py did not report PASSED"
  code=1
fi
[ $code -eq 0 ] || { echo "freecad exited with $code; its output ($out/freecad.log):"; tail -n 40 "$out/freecad.log"; }
exit $code
