#!/usr/bin/env python3
"""The surface of revolution of the congruence models (paper Sec. 3.3, the remark after
Example 7) and what its jobs need, reproducibly (fixed precision, same bytes on every run):

  models/surfaces/revolution.obj           the mesh: the profile below revolved about the z axis,
                                           -8..68 degrees in 1-degree steps (9317 vertices)
  models/surfaces/revolution_profile.json  the master curve C: the profile as the mesh has it
                                           (its 121 samples, in the plane y = 0)
  models/congruent/revolution_start.json   a hexweb-web/1 start: a 9 x 11 parallelogram lattice
                                           whose L2 polylines run up the surface, twisted by
                                           +-2 degrees about the axis (spirals, so not congruent
                                           to the profile at the start)

Profile (metres), u in [0, 1]: r(u) = 9 - 4.5 u^2 + 0.4 sin(2 pi u), z(u) = 11 u - 1.5 u^2.

Usage: python3 models/surfaces/make_revolution.py   (from the repository root or anywhere)
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
MODELS = os.path.dirname(HERE)

U_STEPS = 120          # profile segments
PHI0, PHI1 = -8, 68    # degrees, 1-degree steps
N1, N2 = 9, 11         # web lattice: i along the meridians (L2), j across
DPHI_WEB = 6.0         # degrees between the web's meridians
TWIST = 16.0          # degrees of twist from bottom to top of the start


def profile(u):
    r = 9.0 - 4.5 * u * u + 0.4 * math.sin(2.0 * math.pi * u)
    z = 11.0 * u - 1.5 * u * u
    return r, z


def f6(x):
    s = "%.6f" % x
    return "0.000000" if s == "-0.000000" else s


samples = [profile(k / U_STEPS) for k in range(U_STEPS + 1)]
# Rounded once, so that mesh and curve hold the same numbers.
samples = [(float(f6(r)), float(f6(z))) for r, z in samples]


def write_mesh(path):
    cols = PHI1 - PHI0 + 1
    lines = ["# surface of revolution about z: r(u) = 9 - 4.5u^2 + 0.4 sin(2 pi u), "
             "z(u) = 11u - 1.5u^2, %d..%d degrees (make_revolution.py)" % (PHI0, PHI1)]
    for k, (r, z) in enumerate(samples):
        for c in range(cols):
            a = math.radians(PHI0 + c)
            lines.append("v %s %s %s" % (f6(r * math.cos(a)), f6(r * math.sin(a)), f6(z)))
    for k in range(U_STEPS):
        for c in range(cols - 1):
            a = k * cols + c + 1
            b, d, e = a + 1, a + cols, a + cols + 1
            lines.append("f %d %d %d" % (a, b, e))
            lines.append("f %d %d %d" % (a, e, d))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def write_profile(path):
    doc = {"name": "revolution profile",
           "note": "master curve of the congruence models: the profile of revolution.obj "
                   "(make_revolution.py), in the plane y = 0",
           "closed": False,
           "points": [[r, 0.0, z] for r, z in samples]}
    with open(path, "w") as f:
        f.write(json.dumps(doc, separators=(",", ":")) + "\n")


def point_at(s):
    """The profile polyline at arc length s: (r, z)."""
    acc = 0.0
    for k in range(len(samples) - 1):
        (r0, z0), (r1, z1) = samples[k], samples[k + 1]
        seg = math.hypot(r1 - r0, z1 - z0)
        if s <= acc + seg or k == len(samples) - 2:
            t = min(max((s - acc) / seg, 0.0), 1.0)
            return r0 + t * (r1 - r0), z0 + t * (z1 - z0)
        acc += seg
    return samples[-1]


def write_start(path):
    length = sum(math.hypot(samples[k + 1][0] - samples[k][0], samples[k + 1][1] - samples[k][1])
                 for k in range(len(samples) - 1))
    h = length / (N1 - 1 + (N2 - 1) / 2.0 + 1.0)
    ids = {}
    vertices, ij = [], []
    for i in range(N1):
        for j in range(N2):
            s = (0.5 + i + 0.5 * j) * h
            r, z = point_at(s)
            a = math.radians(DPHI_WEB * j + TWIST * (s / length - 0.5))
            ids[(i, j)] = len(vertices)
            vertices.append([float(f6(r * math.cos(a))), float(f6(r * math.sin(a))), float(f6(z))])
            ij.append([i, j])
    tris = []
    for i in range(N1 - 1):
        for j in range(N2 - 1):
            tris.append([ids[(i, j)], ids[(i + 1, j)], ids[(i, j + 1)]])
            tris.append([ids[(i + 1, j)], ids[(i + 1, j + 1)], ids[(i, j + 1)]])
    polylines = []
    for i in range(N1):  # L1(i): j rising
        polylines.append({"family": 1, "index": i, "part": 0, "closed": False,
                          "vertices": [ids[(i, j)] for j in range(N2)], "properties": []})
    for j in range(N2):  # L2(j): i rising
        polylines.append({"family": 2, "index": j, "part": 0, "closed": False,
                          "vertices": [ids[(i, j)] for i in range(N1)], "properties": []})
    for k in range(N1 + N2 - 1):  # L3(i + j): i rising, j falling
        run = [ids[(i, k - i)] for i in range(N1) if 0 <= k - i < N2]
        if len(run) >= 2:
            polylines.append({"family": 3, "index": k, "part": 0, "closed": False,
                              "vertices": run, "properties": []})
    doc = {"format": "hexweb-web/1", "units": "m", "vertices": vertices, "ij": ij,
           "triangles": tris, "polylines": polylines}
    with open(path, "w") as f:
        f.write(json.dumps(doc, separators=(",", ":")) + "\n")


write_mesh(os.path.join(HERE, "revolution.obj"))
write_profile(os.path.join(HERE, "revolution_profile.json"))
write_start(os.path.join(MODELS, "congruent", "revolution_start.json"))
