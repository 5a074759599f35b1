#!/usr/bin/env python3
"""hexweb against a Ceres build of the same functional (issues 15 and 18), side by side.

Same job, same start web (hexweb's own, `hexweb run` with no iteration, one level), same
machine. hexweb-ceres-peer (apps/bench/ceres_peer.cpp) builds the job's functional on Ceres'
Levenberg-Marquardt with CGNR + Jacobi (`cgnr`) or sparse normal Cholesky through SuiteSparse
(`sparse`). One measuring code for every web: `hexweb check` for the figures and the peer's
`--measure` for the energy E (paper eq. (9), planes fitted; distances exact).

Cases (BENCH_CASES, default "planar geodesic"):
  planar    the dome web of bench_solver_paths: z = 0.9 - 0.25x^2 - 0.18y^2 + 0.05xy as a
            121 x 93 grid mesh, footprint lattice, init closest, planar x3 (w 9), fairing III
            (0.01), proximity (1); BENCH_PLANAR_SIZES (default "5000 20000"; 80000 adds ~15 min)
  geodesic  three geodesic families through the closed curve of Fig. 7 (w 8e-5), fairing II
            (1), the curve on the web (1); BENCH_GEODESIC_SIZES (default "8000 20000")
Runs per case and size (BENCH_REPS, default 3, above 10,000 vertices BENCH_REPS_LARGE, default
1; medians of the solve times, the rest from the last run; a run stopped by its time limit is
not repeated): hexweb with its defaults (block-Jacobi PCG with truncated steps and the exact
finish) and with the former default (`former`: vertex-decoupled, pcg_model_tolerance 0; not
with BENCH_FORMER=0), one level and
the default levels, at most 100 iterations; Ceres
cgnr and sparse, at most 100 iterations. With levels, hexweb's "solve s" and "its" are the
finest level's (quality.json) and "wall s" covers every level: compare wall there.
Target runs: hexweb's solve time includes its per-iteration check of the targets (with `stop:
energy`, the planarity figure alone), the peer's excludes its planarity probe; the
closest-point work is solve time on both sides (hexweb's updates, the peer's patch checks). Planar also: the time to planarity <= 1e-5 (hexweb
`targets`, the peer `--target-planarity`).
"time to E": when a run's energy first came within 1% of the other solver's final E (from the
per-iteration energies: Ceres' trace, hexweb's progress lines of the one-level runs).

  bench_ceres_peer.py HEXWEB PEER
"""
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_dome import write_dome  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))
hexweb, peer = (os.path.abspath(a) for a in sys.argv[1:3])
reps = int(os.environ.get("BENCH_REPS", "3"))
reps_large = int(os.environ.get("BENCH_REPS_LARGE", "1"))  # above 10,000 vertices
peer_limit = os.environ.get("BENCH_CERES_TIME_LIMIT", "300")  # seconds per Ceres run
cases = os.environ.get("BENCH_CASES", "planar geodesic").split()
sizes = {"planar": [int(n) for n in os.environ.get("BENCH_PLANAR_SIZES", "5000 20000").split()],
         "geodesic": [int(n) for n in os.environ.get("BENCH_GEODESIC_SIZES", "8000 20000").split()]}
work = tempfile.mkdtemp(prefix="hexweb-bench-ceres.")

FORMER = {"pcg_preconditioner": "vertex-decoupled", "pcg_model_tolerance": 0}
paths = [("default", {})] + ([("former", FORMER)] if os.environ.get("BENCH_FORMER", "1") != "0" else [])


def job(case, n, solver):
    if case == "planar":
        j = {"reference": {"surface": os.path.join(work, "dome.obj")},
             "lattice": {"domain": "footprint", "vertices": n},
             "init": {"method": "closest"},
             "properties": [{"family": r, "property": "planar", "weight": 9} for r in (1, 2, 3)],
             "fairing": [{"family": [1, 2, 3], "order": 3, "weight": 0.01}],
             "proximity": {"mode": "web-to-reference", "weight": 1}}
    else:
        j = {"reference": {"boundary": os.path.join(SRC, "models/surfaces/fig07_boundary.json")},
             "lattice": {"vertices": n},
             "properties": [{"family": r, "property": "geodesic", "weight": 8e-5} for r in (1, 2, 3)],
             "fairing": [{"family": [1, 2, 3], "order": 2, "weight": 1}],
             "boundary": {"weight": 1}}
    j.update({"format": "hexweb-job/1", "name": case, "units": "m", "solver": solver})
    path = os.path.join(work, "job-%s-%d-%d.json" % (case, n, abs(hash(json.dumps(solver))) % 10**8))
    json.dump(j, open(path, "w"))
    return path


def run(cmd):
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("bench-ceres-peer: %s failed (%d):\n%s" % (" ".join(cmd), p.returncode, p.stderr))
    return p, time.time() - t0


def hexweb_run(jobfile, out):
    p, wall = run([hexweb, "run", jobfile, "-o", out])
    q = json.load(open(os.path.join(out, "quality.json")))
    trace = []  # (seconds of this level, E): the progress lines
    for m in re.finditer(r"^iter +\d+ +ok +E ([-+.\deE]+) .*? ([.\d]+) s \|", p.stderr, re.M):
        trace.append((float(m.group(2)), float(m.group(1))))
    web = os.path.join(out, "web-untrimmed.json" if q.get("trimmed") else "web.json")
    return {"wall": wall, "solve": q["solver"]["time_s"]["total"], "iterations": q["solver"]["iterations"],
            "message": q["solver"]["message"], "web": web, "trace": trace, "levels": q.get("levels")}


def peer_run(jobfile, start, out, args):
    os.makedirs(out, exist_ok=True)
    rep = os.path.join(out, "report.json")
    _, wall = run([peer, jobfile, start, "-o", os.path.join(out, "web.json"), "--report", rep] + args)
    r = json.load(open(rep))
    return {"wall": wall, "solve": r["solve_s"], "iterations": r["iterations"], "message": r["message"],
            "web": os.path.join(out, "web.json"), "trace": [(t["time_s"], t["energy"]) for t in r["trace"]],
            "target": r.get("target_reached")}


def figures(jobfile, web):
    p, _ = run([hexweb, "check", web, "--job", jobfile, "--json", "--quiet"])
    f = json.loads(p.stdout)["figures"]
    return {k: (v.get("relative") if isinstance(v, dict) else None) for k, v in f.items()}


def time_to(trace, e):
    for t, x in trace:
        if x <= e * 1.01:
            return t
    return None


def fmt(x, f="%.3g"):
    return "-" if x is None else f % x


def capped(r):
    """Stopped by its wall-clock limit: its time is the limit, a repetition would measure it again."""
    return "time limit" in r["message"].lower() or "maximum solver time" in r["message"].lower()


def median_runs(fn, n):
    rs = [fn()]
    while len(rs) < (reps if n <= 10000 else reps_large) and not capped(rs[0]):
        rs.append(fn())
    last = rs[-1]
    last["solve"] = statistics.median(r["solve"] for r in rs)
    last["wall"] = statistics.median(r["wall"] for r in rs)
    if last.get("target"):
        ts = [r["target"]["time_s"] for r in rs if r.get("target")]
        last["target"]["time_s"] = statistics.median(ts)
    return last


def main():
    write_dome(os.path.join(work, "dome.obj"))
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    print("machine: %d cores, %s, load %s; medians of %d (%d above 10k vertices; a run stopped by "
          "its time limit once); Ceres runs stop after %s s" % (os.cpu_count(), cpu, open("/proc/loadavg").read().split()[0], reps,
                               reps_large, peer_limit))
    for case in cases:
        cols = {"planar": ["planarity", "fairness_iii", "proximity"],
                "geodesic": ["max_kappa_g", "fairness_ii", "boundary"]}[case]
        print("\n## %s" % case)
        print("%6s %-22s %8s %8s %5s %11s %9s %9s  %s" % ("#V", "run", "wall s", "solve s", "its",
              "E", "t to E*", "E* of", "  ".join("%9s" % c[:9] for c in cols)))
        for n in sizes[case]:
            start_job = job(case, n, {"levels": 1, "time_limit_s": 1e-9})
            sdir = os.path.join(work, "start")
            hexweb_run(start_job, sdir)
            q = json.load(open(os.path.join(sdir, "quality.json")))
            if q["solver"]["iterations"] != 0:
                sys.exit("bench-ceres-peer: the start run made %d iterations" % q["solver"]["iterations"])
            start = os.path.join(work, "start-%s-%d.json" % (case, n))
            os.replace(os.path.join(sdir, "web-untrimmed.json" if q.get("trimmed") else "web.json"), start)
            runs = {}
            full = {"max_iterations": 100, "stop": "energy", "time_limit_s": 600}
            for path, extra in paths:
                for lv, lvs in (("1 level", {"levels": 1}), ("levels", {})):
                    jf = job(case, n, dict(full, **lvs, **extra))
                    r = median_runs(lambda: hexweb_run(jf, os.path.join(work, "out")), n)
                    kept = os.path.join(work, "w-%d.json" % len(runs))  # out/ is reused
                    os.replace(r["web"], kept)
                    r["web"] = kept
                    runs["hexweb %s, %s" % (path, lv)] = (jf, r)
            for lin in ("cgnr", "sparse"):
                jf = job(case, n, {})
                out = os.path.join(work, "ceres-%s-%s-%d" % (lin, case, n))
                runs["ceres %s" % lin] = (jf, median_runs(
                    lambda: peer_run(jf, start, out, ["--linear", lin, "--time-limit", peer_limit]), n))
            webs = [r["web"] for _, r in runs.values()]
            p, _ = run([peer, job(case, n, {}), start, "--measure", start] + webs)
            energy = json.loads(p.stdout)
            e_start = energy[start]["total"]
            best_ceres = min(energy[runs[k][1]["web"]]["total"] for k in runs if k.startswith("ceres"))
            best_hexweb = min(energy[runs[k][1]["web"]]["total"] for k in runs if k.startswith("hexweb")
                              and "1 level" in k)
            print("%6d %-22s %8s %8s %5s %11.4e" % (n, "start", "", "", "", e_start))
            for name, (jf, r) in runs.items():
                e = energy[r["web"]]["total"]
                other = best_hexweb if name.startswith("ceres") else best_ceres
                tt = time_to(r["trace"], other) if "1 level" in name or name.startswith("ceres") else None
                f = figures(jf, r["web"])
                print("%6d %-22s %8.2f %8.2f %5d %11.4e %9s %9s  %s   %s" % (
                    n, name, r["wall"], r["solve"], r["iterations"], e, fmt(tt, "%.2f"),
                    "hexweb" if name.startswith("ceres") else "ceres",
                    "  ".join("%9s" % fmt(f.get(c)) for c in cols), r["message"][:40]))
            if case == "planar":
                print("%6d  to planarity <= 1e-5:" % n)
                for path, extra in paths:
                    for lv, lvs in (("1 level", {"levels": 1}), ("levels", {})):
                        jf = job(case, n, dict({"max_iterations": 200, "targets": {"planarity": 1e-5},
                                                "stop": "energy", "time_limit_s": 600}, **lvs, **extra))
                        r = median_runs(lambda: hexweb_run(jf, os.path.join(work, "out")), n)
                        print("%6d %-22s %8.2f %8.2f %5d   (finest level's solve and iterations)" % (
                            n, "hexweb %s, %s" % (path, lv), r["wall"], r["solve"], r["iterations"]))
                for lin in ("cgnr", "sparse"):
                    out = os.path.join(work, "ceres-target")
                    r = median_runs(lambda: peer_run(job(case, n, {}), start, out,
                                                     ["--linear", lin, "--target-planarity", "1e-5",
                                                      "--time-limit", peer_limit]), n)
                    t = r.get("target")
                    print("%6d %-22s %8.2f %8s %5s   %s" % (n, "ceres %s" % lin, r["wall"],
                          fmt(t and t["time_s"], "%.2f"), t and t["iteration"] or "-",
                          "reached" if t else "not reached: " + r["message"][:40]))
            sys.stdout.flush()


try:
    main()
finally:
    subprocess.run(["rm", "-rf", work])
