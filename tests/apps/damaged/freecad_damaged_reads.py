"""The FreeCAD macro's reads of hexweb's output (issue 12): a folder written by `hexweb run`,
then damaged copies of web.json, quality.json and web.step. Each must raise HexWebError naming
the damaged file, and leave the document as it was (nothing half-imported); the undamaged
folder imports. Also: exit codes 2 and 3 and a crash of hexweb are told apart in the message.
Run with Debian's /usr/bin/python3 (FreeCAD 0.20's module path appended)."""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.append(os.environ.get("HEXWEB_FREECAD_LIB", "/usr/lib/freecad-python3/lib"))
parser = argparse.ArgumentParser()
parser.add_argument("--hexweb", required=True)
parser.add_argument("--source", required=True)
args = parser.parse_args()
args.source = os.path.abspath(args.source)
sys.path.insert(0, os.path.join(args.source, "apps", "freecad"))

import FreeCAD  # noqa: E402

import hexweb_freecad as hf  # noqa: E402

failures = []


def check(cond, what):
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)


work = tempfile.mkdtemp(prefix="hexweb-freecad-damaged-")
try:
    job = {"format": "hexweb-job/1",
           "reference": {"surface": os.path.join(args.source, "models", "surfaces", "tower_top.step")},
           "lattice": {"vertices": 200},
           "properties": [{"family": 1, "property": "planar"}, {"family": 2, "property": "planar"}],
           "proximity": {"weight": 1}, "solver": {"max_iterations": 3},
           "export": {"step": True}}
    job_file = os.path.join(work, "job.json")
    with open(job_file, "w") as f:
        json.dump(job, f)
    good = os.path.join(work, "good")
    hf.run_hexweb(args.hexweb, job_file, good, progress=lambda line: None)
    for name in ("web.json", "quality.json", "web.step"):
        check(os.path.isfile(os.path.join(good, name)), "hexweb wrote " + name)

    doc = FreeCAD.newDocument("Damaged")
    group = hf.import_result(doc, good, "good")
    check(group is not None and len(doc.Objects) > 3, "the undamaged folder imports")
    before = len(doc.Objects)

    def damaged(name, change):
        folder = os.path.join(work, "damaged-%d" % len(os.listdir(work)))
        shutil.copytree(good, folder)
        path = os.path.join(folder, name)
        with open(path, "rb") as f:
            data = f.read()
        with open(path, "wb") as f:
            f.write(change(data))
        return folder, path

    def edit_json(fn):
        def change(data):
            value = json.loads(data)
            fn(value)
            return json.dumps(value).encode()
        return change

    def overflow_first_vertex(data):
        at = data.index(b"[", data.index(b'"vertices"')) + 1  # inside the vertex list
        return data[:at] + b"[1e999, 0, 0]," + data[at:]

    cases = [
        ("web.json", lambda d: d[: len(d) // 2], "truncated web.json", "cannot be read"),
        ("web.json", lambda d: b"\xff\xfe" + d, "web.json that is not UTF-8", "cannot be read"),
        ("web.json", edit_json(lambda w: w["vertices"].__setitem__(0, [1, 2])),
         "a vertex with two coordinates", "vertices[0]"),
        ("web.json", overflow_first_vertex, "a coordinate that overflows to infinity", "vertices[0]"),
        ("web.json", edit_json(lambda w: w["polylines"][0]["vertices"].append(10 ** 9)),
         "a polyline vertex id out of range", "polylines[0].vertices"),
        ("web.json", edit_json(lambda w: w["polylines"][0].__setitem__("family", 7)),
         "a family out of range", "polylines[0].family"),
        ("web.json", edit_json(lambda w: w.__setitem__("format", "other")), "another format",
         "\"format\""),
        ("quality.json", lambda d: d[:-10], "truncated quality.json", "cannot be read"),
        ("quality.json", edit_json(lambda q: q.__setitem__("figures", {"planarity": {"relative": "x"}})),
         "a figure that is not a number", "figures.planarity"),
        ("web.step", lambda d: d[: len(d) // 3], "truncated web.step", "web.step"),
        ("web.step", lambda d: b"garbage\n" * 100, "web.step that is not STEP", "web.step"),
    ]
    for name, change, what, text in cases:
        folder, path = damaged(name, change)
        try:
            hf.import_result(doc, folder, what)
            check(False, what + ": no HexWebError")
        except hf.HexWebError as e:
            check(path in str(e) and text in str(e), "%s: %s" % (what, e))
        except Exception as e:  # noqa: BLE001 - any other exception is the failure we look for
            check(False, "%s: %s instead of HexWebError: %s" % (what, type(e).__name__, e))
        check(len(doc.Objects) == before, what + ": nothing added to the document")

    # hexweb's exit codes in the macro's message (io/README.md "Exit codes").
    fake = os.path.join(work, "fake-hexweb")
    for code, text in ((2, "bad input"), (3, "could not solve"), (-11, "crashed")):
        with open(fake, "w") as f:
            f.write("#!/bin/sh\necho 'hexweb: the reason' >&2\n" +
                    ("kill -SEGV $$\n" if code < 0 else "exit %d\n" % code))
        os.chmod(fake, 0o755)
        try:
            hf.run_hexweb(fake, job_file, os.path.join(work, "never"), progress=lambda line: None)
            check(False, "exit %d: no HexWebError" % code)
        except hf.HexWebError as e:
            check(text in str(e) and "the reason" in str(e), "exit %d: %s" % (code, e))
finally:
    shutil.rmtree(work, ignore_errors=True)

print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
