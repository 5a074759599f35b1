# Opens hexweb's exported web.step, web.igs and layout.step in FreeCAD (headless) and checks
# them: every shape valid, the expected number of solids, each rib solid's two largest faces
# planar, parallel and one material thickness apart. Exit 0 when all hold.
import json
import os
import sys

# FreeCAD.so: run_freecad.sh sets HEXWEB_FREECAD_LIB (Debian's FreeCAD 0.20 by default).
sys.path.append(os.environ.get("HEXWEB_FREECAD_LIB", "/usr/lib/freecad-python3/lib"))
import FreeCAD  # noqa: E402
import Part  # noqa: E402

def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)

def check_file(path, solids_expected, thickness, check_ribs):
    shape = Part.Shape()
    shape.read(path)
    if shape.isNull():
        fail(path + ": empty shape")
    if not shape.isValid():
        fail(path + ": shape not valid")
    solids = shape.Solids
    if len(solids) != solids_expected:
        fail("%s: %d solids, expected %d" % (path, len(solids), solids_expected))
    for k, s in enumerate(solids):
        if not s.isValid() or s.Volume <= 0:
            fail("%s: solid %d invalid or empty" % (path, k))
        if not check_ribs:
            continue
        faces = sorted(s.Faces, key=lambda f: -f.Area)
        a, b = faces[0], faces[1]
        for f in (a, b):
            if not isinstance(f.Surface, Part.Plane):
                fail("%s: solid %d: cap face is %s, not planar" % (path, k, type(f.Surface)))
        na, nb = a.Surface.Axis, b.Surface.Axis
        if abs(abs(na.dot(nb)) - 1) > 1e-9:
            fail("%s: solid %d: caps not parallel" % (path, k))
        d = abs((b.Surface.Position - a.Surface.Position).dot(na))
        if abs(d - thickness) > 1e-6 * max(1.0, thickness):
            fail("%s: solid %d: caps %.9g apart, expected %.9g" % (path, k, d, thickness))
    return len(solids)

def main():
    d = sys.argv[1]
    exp = json.load(open(os.path.join(d, "expected.json")))
    t = exp["thickness_mm"]
    for name in ("height", "cylinder"):
        e = exp[name]
        base = os.path.join(d, name)
        check_file(os.path.join(base, "web.step"), e["solids"], t, True)
        check_file(os.path.join(base, "web.igs"), e["solids"], t, True)
        check_file(os.path.join(base, "layout.step"), e["solids"], t, True)
        print("%s: web.step, web.igs, layout.step ok (%d rib solids)" % (name, e["solids"]))
    sys.exit(0)

if __name__ == "__main__":
    try:
        main()
    except SystemExit:
        raise
    except Exception as ex:  # FreeCAD errors must fail the test
        fail(repr(ex))
