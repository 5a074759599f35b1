#!/usr/bin/env python3
"""Tests of hexweb-ceres-peer, the benchmark's Ceres build of a job's functional.

Oracles, independent of the peer's code: central differences of every residual block
(`--self-test`); closed forms of the energy E = sum_terms w / #summands * sum r^2 on flat webs
(a regular lattice in a plane has planar polylines, vanishing second and third differences and
equal opposite angles, so only the distance terms are left, and a web lifted by h off its plane
is at distance h everywhere: E_prox = w h^2, E_bdry = w h^2); `hexweb check` for the figures of
a solved web; the peer's own report against its `--measure`.

  ceres_peer_test.py HEXWEB PEER FIG07_CURVE
"""
import atexit
import json
import math
import os
import subprocess
import sys
import tempfile

hexweb, peer, fig07 = (os.path.abspath(a) for a in sys.argv[1:4])
work = tempfile.mkdtemp(prefix="hexweb-ceres-peer-test.")
atexit.register(lambda: subprocess.run(["rm", "-rf", work]))
failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


def run(cmd, expect=0):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if expect is not None and p.returncode != expect:
        sys.exit("%s: exit %d\n%s%s" % (" ".join(cmd), p.returncode, p.stdout, p.stderr))
    return p


def write_job(name, body):
    path = os.path.join(work, name + ".json")
    body.update({"format": "hexweb-job/1", "name": name, "units": "m"})
    json.dump(body, open(path, "w"))
    return path


def start_web(jobfile, name):
    """hexweb's start web of the job (one level, no iteration)."""
    j = json.load(open(jobfile))
    j["solver"] = {"levels": 1, "time_limit_s": 1e-9}
    sj = os.path.join(work, name + "-start-job.json")
    json.dump(j, open(sj, "w"))
    out = os.path.join(work, name + "-start")
    run([hexweb, "run", sj, "-o", out, "--quiet"])
    q = json.load(open(os.path.join(out, "quality.json")))
    if q["solver"]["iterations"] != 0:
        sys.exit("%s: the start run made %d iterations" % (sj, q["solver"]["iterations"]))
    return os.path.join(out, "web-untrimmed.json" if q.get("trimmed") else "web.json")


def lifted(web, h, name):
    w = json.load(open(web))
    w["vertices"] = [[x, y, z + h] for x, y, z in w["vertices"]]
    path = os.path.join(work, name)
    json.dump(w, open(path, "w"))
    return path


def measure(jobfile, start, *webs):
    return json.loads(run([peer, jobfile, start, "--measure"] + list(webs)).stdout)


def rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


with open(os.path.join(work, "square.obj"), "w") as o:  # z = 0 over [-2, 2]^2
    o.write("v -2 -2 0\nv 2 -2 0\nv 2 2 0\nv -2 2 0\nf 1 2 3\nf 1 3 4\n")
with open(os.path.join(work, "dome.obj"), "w") as o:
    n = 41
    for j in range(n):
        for i in range(n):
            x, y = -1 + 2 * i / (n - 1), -1 + 2 * j / (n - 1)
            o.write("v %.9f %.9f %.9f\n" % (x, y, 0.9 - 0.25 * x * x - 0.18 * y * y + 0.05 * x * y))
    for j in range(n - 1):
        for i in range(n - 1):
            a = j * n + i + 1
            o.write("f %d %d %d\nf %d %d %d\n" % (a, a + 1, a + n + 1, a, a + n + 1, a + n))
json.dump({"closed": True, "points": [[math.cos(2 * math.pi * k / 200), math.sin(2 * math.pi * k / 200), 0]
                                      for k in range(200)]}, open(os.path.join(work, "circle.json"), "w"))

planar = {"lattice": {"domain": "footprint", "vertices": 600}, "init": {"method": "closest"},
          "properties": [{"family": r, "property": "planar", "weight": 9} for r in (1, 2, 3)],
          "fairing": [{"family": [1, 2, 3], "order": 3, "weight": 0.01}],
          "proximity": {"mode": "web-to-reference", "weight": 1}}
geodesic = {"lattice": {"vertices": 900},
            "properties": [{"family": r, "property": "geodesic", "weight": 8e-5} for r in (1, 2, 3)],
            "fairing": [{"family": [1, 2, 3], "order": 2, "weight": 1}], "boundary": {"weight": 1}}
h = 0.01

def flat_case(name, body, distance_term):
    """A flat web: E = 0; lifted by h off its plane: E of the distance term = w h^2 (w = 1), the
    rest stays 0."""
    jobfile = write_job(name, body)
    s = start_web(jobfile, name)
    up = lifted(s, h, name + "-lifted.json")
    e = measure(jobfile, s, s, up)
    e0, e1 = e[s], e[up]
    check(e0["total"] < 1e-20, "%s: E = %.3g (0)" % (name, e0["total"]))
    check(rel(e1["terms"][distance_term], h * h) < 1e-9, "%s lifted by %g: E_%s = %.12g (w h^2 = %.12g)"
          % (name, h, distance_term, e1["terms"][distance_term], h * h))
    check(all(v < 1e-20 for k, v in e1["terms"].items() if k != distance_term),
          "%s lifted: the other terms stay 0: %s" % (name, e1["terms"]))


# A planar web on a plane; a geodesic web through a circle in its plane.
flat_case("flat-planar", dict(planar, reference={"surface": os.path.join(work, "square.obj")}), "proximity")
flat_case("flat-geodesic", dict(geodesic, reference={"boundary": os.path.join(work, "circle.json")}),
          "boundary")

# The same functional as hexweb's (its production terms as the oracle of the peer's weights,
# counts and scalings): hexweb's term energies of a web against the peer's --measure of it. The
# dome's start (planes fitted on both sides), and the curve's web after 3 hexweb iterations
# (hexweb's boundary rows are its tangent-plane distances, exact only inside a triangle).
dome = write_job("dome", dict(planar, reference={"surface": os.path.join(work, "dome.obj")}))
curve = write_job("curve", dict(geodesic, reference={"boundary": fig07}))
names = {"planar L1": "planar L1", "planar L2": "planar L2", "planar L3": "planar L3",
         "fair III L1 L2 L3": "fair III", "proximity": "proximity", "geodesic all": "geodesic",
         "fair II L1 L2 L3": "fair II", "boundary": "boundary"}
for jobfile, name, its, when in ((dome, "dome", 1e-9, "initial"), (curve, "curve", 3, "final")):
    j = json.load(open(jobfile))
    j["solver"] = {"levels": 1, "max_iterations": its} if its >= 1 else {"levels": 1, "time_limit_s": its}
    hj = os.path.join(work, name + "-hexweb-job.json")
    json.dump(j, open(hj, "w"))
    out = os.path.join(work, name + "-hexweb")
    run([hexweb, "run", hj, "-o", out, "--quiet"])
    q = json.load(open(os.path.join(out, "quality.json")))
    web = os.path.join(out, "web-untrimmed.json" if q.get("trimmed") else "web.json")
    mine = measure(jobfile, start_web(jobfile, name), web)[web]["terms"]
    for t in q["solver"]["terms"]:
        ours, theirs = mine[names[t["term"]]], t[when]
        tol = 1e-3 if t["term"] == "boundary" else 1e-9
        check(abs(ours - theirs) <= tol * abs(theirs) + 1e-24,
              "%s: %s %.12g, hexweb's %s %.12g" % (name, names[t["term"]], ours, when, theirs))

# Curved webs: every Jacobian by central differences, then a solve.
for jobfile, name, fig in ((dome, "dome", "planarity"), (curve, "curve", "boundary")):
    s = start_web(jobfile, name)
    p = run([peer, jobfile, s, "--self-test"], expect=None)
    check(p.returncode == 0, "%s: self-test (central differences)\n%s" % (name, p.stdout.strip()))
    out, rep = os.path.join(work, name + "-peer.json"), os.path.join(work, name + "-report.json")
    for lin in ("cgnr", "sparse"):
        run([peer, jobfile, s, "-o", out, "--report", rep, "--linear", lin, "--max-iterations", "30"])
        r = json.load(open(rep))
        m = measure(jobfile, s, out)[out]["total"]
        check(rel(m, r["final"]["total"]) < 1e-9, "%s %s: --measure of the result %.9g = the report's final E %.9g"
              % (name, lin, m, r["final"]["total"]))
        check(r["final"]["total"] < 0.2 * r["initial"]["total"], "%s %s: E %.3g -> %.3g (below a fifth)"
              % (name, lin, r["initial"]["total"], r["final"]["total"]))
        f0 = json.loads(run([hexweb, "check", s, "--job", jobfile, "--json", "--quiet"]).stdout)["figures"]
        f1 = json.loads(run([hexweb, "check", out, "--job", jobfile, "--json", "--quiet"]).stdout)["figures"]
        check(f1[fig]["relative"] < 0.5 * f0[fig]["relative"], "%s %s: %s %.3g -> %.3g (below half)"
              % (name, lin, fig, f0[fig]["relative"], f1[fig]["relative"]))
        check(all(t["energy"] == t["energy"] for t in r["trace"]), "%s %s: no NaN in the trace" % (name, lin))
        if name == "curve":
            check(r["patches_rebuilt"] > 0, "curve %s: patches rebuilt when feet reached their rim: %d"
                  % (lin, r["patches_rebuilt"]))
    if name == "dome":
        run([peer, jobfile, s, "-o", out, "--report", rep, "--target-planarity", "1e-4"])
        r = json.load(open(rep))
        f1 = json.loads(run([hexweb, "check", out, "--job", jobfile, "--json", "--quiet"]).stdout)["figures"]
        check("target_reached" in r and f1["planarity"]["relative"] <= 1e-4 and r["iterations"] < 30,
              "dome: the stop at planarity 1e-4 after %d iterations, hexweb check: %.3g"
              % (r["iterations"], f1["planarity"]["relative"]))

# What it does not build is refused, naming the field.
bad = write_job("bad", {"reference": {"surface": os.path.join(work, "dome.obj")},
                        "lattice": {"domain": "footprint", "vertices": 300}, "init": {"method": "closest"},
                        "properties": [{"family": 1, "property": "circular", "weight": 1}]})
s = start_web(bad, "bad")
p = run([peer, bad, s, "-o", os.path.join(work, "bad-out.json")], expect=None)
check(p.returncode != 0 and "bad.json: properties[0].property" in p.stderr and "circular" in p.stderr
      and not os.path.exists(os.path.join(work, "bad-out.json")),
      "a circular property is refused: exit %d, %s" % (p.returncode, p.stderr.strip()))

if failures:
    sys.exit("%d failed" % len(failures))
