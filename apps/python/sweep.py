#!/usr/bin/env python3
"""Design variants of a hexweb job from a Python loop, solved in a thread pool.

Varies the lattice size and the weight of closeness to the reference of a job (by default the
bundled Fig. 6 planar tower top), runs every variant with hexweb.run (the solves release the
GIL, so the pool's threads solve in parallel), writes each variant's folder (what
`hexweb run` writes) and a summary table, summary.csv and summary.md, with the Fig. 11 figures,
the Fig. 4 verdict and the time of each variant.

    PYTHONPATH=build/python python3 apps/python/sweep.py -o out/sweep
    PYTHONPATH=build/python python3 apps/python/sweep.py --job my_job.json \\
        --vertices 800 1600 --proximity 0.5 1 2 --workers 2 -o out/mine
"""
import argparse
import concurrent.futures
import copy
import csv
import json
import os
import pathlib
import sys
import time

import hexweb

HERE = pathlib.Path(__file__).resolve().parent
DEFAULT_JOB = HERE.parent.parent / "models" / "jobs" / "fig06_planar_web.json"
COLUMNS = ["max_kappa_g", "planarity", "circularity", "fairness_ii", "fairness_iii",
           "proximity", "boundary"]


def variants(job, vertices, proximity):
    """One job dict per (lattice size, closeness weight); relative paths stay the base job's."""
    for v in vertices:
        for w in proximity:
            j = copy.deepcopy(job)
            j["name"] = "%s-v%d-p%g" % (job.get("name", "job"), v, w)
            j.setdefault("lattice", {})["vertices"] = v
            j.setdefault("proximity", {})["weight"] = w
            yield j


def solve(job, base_dir, out):
    t0 = time.perf_counter()
    r = hexweb.run(job, base_dir=base_dir)
    r.write(out / job["name"])
    row = {"variant": job["name"], "vertices": len(r.vertices),
           "iterations": r.iterations, "termination": r.termination,
           "trivial": (r.verdict or {}).get("trivial"), "wall_s": time.perf_counter() - t0}
    row.update({c: r.figures.get(c) for c in COLUMNS})
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--job", default=str(DEFAULT_JOB), help="base job (hexweb-job/1)")
    ap.add_argument("--vertices", type=int, nargs="+", default=[1500, 3000])
    ap.add_argument("--proximity", type=float, nargs="+", default=[0.5, 1.0, 2.0])
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    ap.add_argument("-o", "--output", required=True, help="folder for the variants and tables")
    a = ap.parse_args()
    job_path = pathlib.Path(a.job)
    try:
        base = json.loads(job_path.read_text())
    except (OSError, ValueError) as e:
        sys.exit("sweep.py: %s: %s" % (job_path, e))
    out = pathlib.Path(a.output)
    out.mkdir(parents=True, exist_ok=True)
    jobs = list(variants(base, a.vertices, a.proximity))
    rows = []
    t0 = time.perf_counter()
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.workers) as pool:
        futures = {pool.submit(solve, j, job_path.parent, out): j["name"] for j in jobs}
        for f in concurrent.futures.as_completed(futures):
            try:
                rows.append(f.result())
            except (hexweb.InputError, hexweb.SolveError) as e:
                rows.append({"variant": futures[f], "termination": "error: %s" % e})
            print("sweep.py: %s done" % futures[f], file=sys.stderr)
    rows.sort(key=lambda r: r["variant"])
    fields = ["variant", "vertices", "iterations", "termination", "trivial"] + COLUMNS + ["wall_s"]
    with open(out / "summary.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)

    def cell(v):
        return "" if v is None else ("%.4g" % v if isinstance(v, float) else str(v))

    md = ["| " + " | ".join(fields) + " |", "|" + "---|" * len(fields)]
    md += ["| " + " | ".join(cell(r.get(k)) for k in fields) + " |" for r in rows]
    (out / "summary.md").write_text("\n".join(md) + "\n")
    print("\n".join(md))
    print("sweep.py: %d variants in %.1f s with %d workers -> %s"
          % (len(rows), time.perf_counter() - t0, a.workers, out), file=sys.stderr)
    return 1 if any(str(r.get("termination", "")).startswith("error") for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
