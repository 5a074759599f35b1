"""The HexWeb macro's module in real (headless) FreeCAD: a document holding the bundled
tower_top.step surface, hexweb run on it, and the imported group checked: members, their
validity, names and position on the surface; the ribs of a job with ribs, named as web.step names
them; plus the three user errors. The macro in FreeCAD's window: tests/apps/freecad_gui."""

import argparse
import json
import os
import re
import sys
import tempfile
import traceback

# FreeCAD.so: run_freecad.sh sets HEXWEB_FREECAD_LIB (Debian's FreeCAD 0.20 by default).
sys.path.append(os.environ.get("HEXWEB_FREECAD_LIB", "/usr/lib/freecad-python3/lib"))

parser = argparse.ArgumentParser()
parser.add_argument("--hexweb", required=True)
parser.add_argument("--source", required=True)
args = parser.parse_args()
sys.path.insert(0, os.path.join(args.source, "apps", "freecad"))

import FreeCAD  # noqa: E402
import Part  # noqa: E402

import hexweb_freecad as hf  # noqa: E402

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def small_options():
    o = hf.Options()
    o.vertices = 300
    o.max_iterations = 20
    o.families[3] = {"property": "planar", "every": 2, "offset": 0, "weight": 5.0}
    return o


def expect_error(fn, text, what):
    try:
        fn()
    except hf.HexWebError as e:
        check(text in str(e), "%s: message %r lacks %r" % (what, str(e), text))
        print("ok, %s: %s" % (what, e))
        return
    check(False, what + ": no HexWebError")


work = tempfile.mkdtemp(prefix="hexweb-freecad-test-")
try:
    doc = FreeCAD.newDocument("HexWebTest")
    surface = Part.read(os.path.join(args.source, "models", "surfaces", "tower_top.step"))
    tower = doc.addObject("Part::Feature", "Tower")
    tower.Shape = surface
    doc.recompute()

    group = hf.run_on_document(doc, "Tower", small_options(), args.hexweb,
                               os.path.join(work, "run"), progress=lambda line: None)
    check(group is not None and group.TypeId == "App::DocumentObjectGroup", "a group")
    check(group.Label == "HexWeb Tower", "group label %r" % group.Label)
    with open(os.path.join(work, "run", "out", "web.json")) as f:
        web = json.load(f)
    expected = [p for p in web["polylines"] if len(p["vertices"]) >= 2]
    subgroups = {g.Label: g for g in group.Group if g.TypeId == "App::DocumentObjectGroup"}
    check(set(["L1", "L2", "L3"]) <= set(subgroups), "family groups %s" % sorted(subgroups))
    members = [m for r in ("L1", "L2", "L3") for m in subgroups[r].Group]
    check(len(members) == len(expected) and len(members) > 30,
          "members %d, polylines %d" % (len(members), len(expected)))
    pattern = re.compile(r"^L([123])\((-?\d+)\)(\.\d+)?$")
    labels = set()
    face = surface.Faces[0]
    worst = 0.0
    for r in (1, 2, 3):
        for m in subgroups["L%d" % r].Group:
            match = pattern.match(m.Label)
            check(match is not None and int(match.group(1)) == r, "member label %r" % m.Label)
            check(m.Family == r, "%s: Family %d" % (m.Label, m.Family))
            labels.add(m.Label)
            check(m.Shape.isValid() and m.Shape.ShapeType == "Wire", "%s: valid wire" % m.Label)
            check(len(m.Shape.Edges) >= 1, "%s: edges" % m.Label)
            for v in m.Shape.Vertexes[:3]:
                worst = max(worst, face.distToShape(Part.Vertex(v.Point))[0])
    check(len(labels) == len(members), "labels unique (%d of %d)" % (len(labels), len(members)))
    # Members lie on the design surface (in FreeCAD's millimetres: the metres of hexweb scaled).
    diag = surface.BoundBox.DiagonalLength
    check(worst < 1e-3 * diag, "members on the surface: %.3g mm off, diagonal %.3g mm"
          % (worst, diag))
    print("members on the surface: worst %.3g mm off, diagonal %.3g mm" % (worst, diag))
    # Each member has as many edges as its polyline.
    by_label = {hf._member_name(p): p for p in expected}
    for m in members[:10]:
        p = by_label[m.Label]
        n = len(p["vertices"]) - (0 if p.get("closed") else 1)
        check(len(m.Shape.Edges) == n, "%s: %d edges, polyline %d" % (m.Label, len(m.Shape.Edges), n))
    sheets = [o for o in group.Group if o.TypeId == "Spreadsheet::Sheet"]
    check(len(sheets) == 1, "one quality sheet")
    if sheets:
        names = [sheets[0].get("A%d" % k) for k in range(2, 6)]
        check("planarity" in names, "quality sheet rows %s" % names)
    print("ok, %d members, max distance to the surface %.3g mm" % (len(members), worst))

    # Members as B-splines from the same result.
    g2 = hf.import_result(doc, os.path.join(work, "run", "out"), "HexWeb splines", bspline=True)
    spl = [m for g in g2.Group if g.TypeId == "App::DocumentObjectGroup"
           and not g.Label.startswith("Ribs and nodes") for m in g.Group]
    check(len(spl) == len(members), "B-spline members")
    check(all(m.Shape.isValid() for m in spl), "B-spline members valid")
    check(any(e.Curve.TypeId == "Part::GeomBSplineCurve" for m in spl for e in m.Shape.Edges),
          "B-spline curves")

    # Ribs and nodes from web.step, when the run wrote one (here two boxes stand in for them).
    import shutil
    with_step = os.path.join(work, "with_step")
    shutil.copytree(os.path.join(work, "run", "out"), with_step)
    Part.makeCompound([Part.makeBox(100, 200, 300),
                       Part.makeBox(50, 50, 50, FreeCAD.Vector(500, 0, 0))]).exportStep(
        os.path.join(with_step, "web.step"))
    g3 = hf.import_result(doc, with_step, "HexWeb with step")
    # FreeCAD keeps labels unique per document: the group may be "Ribs and nodes001".
    parts = [g for g in g3.Group if g.Label.startswith("Ribs and nodes")]
    check(len(parts) == 1 and len(parts[0].Group) == 2, "ribs and nodes group from web.step")
    if parts:
        vol = sum(o.Shape.Volume for o in parts[0].Group)
        check(abs(vol - (100 * 200 * 300 + 50 ** 3)) < 1e-3 * vol, "web.step solids volume %g" % vol)

    # Ribs (export.profiles) from the dialog's rib depth: named "rib L1(12)" as web.step names
    # them, read with Import.insert (UseLinkGroup off while it runs, restored after).
    check("profiles" not in hf.make_job("s.step", small_options())["export"], "no ribs by default")
    ribbed = small_options()
    ribbed.rib_depth, ribbed.rib_thickness = 0.1, 0.02
    check(hf.make_job("s.step", ribbed)["export"].get("profiles")
          == {"depth": 0.1, "thickness": 0.02}, "job: export.profiles from rib depth, thickness")
    g4 = hf.run_on_document(doc, "Tower", ribbed, args.hexweb, os.path.join(work, "ribs"),
                            progress=lambda line: None)
    ribs = [o for g in g4.Group if g.Label.startswith("Ribs and nodes") for o in g.Group]
    with open(os.path.join(work, "ribs", "out", "web.step")) as f:
        step_ribs = sorted(set(re.findall(r"PRODUCT\('(rib L[123]\(-?\d+\)(?:\.\d+)?)'",
                                          f.read())))
    check(len(ribs) > 10 and sorted(o.Label for o in ribs) == step_ribs,
          "%d ribs named as web.step's %d rib products" % (len(ribs), len(step_ribs)))
    check(all(o.Shape.isValid() and len(o.Shape.Solids) == 1 for o in ribs), "ribs: solids")
    check("UseLinkGroup" not in FreeCAD.ParamGet(
        "User parameter:BaseApp/Preferences/Mod/Import").GetBools(), "UseLinkGroup restored")
    check(FreeCAD.ActiveDocument.Name == doc.Name and len(FreeCAD.listDocuments()) == 1,
          "the scratch document of the STEP import closed")
    print("ok, %d named ribs" % len(ribs))

    # User errors.
    expect_error(lambda: hf.find_binary(os.path.join(work, "no-hexweb")), "not found",
                 "missing binary")
    old = os.environ.get("PATH", "")
    os.environ["PATH"] = work
    os.environ.pop("HEXWEB_BIN", None)
    expect_error(lambda: hf.find_binary(), "not on PATH", "binary not on PATH")
    os.environ["PATH"] = old
    line = doc.addObject("Part::Feature", "JustALine")
    line.Shape = Part.makeLine(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(1000, 0, 0))
    expect_error(lambda: hf.run_on_document(doc, "JustALine", small_options(), args.hexweb,
                                            os.path.join(work, "line")),
                 "not a surface", "non-surface selection")
    bad = small_options()
    bad.vertices = 7  # a valid job whose footprint has no interior vertex
    expect_error(lambda: hf.run_on_document(doc, "Tower", bad, args.hexweb,
                                            os.path.join(work, "bad"), progress=lambda l: None),
                 "hexweb run failed", "failed run")
    # The macro file itself compiles.
    with open(os.path.join(args.source, "apps", "freecad", "HexWeb.FCMacro")) as f:
        compile(f.read(), "HexWeb.FCMacro", "exec")
except Exception:
    traceback.print_exc()
    failures.append("exception")

if not failures:
    import shutil
    shutil.rmtree(work, ignore_errors=True)
print("FAILED: %d checks" % len(failures) if failures else "PASSED")
sys.stdout.flush()
os._exit(1 if failures else 0)
