#!/usr/bin/env python3
"""CLI-level mutation test (issue 12): damaged copies of the bundled reference files and job
files through `hexweb run`. Every outcome must be exit 0 (an output folder), exit 2 with a
message on stderr and no output folder, or exit 3 (could not solve) with a message; a signal
(crash) or the hang guard fails the run, and the input is kept in --keep for a reproduction.

  cli_mutation.py HEXWEB [--cases N] [--seed S] [--timeout SECONDS] [--keep DIR]
"""
import argparse, json, os, random, shutil, subprocess, sys, tempfile, time

SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SURFACES = os.path.join(SRC, "models", "surfaces")
SEEDS = [  # (file, what it is)
    ("tower_top.step", "surface"), ("dome.igs", "surface"), ("wave.stl", "surface"),
    ("saddle.obj", "surface"), ("hill.ply", "surface"), ("fig07_boundary.json", "curve"),
    ("job", "job"),  # a small planar job on the tower top (below), itself damaged
]
# The job seed: what a bundled job holds, at a size and iteration count a mutation run can afford
# (a bundled job itself runs for seconds, and a mutation that leaves it valid is not a hang).
JOB_SEED = json.dumps({
    "format": "hexweb-job/1", "name": "mutation-seed", "description": "a planar web",
    "reference": {"surface": "tower_top.step"}, "lattice": {"vertices": 300},
    "properties": [{"family": r, "property": "planar", "weight": 9} for r in (1, 2, 3)],
    "fairing": [{"family": [1, 2, 3], "order": 3, "weight": 0.01}],
    "proximity": {"weight": 1}, "solver": {"max_iterations": 3, "time_limit_s": 20}},
    indent=2).encode()


def mutate(data, rng):
    b = bytearray(data)
    for _ in range(rng.randint(1, 8)):
        if not b:
            break
        i = rng.randrange(len(b))
        op = rng.random()
        if op < 0.4:
            b[i] = rng.randrange(256)
        elif op < 0.65:
            b[i] = ord(rng.choice("0123456789#,.-+eE()[]{}\":/ \n"))
        elif op < 0.8:
            del b[i:i + rng.randint(1, 40)]
        elif op < 0.9:
            b[i:i] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 12)))
        else:  # truncate
            del b[i:]
    return bytes(b)


def job_for(ref, kind):
    reference = {"surface": ref} if kind == "surface" else {"boundary": ref}
    job = {"format": "hexweb-job/1", "reference": reference, "lattice": {"vertices": 300},
           "properties": [{"family": 1, "property": "planar"}, {"family": 2, "property": "planar"}],
           "solver": {"max_iterations": 3}}
    if kind == "surface":
        job["proximity"] = {"weight": 1}
    else:
        job["boundary"] = {"weight": 1}
    return job


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("hexweb")
    ap.add_argument("--cases", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--keep", default=None)
    a = ap.parse_args()
    a.hexweb = os.path.abspath(a.hexweb)
    rng = random.Random(a.seed)
    work = tempfile.mkdtemp(prefix="hexweb-mutation-")
    outcomes, bad = {}, []
    t0 = time.time()
    try:
        for k in range(a.cases):
            name, kind = SEEDS[k % len(SEEDS)]
            seed = JOB_SEED if kind == "job" else open(os.path.join(SURFACES, name), "rb").read()
            data = mutate(seed, rng)
            base = os.path.basename(name)
            if kind == "job":  # the job itself damaged; its reference path made absolute
                data = data.replace(b"tower_top.step", os.path.join(SURFACES, "tower_top.step").encode())
                job_path = os.path.join(work, "case.json")
                open(job_path, "wb").write(data)
            else:
                ref = os.path.join(work, "case" + os.path.splitext(base)[1])
                open(ref, "wb").write(data)
                job_path = os.path.join(work, "job.json")
                json.dump(job_for(ref, kind), open(job_path, "w"))
            out = os.path.join(work, "out")
            shutil.rmtree(out, ignore_errors=True)
            try:
                r = subprocess.run([a.hexweb, "run", job_path, "-o", out, "--quiet"],
                                   capture_output=True, timeout=a.timeout)
                code, err = r.returncode, r.stderr.decode(errors="replace").strip()
            except subprocess.TimeoutExpired:
                code, err = "hang", ""
            ok = (code == 0 and os.path.isdir(out)) or \
                 (code == 2 and err and not os.path.exists(out)) or (code == 3 and err)
            key = code if ok else f"BAD {code}"
            outcomes[key] = outcomes.get(key, 0) + 1
            if not ok:
                bad.append((k, base, code, err.splitlines()[-1][:200] if err else ""))
                if a.keep:
                    os.makedirs(a.keep, exist_ok=True)
                    shutil.copy(job_path, os.path.join(a.keep, f"case{k}_job.json"))
                    if kind != "job":
                        shutil.copy(ref, os.path.join(a.keep, f"case{k}_{base}"))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"{a.cases} cases (seed {a.seed}) in {time.time() - t0:.0f} s: " +
          ", ".join(f"exit {c}: {n}" for c, n in sorted(outcomes.items(), key=str)))
    for k, base, code, err in bad:
        print(f"  case {k} ({base}): exit {code}: {err}")
    print(f"{a.cases - len(bad)} passed, {len(bad)} failed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
