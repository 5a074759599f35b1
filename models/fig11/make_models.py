#!/usr/bin/env python3
"""Writes the design surfaces and boundary curves of the Fig. 11 rows (models/fig11/README.md).

Closed-form shapes, written as OBJ triangle meshes and JSON curves with fixed precision, so the
files are the same on every run. Units: metres. Run from anywhere:
    python3 models/fig11/make_models.py
"""
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SURF = os.path.join(HERE, "..", "surfaces")


def write_curve(path, pts, note):
    with open(path, "w") as f:
        json.dump({"note": note, "closed": True,
                   "points": [[round(c, 6) for c in p] for p in pts]}, f, separators=(",", ":"))
        f.write("\n")


def write_obj(path, V, F, comment):
    with open(path, "w") as f:
        f.write("# " + comment + "\n")
        for v in V:
            f.write("v %.6f %.6f %.6f\n" % v)
        for t in F:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


def grid_mesh(fun, nu, nv, periodic_u=False):
    """Mesh of fun(s, t), s, t in [0, 1]; periodic_u: s wraps (cylinder topology)."""
    cols = nu if periodic_u else nu + 1
    V = []
    for j in range(nv + 1):
        for i in range(cols):
            V.append(fun(i / nu, j / nv))
    F = []
    for j in range(nv):
        for i in range(nu):
            a = j * cols + i
            b = j * cols + ((i + 1) % cols if periodic_u else i + 1)
            c, d = a + cols, b + cols
            F += [(a, b, d), (a, d, c)]
    return V, F


# Fig. 7/8: a boundary curve only (Example 5): a rounded, three-lobed oval 30 x 21 m whose height
# rises and falls by about 3.5 m around it.
def fig07_curve(n=480):
    pts = []
    for k in range(n):
        t = 2 * math.pi * k / n
        r = 1 + 0.12 * math.cos(3 * t)
        pts.append((14 * r * math.cos(t), 10 * r * math.sin(t),
                    2.5 * math.cos(2 * t) + 1.0 * math.sin(3 * t)))
    return pts


# Fig. 1: a pavilion shell 44 x 34 m, 7.5 m high, an elliptic dome rising towards +x with a
# slight wave along it. (A surface of mixed curvature would not carry a geodesic web: paper Sec. 1.)
def fig01_shell(s, t):
    x, y = 44.0 * (s - 0.5), 34.0 * (t - 0.5)
    q = (x / 26.0) ** 2 + (y / 20.0) ** 2
    return (x, y, 7.5 * (1 - q) * (1 + 0.12 * x / 22) + 0.4 * math.sin(0.15 * x) * (1 - q))


# Fig. 9: a tower of cylinder topology, 36 m high, waisted and twisted, elliptic in plan.
def fig09_tower(s, t):
    z = 36.0 * t
    a = 9.0 - 2.6 * math.sin(math.pi * t) + 0.6 * t
    b = 0.78 * a
    phi = 2 * math.pi * s
    tw = 0.45 * t
    x, y = a * math.cos(phi), b * math.sin(phi)
    return (x * math.cos(tw) - y * math.sin(tw), x * math.sin(tw) + y * math.cos(tw), z)


# Fig. 10: a roof over a rounded quadrilateral 32 x 24 m on a sphere of radius 30 m (every plane
# section a circle, so vertical circular arcs are possible), tilted a little.
def fig10_cap(s, t):
    u, v = 2 * s - 1, 2 * t - 1
    # rounded square -> disc blend
    du, dv = u * math.sqrt(1 - 0.5 * v * v), v * math.sqrt(1 - 0.5 * u * u)
    x = 16.0 * (0.5 * u + 0.5 * du)
    y = 12.0 * (0.5 * v + 0.5 * dv)
    R = 30.0
    z = math.sqrt(R * R - x * x - y * y) - (R - 6.0) + 0.04 * x
    return (x, y, z)


# Fig. 14: a roof in the spirit of the Yeosu Golf Club house: 56 x 30 m, three long waves
# across, lifted at one end.
def fig14_roof(s, t):
    x, y = 56.0 * (s - 0.5), 30.0 * (t - 0.5)
    z = (6.0 + 1.6 * math.sin(2 * math.pi * (1.5 * s + 0.15 * t)) * (0.6 + 0.4 * t)
         + 2.5 * s * s - 1.2 * (2 * t - 1) ** 2)
    return (x, y, z)


def lift_onto(mesh_path, curve):
    """Vertical projection of the curve's points onto an OBJ mesh (first hit)."""
    V, F = [], []
    for line in open(mesh_path):
        p = line.split()
        if not p:
            continue
        if p[0] == "v":
            V.append(tuple(map(float, p[1:4])))
        elif p[0] == "f":
            F.append(tuple(int(x.split("/")[0]) - 1 for x in p[1:4]))
    cell = 2.0
    buckets = {}
    for k, (a, b, c) in enumerate(F):
        xs = [V[a][0], V[b][0], V[c][0]]
        ys = [V[a][1], V[b][1], V[c][1]]
        for i in range(int(math.floor(min(xs) / cell)), int(math.floor(max(xs) / cell)) + 1):
            for j in range(int(math.floor(min(ys) / cell)), int(math.floor(max(ys) / cell)) + 1):
                buckets.setdefault((i, j), []).append(k)
    out = []
    for (x, y, _) in curve:
        z = None
        for k in buckets.get((int(math.floor(x / cell)), int(math.floor(y / cell))), []):
            a, b, c = (V[i] for i in F[k])
            d = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1])
            if abs(d) < 1e-14:
                continue
            l1 = ((b[1] - c[1]) * (x - c[0]) + (c[0] - b[0]) * (y - c[1])) / d
            l2 = ((c[1] - a[1]) * (x - c[0]) + (a[0] - c[0]) * (y - c[1])) / d
            l3 = 1 - l1 - l2
            if min(l1, l2, l3) >= -1e-9:
                z = l1 * a[2] + l2 * b[2] + l3 * c[2]
                break
        if z is None:
            raise SystemExit("lift: curve point (%.3f, %.3f) misses %s" % (x, y, mesh_path))
        out.append((x, y, z))
    return out


# Fig. 1: the boundary in plan, a three-lobed oval 36 x 27 m (lifted onto the shell).
def fig01_curve_plan(n=480):
    pts = []
    for k in range(n):
        t = 2 * math.pi * k / n
        r = 1 + 0.06 * math.cos(3 * t + 0.5)
        pts.append((17 * r * math.cos(t), 12.5 * r * math.sin(t), 0.0))
    return pts


def main():
    V, F = grid_mesh(fig01_shell, 110, 85)
    shell = os.path.join(SURF, "fig01_shell.obj")
    write_obj(shell, V, F, "Fig. 1 shell: pavilion 44 x 34 m, 7.5 m high (elliptic dome)")
    write_curve(os.path.join(SURF, "fig01_boundary.json"), lift_onto(shell, fig01_curve_plan()),
                "Fig. 1 boundary: three-lobed oval 34 x 25 m in plan, on fig01_shell.obj")
    write_curve(os.path.join(SURF, "fig07_boundary.json"), fig07_curve(),
                "Fig. 7/8 boundary curve (Example 5): three-lobed oval 30 x 21 m, 3.5 m up and down")
    V, F = grid_mesh(fig09_tower, 160, 72, periodic_u=True)
    write_obj(os.path.join(SURF, "fig09_tower.obj"), V, F,
              "Fig. 9 tower: cylinder topology, 36 m high, waisted, twisted, elliptic plan")
    V, F = grid_mesh(fig10_cap, 96, 96)
    write_obj(os.path.join(SURF, "fig10_cap.obj"), V, F,
              "Fig. 10 roof: rounded quadrilateral 32 x 24 m on a sphere of radius 30 m")
    V, F = grid_mesh(fig14_roof, 140, 75)
    write_obj(os.path.join(SURF, "fig14_roof.obj"), V, F,
              "Fig. 14 roof: 56 x 30 m, three waves across (after the Yeosu Golf Club house)")


if __name__ == "__main__":
    main()
