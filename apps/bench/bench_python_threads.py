#!/usr/bin/env python3
"""Benchmark (issue 14): four design variants in a Python thread pool against one variant.

Prints the median wall time of each of four variants alone (on the main thread, one after
another), of the four in sequence and of the four in a ThreadPoolExecutor(4) (the solves
release the GIL; pool threads solve with one thread each), and the ratio pool / one variant:
4 would be no parallelism, 2 all two cores can give.

    PYTHONPATH=build/python python3 apps/bench/bench_python_threads.py [--repetitions 3]
        [--job models/jobs/fig06_planar_web.json] [--vertices N]
"""
import argparse
import concurrent.futures
import copy
import json
import os
import pathlib
import statistics
import time

import hexweb

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--job", default=str(ROOT / "models" / "jobs" / "fig06_planar_web.json"))
    ap.add_argument("--vertices", type=int, default=0, help="lattice.vertices (0: the job's)")
    ap.add_argument("--repetitions", type=int, default=3)
    a = ap.parse_args()
    job_path = pathlib.Path(a.job)
    base = json.loads(job_path.read_text())
    if a.vertices:
        base.setdefault("lattice", {})["vertices"] = a.vertices
    jobs = []
    for k, w in enumerate([0.5, 1.0, 2.0, 4.0]):
        j = copy.deepcopy(base)
        j["name"] = "variant-%d" % k
        j.setdefault("proximity", {})["weight"] = w
        jobs.append(j)

    def solve(j):
        return hexweb.run(j, base_dir=job_path.parent)

    def timed(f):
        t0 = time.perf_counter()
        f()
        return time.perf_counter() - t0

    seq, pool, each = [], [], [[] for _ in jobs]
    for _ in range(a.repetitions):
        t = [timed(lambda j=j: solve(j)) for j in jobs]  # one after another, on the main thread
        for k, x in enumerate(t):
            each[k].append(x)
        seq.append(sum(t))
        with concurrent.futures.ThreadPoolExecutor(4) as ex:
            pool.append(timed(lambda: list(ex.map(solve, jobs))))
    one = statistics.mean(statistics.median(e) for e in each)
    ms, mp = statistics.median(seq), statistics.median(pool)
    r = solve(jobs[1])
    print("job %s, %d vertices, proximity weights 0.5, 1, 2, 4; %d cores, %d repetitions" % (
        job_path.name, len(r.vertices), os.cpu_count(), a.repetitions))
    for k, e in enumerate(each):
        print("variant %d alone             median %.3f s" % (k, statistics.median(e)))
    print("one variant (mean of these)        %.3f s" % one)
    print("four variants in sequence   median %.3f s" % ms)
    print("four variants, thread pool  median %.3f s  = %.2f x one variant, %.2f x faster than "
          "in sequence" % (mp, mp / one, ms / mp))


if __name__ == "__main__":
    main()
