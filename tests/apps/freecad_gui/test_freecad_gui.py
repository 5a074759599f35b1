"""The HexWeb macro in FreeCAD 0.20's real window (issue 14 part 3), run by run_freecad_gui.sh as
`freecad test_freecad_gui.py` under xvfb-run. It installs HexWeb.FCMacro and hexweb_freecad.py
into the user macro folder (as apps/freecad/README.md says), makes a document with a B-spline
dome face (20 x 20 m), selects that face and runs the macro file the way FreeCAD's macro editor
does (Gui.open + Std_DlgMacroExecuteDirect: FreeCAD's macro manager runs the file). The macro's
dialog is driven by a timer while it is open: its spin boxes, combos and check box are set to the
test's values (found by object name) and its OK button is clicked. The macro runs `hexweb run` as
a child process and imports the result; the test checks the job the dialog produced, the new
group (members named like L1(12), coloured per family, the ribs of web.step named and coloured as
their members, the quality spreadsheet against quality.json) and a screenshot of the 3D view (saveImage) that shows
the web in the family colours; then Cancel (no run, nothing added), a selection that is not a
surface (no dialog, the reason in the report view) and a solve that crashes (a stand-in binary
killed by SIGSEGV: the macro's child process; reported, nothing added, FreeCAD still up). Artefacts in $HEXWEB_GUI_OUT: test.log,
freecad_gui.png, freecad_gui.FCStd. Ends with os._exit: FreeCAD's GUI would stay open, and it exits
0 on an uncaught exception."""

import glob
import json
import os
import re
import shutil
import sys
import threading
import time
import traceback

OUT = os.environ["HEXWEB_GUI_OUT"]
SOURCE = os.environ["HEXWEB_GUI_SOURCE"]
_log = open(os.path.join(OUT, "test.log"), "w")
failures = []
t_start = time.time()


def say(text):
    _log.write(text + "\n")
    _log.flush()


def check(cond, what):
    say(("ok, " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)
    return cond


def finish():
    say("%s (%.1f s)" % ("FAILED: %d checks" % len(failures) if failures else "PASSED",
                         time.time() - t_start))
    _log.close()
    os._exit(1 if failures else 0)


def watchdog():
    failures.append("watchdog")
    say("FAIL: no end after 150 s (a dialog nobody closed? a hung run?)")
    finish()


_dog = threading.Timer(150.0, watchdog)
_dog.daemon = True
_dog.start()

try:
    import FreeCAD
    import FreeCADGui as Gui
    import Part
    from PySide import QtCore, QtGui

    check(FreeCAD.GuiUp, "FreeCAD's GUI is up")
    say("FreeCAD %s" % ".".join(FreeCAD.Version()[:3]))

    # Installed as the README says: both files in the user macro folder.
    macro_dir = FreeCAD.getUserMacroDir(True)
    os.makedirs(macro_dir, exist_ok=True)
    for name in ("HexWeb.FCMacro", "hexweb_freecad.py"):
        shutil.copy(os.path.join(SOURCE, "apps", "freecad", name), macro_dir)
    macro = os.path.join(macro_dir, "HexWeb.FCMacro")

    # A gentle dome, 20 x 20 m (FreeCAD's mm), 2.5 m high, a little skewed so that its planar web
    # is not the trivial one of vertical planes; one B-spline face through a 7 x 7 grid.
    n = 7
    grid = []
    for i in range(n):
        row = []
        for j in range(n):
            u, v = 2.0 * i / (n - 1) - 1.0, 2.0 * j / (n - 1) - 1.0
            z = 2500.0 * (1.0 - 0.5 * u * u - 0.5 * v * v) + 400.0 * u * v + 300.0 * u
            row.append(FreeCAD.Vector(10000.0 * u, 10000.0 * v, z))
        grid.append(row)
    surf = Part.BSplineSurface()
    surf.interpolate(grid)
    doc = FreeCAD.newDocument("HexWebGui")
    dome = doc.addObject("Part::Feature", "Dome")
    dome.Shape = surf.toShape()
    dome.Label = "Dome"
    doc.recompute()
    check(dome.Shape.Faces and isinstance(dome.Shape.Faces[0].Surface, Part.BSplineSurface),
          "a B-spline face, %.0f x %.0f mm" % (dome.Shape.BoundBox.XLength,
                                               dome.Shape.BoundBox.YLength))
    Gui.ActiveDocument.ActiveView.viewIsometric()
    Gui.SendMsgToActiveView("ViewFit")

    def select(sub):
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(doc.Name, dome.Name, sub)
        return [s for x in Gui.Selection.getSelectionEx() for s in x.SubElementNames]

    # The values the test enters in the dialog (object names set in HexWeb.FCMacro).
    entered = {"L1_property": "planar", "L1_every": 1, "L1_weight": 5.0,
               "L2_property": "planar", "L2_every": 1, "L2_weight": 4.5,
               "L3_property": "planar", "L3_every": 2, "L3_weight": 2.5,
               "vertices": 320, "fairing_weight": 0.02, "proximity_weight": 1.5,
               "rib_depth": 0.3, "rib_thickness": 0.05, "bspline_members": False}

    class DialogDriver:
        """Waits for the macro's modal dialog, sets `values` on its widgets and presses `button`
        (OK or Cancel); polls with a timer because the dialog's exec_() blocks the macro."""

        def __init__(self, values, button):
            self.values, self.button = values, button
            self.seen = None      # the widget values the dialog showed before the test's
            self.done = False
            self.errors = []
            self.timer = QtCore.QTimer()
            self.timer.setInterval(100)
            self.timer.timeout.connect(self.poll)
            self.timer.start()

        def stop(self):
            self.timer.stop()

        def poll(self):
            dlg = QtGui.QApplication.activeModalWidget()
            if dlg is None or dlg.objectName() != "HexWebDialog":
                return
            self.timer.stop()
            try:
                self.fill(dlg)
            except Exception:
                self.errors.append(traceback.format_exc())
            box = dlg.findChild(QtGui.QDialogButtonBox)
            box.button(self.button).click()
            self.done = True

        def fill(self, dlg):
            self.seen = {}
            for name, value in self.values.items():
                w = dlg.findChild(QtGui.QWidget, name)
                if w is None:
                    self.errors.append("the dialog has no widget %r" % name)
                elif isinstance(w, QtGui.QComboBox):
                    self.seen[name] = w.currentText()
                    k = w.findText(value)
                    if k < 0:
                        self.errors.append("%s offers no %r" % (name, value))
                    w.setCurrentIndex(k)
                elif isinstance(w, QtGui.QCheckBox):
                    self.seen[name] = w.isChecked()
                    w.setChecked(value)
                else:  # QSpinBox, QDoubleSpinBox
                    self.seen[name] = w.value()
                    w.setValue(value)
                    if abs(w.value() - value) > 1e-9:
                        self.errors.append("%s holds %r, not %r" % (name, w.value(), value))

    def run_macro(values, button):
        """Runs HexWeb.FCMacro as FreeCAD's macro editor does; the dialog answered by a driver."""
        driver = DialogDriver(values, button)
        Gui.open(macro)
        editors = [w for w in Gui.getMainWindow().findChildren(QtGui.QWidget)
                   if w.metaObject().className() == "Gui::PythonEditorView"]
        if editors:
            Gui.getMainWindow().findChild(QtGui.QMdiArea).setActiveSubWindow(
                editors[-1].parentWidget())
        Gui.runCommand("Std_DlgMacroExecuteDirect")
        for _ in range(20):  # events still queued after the macro returned
            QtGui.QApplication.processEvents()
        driver.stop()
        for e in driver.errors:
            check(False, "dialog: " + e)
        return driver

    def groups():
        return [o for o in doc.Objects
                if o.TypeId == "App::DocumentObjectGroup" and o.Label.startswith("HexWeb ")]

    def report_view_text():
        texts = [w.toPlainText() for w in Gui.getMainWindow().findChildren(QtGui.QTextEdit)]
        return "\n".join(texts)

    def run_dirs():
        return sorted(glob.glob(os.path.join(os.environ["TMPDIR"], "hexweb-freecad-*")))

    # --- The run: the face selected, the dialog filled in and accepted. -------------------------
    check(select("Face1") == ["Face1"], "Dome.Face1 selected")
    t0 = time.time()
    driver = run_macro(entered, QtGui.QDialogButtonBox.Ok)
    t_run = time.time() - t0
    check(driver.done, "the macro showed its dialog and the test pressed OK")
    defaults = {"L1_property": "planar", "L3_property": "none", "vertices": 1500,
                "rib_depth": 0.0, "bspline_members": False}
    check(driver.seen is not None and all(driver.seen.get(k) == v for k, v in defaults.items()),
          "the dialog showed the macro's defaults %s" % driver.seen)
    made = groups()
    check(len(made) == 1 and made[0].Label == "HexWeb Dome",
          "one new group 'HexWeb Dome' (%s), macro run %.1f s"
          % ([g.Label for g in made], t_run))
    dirs = run_dirs()
    check(len(dirs) == 1, "one run folder in TMPDIR %s" % dirs)
    group = made[0]
    out = os.path.join(dirs[0], "out")

    # The job the dialog's values made.
    with open(os.path.join(dirs[0], "job.json")) as f:
        job = json.load(f)
    props = {p["family"]: p for p in job["properties"]}
    check(job["lattice"]["vertices"] == entered["vertices"], "job: lattice.vertices %s"
          % job["lattice"]["vertices"])
    for r in (1, 2, 3):
        p = props.get(r, {})
        check(p.get("property") == entered["L%d_property" % r]
              and p.get("every") == entered["L%d_every" % r]
              and abs(p.get("weight", 0) - entered["L%d_weight" % r]) < 1e-9,
              "job: family %d %s" % (r, p))
    check(abs(job["fairing"][0]["weight"] - entered["fairing_weight"]) < 1e-9
          and abs(job["proximity"]["weight"] - entered["proximity_weight"]) < 1e-9,
          "job: fairing weight %s, proximity weight %s"
          % (job["fairing"][0]["weight"], job["proximity"]["weight"]))
    check(job["reference"]["surface"].endswith("surface.step"), "job: the selected face as STEP")
    check(job["export"].get("step") is True
          and job["export"].get("profiles") == {"depth": 0.3, "thickness": 0.05},
          "job: export %s" % job["export"])

    # Members: one per polyline of web.json, named L<family>(<index>), coloured per family.
    import hexweb_freecad as hf  # the macro's module, imported by the macro from macro_dir
    check(os.path.dirname(os.path.abspath(hf.__file__)) == os.path.abspath(macro_dir),
          "the macro imported hexweb_freecad.py from the user macro folder")
    with open(os.path.join(out, "web.json")) as f:
        web = json.load(f)
    expected = {hf._member_name(p): p for p in web["polylines"] if len(p["vertices"]) >= 2}
    sub = {g.Label: g for g in group.Group if g.TypeId == "App::DocumentObjectGroup"}
    check(set(["L1", "L2", "L3"]) <= set(sub), "family groups %s" % sorted(sub))
    pattern = re.compile(r"^L([123])\((-?\d+)\)(\.\d+)?$")
    members = 0
    for r in (1, 2, 3):
        ms = sub["L%d" % r].Group if "L%d" % r in sub else []
        members += len(ms)
        names = [m.Label for m in ms]
        check(ms and all(pattern.match(x) and int(pattern.match(x).group(1)) == r for x in names),
              "L%d: %d members named like %s" % (r, len(ms), names[:3]))
        check(all(m.Family == r for m in ms), "L%d: property Family = %d" % (r, r))
        want = hf.FAMILY_COLORS[r]
        bad = [m.Label for m in ms
               if max(abs(a - b) for a, b in zip(m.ViewObject.LineColor[:3], want)) > 0.01
               or not m.ViewObject.Visibility]
        check(not bad, "L%d: LineColor %s, visible (bad: %s)"
              % (r, tuple(round(c, 3) for c in ms[0].ViewObject.LineColor[:3]) if ms else None,
                 bad[:3]))
        check(all(m.Shape.isValid() and m.Shape.ShapeType == "Wire" for m in ms),
              "L%d: valid wires" % r)
    labels = [m.Label for g in sub.values() if g.Label in ("L1", "L2", "L3") for m in g.Group]
    check(sorted(labels) == sorted(expected) and members > 30,
          "%d members, one per polyline of web.json (%d)" % (members, len(expected)))
    every2 = [p["index"] for p in web["polylines"] if p["family"] == 3
              and "planar" in p.get("properties", [])]
    check(every2 and all(i % 2 == 0 for i in every2), "L3 planar on every 2nd polyline")

    # Ribs: the solids of web.step, one per rib product hexweb named there ("rib L1(12)", under
    # a planar member), named and coloured like their member.
    parts = [g for g in sub.values() if g.Label.startswith("Ribs and nodes")]
    step = os.path.join(out, "web.step")
    check(os.path.isfile(step), "the run exported web.step")
    with open(step) as f:
        step_ribs = sorted(set(re.findall(r"PRODUCT\('(rib L[123]\(-?\d+\)(?:\.\d+)?)'", f.read())))
    planar = set(k for k, p in expected.items() if "planar" in p.get("properties", []))
    check(len(step_ribs) > 0.5 * len(planar) and all(r[4:] in planar for r in step_ribs),
          "web.step: %d ribs, each under one of the %d planar members" % (len(step_ribs),
                                                                         len(planar)))
    if check(len(parts) == 1, "a 'Ribs and nodes' group from web.step"):
        ribs = parts[0].Group
        check(sorted(o.Label for o in ribs) == step_ribs,
              "Ribs and nodes: %d ribs named as in web.step (%s)"
              % (len(ribs), [o.Label for o in ribs][:3]))
        check(all(o.Shape.isValid() and len(o.Shape.Solids) == 1 and o.Shape.Volume > 0
                  for o in ribs), "ribs: one valid solid each")
        badc = [o.Label for o in ribs if max(abs(a - b) for a, b in zip(
            o.ViewObject.ShapeColor[:3], hf.FAMILY_COLORS[int(o.Label[5])])) > 0.01]
        check(not badc, "ribs: coloured like their family (bad: %s)" % badc[:3])
        # A rib is a plate 0.05 m (50 mm) thick: volume over its largest face.
        r0 = max(ribs, key=lambda o: o.Shape.Volume)
        cap = max(f.Area for f in r0.Shape.Faces)
        check(abs(r0.Shape.Volume / cap - 50.0) < 1.0, "%s: %.1f mm thick"
              % (r0.Label, r0.Shape.Volume / cap))

    # The quality spreadsheet against quality.json.
    with open(os.path.join(out, "quality.json")) as f:
        quality = json.load(f)
    sheets = [o for o in group.Group if o.TypeId == "Spreadsheet::Sheet"]
    if check(len(sheets) == 1, "one Quality spreadsheet"):
        sheet = sheets[0]
        rows = {}
        for k in range(1, 40):
            try:
                a = sheet.get("A%d" % k)
            except Exception:  # an empty cell
                break
            cells = []
            for c in "BC":
                try:
                    cells.append(str(sheet.get("%s%d" % (c, k))))
                except Exception:
                    cells.append("")
            rows[a] = cells
        check(rows.get("figure") == ["relative", "absolute"], "Quality: header row")
        fig = quality["figures"]["planarity"]
        check(rows.get("planarity") == ["%.4g" % fig["relative"], "%.4g" % fig["absolute"]],
              "Quality: planarity %s, quality.json %.4g" % (rows.get("planarity"),
                                                            fig["relative"]))
        check(rows.get("vertices", [None])[0] == str(quality["vertices"]),
              "Quality: vertices %s" % rows.get("vertices"))
        check(rows.get("iterations", [None])[0] == str(quality["solver"]["iterations"])
              and rows.get("termination", [None])[0] == str(quality["solver"]["termination"]),
              "Quality: iterations %s, termination %s" % (rows.get("iterations"),
                                                          rows.get("termination")))
        check(200 <= quality["vertices"] <= 500, "a small job: %d vertices" % quality["vertices"])
    check("HexWeb: imported" in report_view_text(), "the report view shows the macro's progress")

    # --- The screenshot: the dome half transparent, the members in their colours. --------------
    dome.ViewObject.Transparency = 70
    dome.ViewObject.ShapeColor = (0.8, 0.8, 0.8)
    Gui.Selection.clearSelection()
    view = Gui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    for _ in range(5):
        QtGui.QApplication.processEvents()
    png = os.path.join(OUT, "freecad_gui.png")
    view.saveImage(png, 960, 720, "White")
    size = os.path.getsize(png) if os.path.isfile(png) else 0
    img = QtGui.QImage(png)
    check(size > 10000 and img.width() == 960 and img.height() == 720,
          "screenshot %s: %d bytes, %dx%d" % (png, size, img.width(), img.height()))
    counts = {"background": 0, "L1": 0, "L2": 0, "L3": 0}
    total = 0
    for y in range(0, img.height(), 2):
        for x in range(0, img.width(), 2):
            c = QtGui.QColor(img.pixel(x, y))
            r, g, b = c.red(), c.green(), c.blue()
            total += 1
            if r > 245 and g > 245 and b > 245:
                counts["background"] += 1
            elif r > 150 and g < 110 and b < 110:
                counts["L1"] += 1
            elif g > 100 and r < 90 and b < 90:
                counts["L2"] += 1
            elif b > 150 and r < 110 and g < 130:
                counts["L3"] += 1
    say("screenshot pixels (every 2nd row and column, %d): %s" % (total, counts))
    check(counts["background"] < 0.95 * total, "the screenshot is not all background")
    for r in ("L1", "L2", "L3"):
        check(counts[r] > 0.002 * total, "the screenshot shows %s in its colour (%d px)"
              % (r, counts[r]))
    doc.saveAs(os.path.join(OUT, "freecad_gui.FCStd"))

    # --- Cancel: no run, nothing added. --------------------------------------------------------
    before = len(doc.Objects)
    check(select("Face1") == ["Face1"], "Dome.Face1 selected again")
    driver = run_macro({"vertices": 400}, QtGui.QDialogButtonBox.Cancel)
    check(driver.done, "the dialog shown again, the test pressed Cancel")
    check(len(doc.Objects) == before and len(run_dirs()) == 1,
          "Cancel: nothing added, no run (%d objects, %d run folders)"
          % (len(doc.Objects) - before, len(run_dirs())))

    # --- An edge selected: the reason in the report view, no dialog, nothing added. ------------
    check(select("Edge1") == ["Edge1"], "Dome.Edge1 selected")
    driver = run_macro({}, QtGui.QDialogButtonBox.Cancel)
    check(not driver.done, "no dialog for an edge")
    check(len(doc.Objects) == before, "an edge: nothing added")
    check("the selection is not a surface" in report_view_text(),
          "the report view says the selection is not a surface")

    # --- A solve that crashes (a stand-in hexweb killed by SIGSEGV): FreeCAD stays up. ---------
    crasher = os.path.join(OUT, "run", "crashing-hexweb")
    with open(crasher, "w") as f:
        f.write("#!/bin/sh\necho 'iter   1  ok' >&2\nkill -SEGV $$\n")
    os.chmod(crasher, 0o755)
    os.environ["HEXWEB_BIN"], real_bin = crasher, os.environ["HEXWEB_BIN"]
    check(select("Face1") == ["Face1"], "Dome.Face1 selected for the crashing run")
    driver = run_macro({"vertices": 320}, QtGui.QDialogButtonBox.Ok)
    os.environ["HEXWEB_BIN"] = real_bin
    check(driver.done, "the dialog accepted for the crashing run")
    check(len(doc.Objects) == before, "a crashed solve: nothing added")
    check("crashed (signal 11)" in report_view_text(),
          "the report view says hexweb crashed (signal 11)")
    box = doc.addObject("Part::Feature", "AfterCrash")
    box.Shape = Part.makeBox(1, 1, 1)
    doc.recompute()
    check(box.Shape.Volume > 0.99 and Gui.ActiveDocument.getObject("AfterCrash") is not None,
          "FreeCAD still works after the crash")
except Exception:
    say(traceback.format_exc())
    failures.append("exception")
finish()
