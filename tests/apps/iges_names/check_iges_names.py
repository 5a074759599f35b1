# web.igs in FreeCAD 0.20 (issue 14 part 4): `hexweb run` with an export block (IGES, rib
# profiles, cut list) on hill.ply, then FreeCAD's IGES import (Import.insert, the XCAF reader
# behind File > Import) must show one object per member and rib, labelled with the names of the
# cut list (cutlist.csv: each member, and "rib NAME" where it has a rib area), and nothing else.
# Prints the labels FreeCAD shows. Exit 0 when they match.
#   check_iges_names.py --hexweb BIN --source SRC --work DIR
import argparse
import csv
import json
import os
import subprocess
import sys

sys.path.append(os.environ.get("HEXWEB_FREECAD_LIB", "/usr/lib/freecad-python3/lib"))
import FreeCAD  # noqa: E402
import Import  # noqa: E402


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hexweb", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    job = os.path.join(a.work, "job.json")
    with open(job, "w") as f:
        json.dump({"format": "hexweb-job/1", "name": "iges-names",
                   "reference": {"surface": os.path.join(a.source, "models/surfaces/hill.ply")},
                   "lattice": {"vertices": 150},
                   "properties": [{"family": 1, "property": "planar", "weight": 9}],
                   "proximity": {},
                   "export": {"iges": True, "cutlist": True,
                              "profiles": {"depth": 0.3, "thickness": 0.05}}}, f)
    out = os.path.join(a.work, "out")
    subprocess.run(["rm", "-rf", out], check=True)
    r = subprocess.run([a.hexweb, "run", job, "-o", out, "--quiet"])
    if r.returncode != 0:
        fail("hexweb run exited %d" % r.returncode)
    expected = set()
    with open(os.path.join(out, "cutlist.csv")) as f:
        for row in csv.DictReader(f):
            expected.add(row["member"])
            if row["rib_area"]:
                expected.add("rib " + row["member"])
    FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/Import").SetBool("UseLinkGroup", False)
    doc = FreeCAD.newDocument("iges")
    Import.insert(os.path.join(out, "web.igs"), doc.Name)
    labels = [o.Label for o in doc.Objects]
    print("FreeCAD shows %d objects: %s" % (len(labels), ", ".join(sorted(labels))))
    if len(labels) != len(set(labels)):
        fail("labels repeat")
    if set(labels) != expected:
        fail("labels differ from the cut list: missing %s, extra %s"
             % (sorted(expected - set(labels)), sorted(set(labels) - expected)))
    for o in doc.Objects:
        if o.Shape.isNull() or not o.Shape.isValid():
            fail(o.Label + ": empty or invalid shape")
        want = 1 if o.Label.startswith("rib ") else 0
        if len(o.Shape.Solids) != want:
            fail("%s: %d solids" % (o.Label, len(o.Shape.Solids)))
    print("OK: %d members and ribs named as in the cut list" % len(labels))
    sys.exit(0)


main()
