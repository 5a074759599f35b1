"""hexweb inside FreeCAD: the logic of the HexWeb.FCMacro macro, importable so it can be tested.

run_on_document() takes a face or shape of a document (the GUI selection, or a named object),
writes it to STEP, makes a hexweb job (hexweb-job/1) from a template and the user's choices, runs
`hexweb run`, streams its progress to the report view and imports the result into a new group:
one wire per web polyline labelled "L1(12)" and coloured by family, the ribs and nodes of web.step
when the run wrote one, and the quality table as a spreadsheet.
"""

import json
import math
import os
import re
import shutil
import subprocess
import tempfile

import FreeCAD
import Part

PARAM_PATH = "User parameter:BaseApp/Preferences/Macros/HexWeb"
FAMILY_COLORS = {1: (0.85, 0.15, 0.15), 2: (0.15, 0.55, 0.15), 3: (0.15, 0.30, 0.85)}
PROPERTIES = ("none", "geodesic", "planar", "horizontal", "vertical", "circular")
# hexweb reads STEP/IGES in metres (io/reference_io.cpp); FreeCAD works in millimetres.
MM_PER_UNIT = {"m": 1000.0, "cm": 10.0, "mm": 1.0, "in": 25.4, "ft": 304.8}


class HexWebError(Exception):
    """A problem the user can fix: no binary, a selection without a face, a failed run."""


class Options:
    """The user's choices; every field has a default that runs on any surface."""

    def __init__(self):
        # Per family 1..3: property (one of PROPERTIES), every k-th polyline, offset, weight.
        self.families = {
            1: {"property": "planar", "every": 1, "offset": 0, "weight": 5.0},
            2: {"property": "planar", "every": 1, "offset": 0, "weight": 5.0},
            3: {"property": "none", "every": 1, "offset": 0, "weight": 5.0},
        }
        self.vertices = 1500          # lattice resolution: target vertex count of the footprint
        self.fairing_order = 3        # 2 or 3 (paper: fairing II / III)
        self.fairing_weight = 0.01    # normalized weight w of the fairing of all three families
        self.proximity_weight = 1.0   # web-to-reference proximity; 0 switches it off
        self.max_iterations = 100
        self.time_limit_s = 120.0
        self.export_step = True       # ask hexweb for web.step (members, ribs, nodes)
        self.bspline_members = False  # members as interpolating B-splines instead of polylines
        # Ribs (export.profiles): a plate under each planar member, `rib_depth` deep toward the
        # inside and `rib_thickness` thick, in metres (the job's units); 0 = no ribs.
        self.rib_depth = 0.0
        self.rib_thickness = 0.01
        self.name = None              # job name; default: the object's label


def _log(text):
    FreeCAD.Console.PrintMessage(text if text.endswith("\n") else text + "\n")


def find_binary(explicit=None):
    """The hexweb executable: `explicit`, else $HEXWEB_BIN, else the macro setting, else PATH."""
    candidates = []
    if explicit:
        candidates.append(("the given path", explicit))
    if os.environ.get("HEXWEB_BIN"):
        candidates.append(("HEXWEB_BIN", os.environ["HEXWEB_BIN"]))
    setting = FreeCAD.ParamGet(PARAM_PATH).GetString("Binary", "")
    if setting:
        candidates.append(("the HexWeb macro setting " + PARAM_PATH + "/Binary", setting))
    for source, path in candidates:
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return path
        raise HexWebError("hexweb binary not found: %s names %r, which is not an executable file"
                          % (source, path))
    found = shutil.which("hexweb")
    if not found:
        raise HexWebError(
            "hexweb binary not found: it is not on PATH; set HEXWEB_BIN, or the string "
            "'Binary' in the parameter group " + PARAM_PATH + " (Tools > Edit parameters)")
    return found


def selected_shape(doc, object_name=None):
    """(label, shape) of the face(s) to put a web on: the named object, else the GUI selection
    (selected faces, or whole objects), else the document's only shape object."""
    if doc is None:
        raise HexWebError("no active document")
    if object_name:
        obj = doc.getObject(object_name) or next(iter(doc.getObjectsByLabel(object_name)), None)
        if obj is None:
            raise HexWebError("the document %s has no object %r" % (doc.Name, object_name))
        return _surface_of(obj.Label, getattr(obj, "Shape", None))
    if FreeCAD.GuiUp:
        import FreeCADGui
        sel = FreeCADGui.Selection.getSelectionEx()
        if sel:
            faces = [s for item in sel for s in item.SubObjects if s.ShapeType == "Face"]
            if faces:
                shape = faces[0] if len(faces) == 1 else Part.makeShell(faces)
                return _surface_of(sel[0].Object.Label, shape)
            if any(item.SubObjects for item in sel):
                raise HexWebError("the selection is not a surface: select a face (or an object "
                                  "with faces), not edges or vertices")
            return _surface_of(sel[0].Object.Label, getattr(sel[0].Object, "Shape", None))
    shapes = [o for o in doc.Objects if hasattr(o, "Shape") and not o.Shape.isNull()
              and o.Shape.Faces and not o.TypeId.startswith("App::")]
    if len(shapes) != 1:
        raise HexWebError("select a face or an object (the document has %d objects with faces)"
                          % len(shapes))
    return _surface_of(shapes[0].Label, shapes[0].Shape)


def _surface_of(label, shape):
    if shape is None or shape.isNull():
        raise HexWebError("%s is not a surface: it has no shape" % label)
    if not shape.Faces:
        raise HexWebError("%s is not a surface: its shape (%s) has no face" % (label, shape.ShapeType))
    return label, shape


def make_job(step_file, options):
    """A hexweb-job/1 dict for the surface in `step_file` (see ARCHITECTURE.md, File contracts)."""
    props = []
    for family in (1, 2, 3):
        f = options.families.get(family, {"property": "none"})
        if f.get("property", "none") == "none":
            continue
        if f["property"] not in PROPERTIES:
            raise HexWebError("family %d: unknown property %r (expected one of %s)"
                              % (family, f["property"], ", ".join(PROPERTIES)))
        props.append({"family": family, "property": f["property"],
                      "every": int(f.get("every", 1)), "offset": int(f.get("offset", 0)),
                      "weight": float(f.get("weight", 1.0))})
    job = {
        "format": "hexweb-job/1",
        "name": options.name or "freecad",
        "description": "written by the HexWeb FreeCAD macro",
        "units": "m",
        "reference": {"surface": os.path.abspath(step_file)},
        "lattice": {"domain": "footprint", "vertices": int(options.vertices)},
        "init": {"method": "project"},
        "properties": props,
        "fairing": [{"family": [1, 2, 3], "order": int(options.fairing_order),
                     "weight": float(options.fairing_weight)}],
        "solver": {"max_iterations": int(options.max_iterations),
                   "time_limit_s": float(options.time_limit_s)},
    }
    if options.proximity_weight > 0:
        job["proximity"] = {"mode": "web-to-reference", "weight": float(options.proximity_weight)}
    if options.export_step:
        job["export"] = {"step": True}
        if options.rib_depth > 0:
            job["export"]["profiles"] = {"depth": float(options.rib_depth),
                                         "thickness": float(options.rib_thickness)}
    return job


def run_hexweb(binary, job_file, out_dir, progress=_log):
    """Runs `hexweb run JOB -o DIR`, passing each stderr line to `progress`. Raises HexWebError
    with hexweb's own message when the run fails."""
    try:
        proc = subprocess.Popen([binary, "run", job_file, "-o", out_dir],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                universal_newlines=True, bufsize=1)
    except OSError as e:
        raise HexWebError("cannot start %s: %s" % (binary, e))
    tail = []
    for line in proc.stderr:
        progress(line.rstrip("\n"))
        tail = (tail + [line.rstrip("\n")])[-5:]
        if FreeCAD.GuiUp:
            from PySide import QtGui
            QtGui.QApplication.processEvents()
    code = proc.wait()
    if code != 0:
        why = next((l for l in reversed(tail) if l.startswith("hexweb:")), tail[-1] if tail else "")
        # The exit codes of io/README.md "Exit codes"; a negative code is a signal (a crash).
        kind = {2: "bad input", 3: "could not solve this input"}.get(
            code, "crashed (signal %d)" % -code if code < 0 else "internal failure")
        raise HexWebError("hexweb run failed (%s, exit code %d): %s" % (kind, code, why))


def _is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _read_json(path):
    """A JSON file hexweb wrote; a damaged one (truncated, hand-edited) is a HexWebError naming
    the file, never a Python traceback in the user's report view."""
    try:
        with open(path, "rb") as f:
            return json.loads(f.read().decode("utf-8"))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError) as e:
        raise HexWebError("%s: cannot be read: %s" % (path, e))


def read_web(path):
    """web.json (hexweb-web/1), checked before anything is added to the document: "vertices" a
    list of [x, y, z] finite numbers, every polyline with "family" 1..3, an integer "index" and
    "vertices" ids in range. Raises HexWebError naming the file and the field."""
    web = _read_json(path)

    def bad(field, what):
        raise HexWebError("%s: %s must be %s" % (path, field, what))

    if not isinstance(web, dict):
        bad("the file", "a JSON object")
    if web.get("format") != "hexweb-web/1":
        bad("\"format\"", "\"hexweb-web/1\"")
    if web.get("units", "m") not in MM_PER_UNIT:
        bad("\"units\"", "one of " + ", ".join(sorted(MM_PER_UNIT)))
    vertices = web.get("vertices")
    if not isinstance(vertices, list) or not vertices:
        bad("\"vertices\"", "a non-empty list")
    for k, v in enumerate(vertices):
        if not (isinstance(v, list) and len(v) == 3 and all(_is_number(c) for c in v)):
            bad("vertices[%d]" % k, "[x, y, z] with finite numbers")
    polylines = web.get("polylines")
    if not isinstance(polylines, list):
        bad("\"polylines\"", "a list")
    for k, pl in enumerate(polylines):
        if not isinstance(pl, dict):
            bad("polylines[%d]" % k, "an object")
        if pl.get("family") not in (1, 2, 3) or isinstance(pl.get("family"), bool):
            bad("polylines[%d].family" % k, "1, 2 or 3")
        if not isinstance(pl.get("index"), int) or isinstance(pl.get("index"), bool):
            bad("polylines[%d].index" % k, "an integer")
        ids = pl.get("vertices")
        if not isinstance(ids, list) or not all(
                isinstance(i, int) and not isinstance(i, bool) and 0 <= i < len(vertices)
                for i in ids):
            bad("polylines[%d].vertices" % k, "a list of vertex ids below %d" % len(vertices))
        props = pl.get("properties", [])
        if not (isinstance(props, list) and all(isinstance(x, str) for x in props)):
            bad("polylines[%d].properties" % k, "a list of strings")
    return web


def _group(doc, parent, name, label):
    g = doc.addObject("App::DocumentObjectGroup", name)
    g.Label = label
    if parent is not None:
        parent.addObject(g)
    return g


def _member_name(pl):
    name = "L%d(%d)" % (pl["family"], pl["index"])
    if pl.get("part", 0):
        name += ".%d" % pl["part"]
    return name


def import_result(doc, out_dir, label="HexWeb", bspline=False):
    """Imports web.json (members: the result, trimmed to the boundary curve when the job trims;
    web-untrimmed.json is not imported), web.step (ribs, nodes) and quality.json of `out_dir` into a
    new group of `doc`; returns the group. Every file is read and checked first: a damaged one
    raises HexWebError naming it, and nothing is added to the document."""
    web = read_web(os.path.join(out_dir, "web.json"))
    step = os.path.join(out_dir, "web.step")
    step_shape = None
    if os.path.isfile(step):
        try:
            step_shape = Part.read(step)  # FreeCAD reads STEP in millimetres
        except Exception as e:  # Part.OCCError, or FreeCAD's Base.FreeCADError
            raise HexWebError("%s: cannot be read: %s" % (step, e))
        if step_shape.isNull() or not (step_shape.Faces or step_shape.Edges):
            raise HexWebError("%s: holds no shape (a damaged file?)" % step)
    qfile = os.path.join(out_dir, "quality.json")
    quality_rows = _quality_rows(qfile) if os.path.isfile(qfile) else None

    scale = MM_PER_UNIT.get(web.get("units", "m"), 1000.0)
    pts = [FreeCAD.Vector(*(scale * c for c in v)) for v in web["vertices"]]
    top = _group(doc, None, "HexWeb", label)
    families = {r: _group(doc, top, "HexWebL%d" % r, "L%d" % r) for r in (1, 2, 3)}
    for pl in web["polylines"]:
        ids = list(pl["vertices"])
        if len(ids) < 2:
            continue
        closed = bool(pl.get("closed", False))
        points = [pts[i] for i in ids]
        if bspline and len(points) >= 3:
            curve = Part.BSplineCurve()
            curve.interpolate(points, PeriodicFlag=closed)
            shape = Part.Wire([curve.toShape()])
        else:
            shape = Part.makePolygon(points + ([points[0]] if closed else []))
        obj = doc.addObject("Part::Feature", "Member")
        obj.Shape = shape
        obj.Label = _member_name(pl)
        for prop, kind, value in (("Family", "App::PropertyInteger", pl["family"]),
                                  ("Index", "App::PropertyInteger", pl["index"]),
                                  ("Properties", "App::PropertyString",
                                   ", ".join(pl.get("properties", [])))):
            obj.addProperty(kind, prop, "HexWeb")
            setattr(obj, prop, value)
        if FreeCAD.GuiUp and obj.ViewObject:
            obj.ViewObject.LineColor = FAMILY_COLORS[pl["family"]]
            obj.ViewObject.LineWidth = 2.0
        families[pl["family"]].addObject(obj)

    if step_shape is not None:
        solids = step_shape.Solids or []
        parts = _group(doc, top, "HexWebParts", "Ribs and nodes")
        named = _named_parts(step, doc) if solids else []
        if named:
            for name, s in named:
                o = doc.addObject("Part::Feature", "Rib" if name.startswith("rib") else "Part")
                o.Shape = s
                o.Label = name
                family = int(re.search(r"L([123])\(", name).group(1))
                if FreeCAD.GuiUp and o.ViewObject:
                    o.ViewObject.ShapeColor = FAMILY_COLORS[family]
                    o.ViewObject.LineColor = FAMILY_COLORS[family]
                parts.addObject(o)
        elif solids:
            for k, s in enumerate(solids):
                o = doc.addObject("Part::Feature", "Part")
                o.Shape = s
                o.Label = "part %d" % (k + 1)
                parts.addObject(o)
        else:
            o = doc.addObject("Part::Feature", "WebStep")
            o.Shape = step_shape
            o.Label = "web.step"
            parts.addObject(o)

    if quality_rows is not None:
        sheet = doc.addObject("Spreadsheet::Sheet", "Quality")
        sheet.Label = "Quality"
        for r, row in enumerate(quality_rows, start=1):
            for c, text in enumerate(row):
                sheet.set("%s%d" % ("ABC"[c], r), "'" + text if text else "")
        top.addObject(sheet)
    doc.recompute()
    return top


_PART_NAME = re.compile(r"^(rib|strip) L[123]\(-?\d+\)(\.\d+)?$")


def _named_parts(step, doc):
    """[(name, shape)] of the solids hexweb named in web.step ("rib L1(12)", "strip L2(5)"), read
    with FreeCAD's STEP importer into a hidden scratch document; [] when the file has none (or the
    importer fails: the caller falls back to the unnamed solids). FreeCAD 0.20 crashes in
    Import.insert on assembly STEP (web.step is one: web / L1..L3) while link groups are on, so
    UseLinkGroup is off during the import and restored after it."""
    try:
        import Import
    except ImportError:
        return []
    grp = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/Import")
    had = "UseLinkGroup" in grp.GetBools()
    old = grp.GetBool("UseLinkGroup", False)
    grp.SetBool("UseLinkGroup", False)
    scratch = None
    named = []
    try:
        scratch = FreeCAD.newDocument("HexWebStep", "HexWebStep", True)  # hidden: no view
        Import.insert(step, scratch.Name)
        for o in scratch.Objects:
            if (o.TypeId == "Part::Feature" and _PART_NAME.match(o.Label)
                    and not o.Shape.isNull()):
                for s in o.Shape.Solids:
                    named.append((o.Label, s.copy()))
    except Exception as e:  # Base.FreeCADError, Part.OCCError
        _log("HexWeb: %s: the names of its parts could not be read (%s)" % (step, e))
        named = []
    finally:
        if scratch is not None:
            FreeCAD.closeDocument(scratch.Name)
        if had:
            grp.SetBool("UseLinkGroup", old)
        else:
            grp.RemBool("UseLinkGroup")
        if doc is not None:
            FreeCAD.setActiveDocument(doc.Name)
            if FreeCAD.GuiUp:
                import FreeCADGui
                FreeCADGui.setActiveDocument(doc.Name)
    return named


def _quality_rows(qfile):
    """The rows of the quality spreadsheet from quality.json, checked."""
    quality = _read_json(qfile)
    if not isinstance(quality, dict) or not isinstance(quality.get("figures", {}), dict):
        raise HexWebError("%s: \"figures\" must be an object" % qfile)
    rows = [("figure", "relative", "absolute")]
    for name, fig in sorted(quality.get("figures", {}).items()):
        if fig is None:
            continue
        if not (isinstance(fig, dict) and _is_number(fig.get("relative"))
                and _is_number(fig.get("absolute"))):
            raise HexWebError("%s: figures.%s must have numbers \"relative\" and \"absolute\""
                              % (qfile, name))
        rows.append((name, "%.4g" % fig["relative"], "%.4g" % fig["absolute"]))
    solver = quality.get("solver", {})
    if not isinstance(solver, dict):
        raise HexWebError("%s: \"solver\" must be an object" % qfile)
    rows.append(("iterations", str(solver.get("iterations", "")), ""))
    rows.append(("termination", str(solver.get("termination", "")), ""))
    rows.append(("vertices", str(quality.get("vertices", "")), ""))
    return rows


def run_on_document(doc=None, object_name=None, options=None, binary=None, work_dir=None,
                    progress=_log):
    """The macro: selection -> STEP -> job -> `hexweb run` -> a new group in `doc`.
    `work_dir` keeps job.json, the STEP file and hexweb's outputs (default: a new temporary
    folder). Returns the group; raises HexWebError with a message for the user."""
    doc = doc or FreeCAD.ActiveDocument
    options = options or Options()
    exe = find_binary(binary)
    label, shape = selected_shape(doc, object_name)
    work_dir = work_dir or tempfile.mkdtemp(prefix="hexweb-freecad-")
    os.makedirs(work_dir, exist_ok=True)
    step = os.path.join(work_dir, "surface.step")
    shape.exportStep(step)
    if not options.name:
        options.name = label
    job = make_job(step, options)
    job_file = os.path.join(work_dir, "job.json")
    with open(job_file, "w") as f:
        json.dump(job, f, indent=2)
    out = os.path.join(work_dir, "out")
    progress("HexWeb: %s, %d vertices, running %s" % (label, options.vertices, exe))
    run_hexweb(exe, job_file, out, progress)
    group = import_result(doc, out, "HexWeb " + label, options.bspline_members)
    progress("HexWeb: imported %s into %s (files in %s)" % (out, group.Label, work_dir))
    return group


def main(doc=None, object_name=None, options=None, binary=None, work_dir=None):
    """Entry point of the macro: reports errors on the report view instead of raising."""
    try:
        return run_on_document(doc, object_name, options, binary, work_dir)
    except HexWebError as e:
        FreeCAD.Console.PrintError("HexWeb: %s\n" % e)
        return None
