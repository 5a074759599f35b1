"""The Python module (issue 14 part 2): hexweb.run / planar / deform / export / read_web against
the command line's files, the lattice's counts, the paper's planarity of a planar web, the
exceptions with the CLI's messages, progress, cancel, KeyboardInterrupt and a thread pool.

Run by ctest (label python) with PYTHONPATH=<build>/python, HEXWEB_SOURCE_DIR, HEXWEB_BIN.
"""
import concurrent.futures
import copy
import csv
import json
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import hexweb

SRC = pathlib.Path(os.environ.get("HEXWEB_SOURCE_DIR", pathlib.Path(__file__).parents[3]))
BIN = os.environ.get("HEXWEB_BIN", str(SRC / "build" / "bin" / "hexweb"))
JOBS = SRC / "models" / "jobs"
PLANAR = SRC / "models" / "planar"
sys.path.insert(0, str(SRC / "tests" / "io" / "pipeline"))
import same_outputs  # noqa: E402  (the CLI-vs-library comparison, times ignored)


def fig06(vertices=600, **solver):
    """The bundled Fig. 6 job at a smaller size (its reference is a STEP file)."""
    job = json.loads((JOBS / "fig06_planar_web.json").read_text())
    job["lattice"]["vertices"] = vertices
    if solver:
        job["solver"] = solver
    return job


def cli(*args, check=True):
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, check=check)


@pytest.fixture(scope="module")
def small():
    return hexweb.run(fig06(), base_dir=JOBS)


def test_arrays_follow_the_lattice(small):
    r = small
    n = len(r.vertices)
    assert r.vertices.shape == (n, 3) and r.vertices.dtype == np.float64
    assert r.ij.shape == (n, 2) and r.triangles.shape[1] == 3
    assert np.isfinite(r.vertices).all()
    assert n >= 600 and r.quality["vertices"] == n
    assert r.quality["triangles"] == len(r.triangles)
    # Every vertex lies on at most one polyline per family, and consecutive vertices of a family
    # r polyline differ in ij by that family's direction (L1 has constant i, L2 constant j, L3
    # constant i + j): (0, 1), (1, 0) or (1, -1), up to sign.
    dirs = [{(0, 1), (0, -1)}, {(1, 0), (-1, 0)}, {(1, -1), (-1, 1)}]
    edges = {}
    for fam, polylines in enumerate(r.polylines):
        seen = np.zeros(n, dtype=int)
        for p in polylines:
            assert len(p) >= 2
            seen[p] += 1
            for a, b in zip(p[:-1], p[1:]):
                d = tuple(int(x) for x in r.ij[b] - r.ij[a])
                assert d in dirs[fam], (fam, d)
                edges[frozenset((int(a), int(b)))] = fam
        assert seen.max() == 1
    # Each triangle's three edges are polyline edges of the three different families.
    for t in r.triangles:
        fams = {edges[frozenset((int(t[k]), int(t[(k + 1) % 3])))] for k in range(3)}
        assert fams == {0, 1, 2}
    assert 3 * len(r.triangles) <= 2 * len(edges) + len(edges)  # no edge in more than 2 triangles


def test_run_matches_the_cli(small, tmp_path):
    small.write(tmp_path / "py")
    job = tmp_path / "job.json"
    j = fig06()
    j["reference"]["surface"] = str(JOBS / j["reference"]["surface"])
    job.write_text(json.dumps(j))
    cli("run", job, "-o", tmp_path / "cli", "-q")
    py = json.loads((tmp_path / "py" / "quality.json").read_text())
    assert same_outputs.strip_times(py) == same_outputs.strip_times(small.quality)
    # Threaded reductions differ in the last bits between runs: the figures, not the bytes.
    c = json.loads((tmp_path / "cli" / "quality.json").read_text())
    for name, fig in c["figures"].items():
        if isinstance(fig, dict) and fig.get("relative") is not None:
            assert small.figures[name] == pytest.approx(fig["relative"], rel=0.05, abs=1e-4)
    assert sorted(os.listdir(tmp_path / "py")) == sorted(os.listdir(tmp_path / "cli"))
    assert small.verdict == py["triviality"] and "trivial" in small.verdict
    assert small.termination and small.iterations > 0 and not small.cancelled
    t = small.timings
    assert t["total_s"] == pytest.approx(t["load_s"] + t["init_s"] + t["solve_s"])


def test_the_issue_command_from_the_build_tree():
    out = subprocess.run(
        [sys.executable, "-c",
         "import hexweb; r = hexweb.run('models/jobs/fig06_planar_web.json'); print(r.quality)"],
        cwd=SRC, capture_output=True, text=True, check=True)
    assert "'format': 'hexweb-quality/1'" in out.stdout


def test_bad_jobs_raise_the_cli_messages(tmp_path):
    bad = fig06()
    bad["lattice"]["vertices"] = -3
    with pytest.raises(hexweb.InputError) as e:
        hexweb.run(bad, base_dir=JOBS)
    assert "lattice.vertices" in str(e.value) and "<job>" in str(e.value)
    assert isinstance(e.value, ValueError)
    # The same file through the CLI: exit 2 and the same message.
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(bad))
    with pytest.raises(hexweb.InputError) as e:
        hexweb.run(f)
    p = cli("run", f, "-o", tmp_path / "out", check=False)
    assert p.returncode == 2 and str(e.value) in p.stderr
    assert not (tmp_path / "out").exists()
    with pytest.raises(hexweb.InputError, match="missing.json"):
        hexweb.run(tmp_path / "missing.json")
    with pytest.raises(hexweb.InputError, match="reference.surface"):
        hexweb.run({"format": "hexweb-job/1", "reference": {"surface": 3}})
    with pytest.raises(TypeError):
        hexweb.run(42)
    with pytest.raises(hexweb.InputError, match="<planar web>"):
        hexweb.planar({"format": "hexweb-planar/1"})


def test_progress_sees_every_iteration_and_can_stop():
    seen = []
    r = hexweb.run(fig06(max_iterations=200), base_dir=JOBS, progress=seen.append)
    assert len(seen) >= r.iterations > 0
    assert [s["iteration"] for s in seen] == sorted(s["iteration"] for s in seen)
    assert all(np.isfinite(s["energy"]) and s["terms"] for s in seen)
    assert any(k.startswith("planar") for k in seen[-1]["terms"])
    stopped = hexweb.run(fig06(max_iterations=200), base_dir=JOBS,
                         progress=lambda it: it["iteration"] < 2)
    assert stopped.cancelled and stopped.termination == "user-stopped"
    assert stopped.iterations <= 3 and np.isfinite(stopped.vertices).all()


def test_cancel_event_and_exceptions_in_progress():
    ev = threading.Event()
    ev.set()
    r = hexweb.run(fig06(), base_dir=JOBS, cancel=ev)
    assert r.cancelled and r.iterations == 0

    def boom(it):
        raise RuntimeError("from the callback")

    with pytest.raises(RuntimeError, match="from the callback"):
        hexweb.run(fig06(), base_dir=JOBS, progress=boom)
    with pytest.raises(ValueError, match="threads"):
        hexweb.run(fig06(), base_dir=JOBS, threads=0)


def test_keyboard_interrupt_stops_a_solve():
    # One level (the iteration numbers restart on every level of nested iteration), no stop
    # before max_iterations.
    job = fig06(2000, levels=1, max_iterations=150, stop="energy", gradient_tolerance=1e-300,
                function_tolerance=1e-300, step_tolerance=1e-300)
    t0 = time.perf_counter()
    full = hexweb.run(job, base_dir=JOBS)
    full_s = time.perf_counter() - t0
    assert full.iterations > 20, "the job must run long enough to be interrupted"
    timer = threading.Timer(0.25 * full_s, lambda: os.kill(os.getpid(), signal.SIGINT))
    seen = []
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        hexweb.run(job, base_dir=JOBS, progress=lambda it: seen.append(it["iteration"]))
    stopped_s = time.perf_counter() - t0
    timer.join()
    # Fired at a quarter of the full run's time: well before its last iteration (iterations,
    # not seconds, since ctest runs other tests beside this one).
    assert max(seen, default=0) < 0.75 * full.iterations, (seen, full.iterations, stopped_s)


def test_thread_pool_variants_match_sequential():
    jobs = []
    for k, w in enumerate([0.5, 1, 2, 4]):
        j = fig06(500)
        j["name"] = "variant-%d" % k
        j["proximity"]["weight"] = w
        jobs.append(j)
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        parallel = list(pool.map(lambda j: hexweb.run(j, base_dir=JOBS), jobs))
    for j, p in zip(jobs, parallel):
        s = hexweb.run(j, base_dir=JOBS)
        assert p.name == j["name"] and len(p.vertices) == len(s.vertices)
        for name, value in s.figures.items():
            assert p.figures[name] == pytest.approx(value, rel=0.05, abs=1e-4), name


def test_planar_web_is_planar_and_matches_the_cli(tmp_path):
    f = PLANAR / "fig05_normal_planes.json"
    r = hexweb.planar(f)
    # Prop. 1: the polylines of a web sampled from three plane families lie in their planes.
    for fam in r.quality["families"]:
        assert fam["planarity"]["relative"] < 1e-9
    for polylines in r.polylines:
        for p in polylines:
            if len(p) < 4:
                continue
            pts = r.vertices[p] - r.vertices[p].mean(axis=0)
            assert np.linalg.svd(pts, compute_uv=False)[2] < 1e-7 * np.ptp(r.vertices, axis=0).max()
    assert r.constraints["format"] == "hexweb-planar-constraints/1"
    r.write(tmp_path / "py")
    cli("planar", f, "-o", tmp_path / "cli", "-q")
    assert same_outputs.main(str(tmp_path / "py"), str(tmp_path / "cli")) == 0
    # The same file as a dict.
    d = hexweb.planar(json.loads(f.read_text()), base_dir=PLANAR)
    assert np.array_equal(d.vertices, r.vertices)


def test_deform_reaches_its_targets_and_matches_the_cli(tmp_path):
    f = PLANAR / "fig13_b1_euclidean.json"
    r = hexweb.deform(f)
    s = r.summary
    assert s["success"] and s["constraints_satisfied"]
    for t in s["targets"]:
        assert t["distance"] < 0.01 * s["bbox_diagonal"]
    r.write(tmp_path / "py")
    cli("deform", f, "-o", tmp_path / "cli", "-q")
    assert same_outputs.main(str(tmp_path / "py"), str(tmp_path / "cli")) == 0


def test_export_writes_what_the_cli_writes(small, tmp_path):
    s = hexweb.export(small, tmp_path / "py")
    assert {"web.step", "web.igs", "cutlist.csv", "nodes.csv"} <= set(s["files"])
    assert s["members"] > 0
    # Members in the cut list: one row per polyline of every family.
    with open(tmp_path / "py" / "cutlist.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert sum(len(f) for f in small.polylines) <= len(rows)
    small.write(tmp_path / "run")
    cli("export", tmp_path / "run" / "web.json", "-o", tmp_path / "cli", "-q")
    for name in ("cutlist.csv", "nodes.csv", "layout.svg"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    # From a web.json path with an export block as a dict: only what it asks for.
    only = hexweb.export(tmp_path / "run" / "web.json", tmp_path / "only",
                         {"step": True, "iges": False, "layout": False, "cutlist": False})
    assert only["files"] == ["web.step"]
    with pytest.raises(hexweb.InputError, match="export"):
        hexweb.export(small, tmp_path / "bad", {"step": "yes"})
    # The script's stdout stays its own: OCCT's translators print nothing there.
    quiet = subprocess.run([sys.executable, "-c", "import hexweb, sys; hexweb.export(sys.argv[1], "
                            "sys.argv[2])", str(tmp_path / "run" / "web.json"),
                            str(tmp_path / "quiet")], capture_output=True, text=True, check=True)
    assert quiet.stdout == "" and (tmp_path / "quiet" / "web.igs").exists()
    assert not (tmp_path / "bad").exists()
    # FreeCAD's OCCT reads the STEP back and finds valid shapes, when it is installed.
    fc = pathlib.Path("/usr/lib/freecad-python3/lib")
    if fc.exists():
        code = ("import sys; sys.path.append('%s'); import FreeCAD, Part; s = Part.Shape(); "
                "s.read(sys.argv[1]); print(len(s.Faces), s.isValid())" % fc)
        out = subprocess.run([sys.executable, "-c", code, str(tmp_path / "py" / "web.step")],
                             capture_output=True, text=True, check=True).stdout.split()
        assert int(out[-2]) > 0 and out[-1] == "True"


def test_read_web(small, tmp_path):
    small.write(tmp_path / "run")
    w = hexweb.read_web(tmp_path / "run" / "web.json")
    assert np.allclose(w.vertices, small.vertices, atol=1e-9)
    assert np.array_equal(w.triangles, small.triangles)
    with pytest.raises(hexweb.InputError, match="nothing.json"):
        hexweb.read_web(tmp_path / "nothing.json")


def test_readme_python_block(tmp_path):
    """README.md's Python example under "Using it", as it stands, in a temporary folder."""
    text = (SRC / "README.md").read_text()
    section = text[text.index("## Using it"):]
    block = section[section.index("```python\n") + len("```python\n"):]
    block = block[:block.index("```")]
    (tmp_path / "models").symlink_to(SRC / "models")
    out = subprocess.run([sys.executable, "-c", block], cwd=tmp_path, capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stderr[-2000:]
    for f in ("out/py-fig06/web.json", "out/py-fig06/quality.json", "out/py-fig06-cad/web.step"):
        assert (tmp_path / f).stat().st_size > 0, f


def test_sweep_example(tmp_path):
    """apps/python/sweep.py: every variant's folder and the summary table."""
    out = subprocess.run([sys.executable, str(SRC / "apps" / "python" / "sweep.py"), "--vertices",
                          "400", "700", "--proximity", "1", "2", "-o", str(tmp_path)],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-2000:]
    with open(tmp_path / "summary.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 4
    for row in rows:
        assert row["termination"] in ("converged", "max-iterations"), row
        assert (tmp_path / row["variant"] / "web.json").exists()
        assert float(row["planarity"]) < 0.009  # Fig. 11's planarity column, all families planar
        assert row["trivial"] == "False"
    assert "| variant |" in (tmp_path / "summary.md").read_text()
