#!/usr/bin/env python3
"""Writes the planar-web models of the paper's Figs. 3, 5, 12 and 13 (run from this folder)."""
import json
import math


def bspline(poles, interior):
    """Clamped cubic B-spline on [0, 1] with `interior` equally spaced simple knots."""
    knots = [i / (interior + 1) for i in range(interior + 2)]
    mults = [4] + [1] * interior + [4]
    assert len(poles) == interior + 4
    return {"degree": 3, "poles": poles, "knots": knots, "multiplicities": mults}


def shift(curve, a, b):
    """Same curve, parameter range [a, b]."""
    c = dict(curve)
    c["knots"] = [a + (b - a) * k for k in curve["knots"]]
    return c


def curve_along(axis, n, bend, wiggle, offset):
    """n poles running along coordinate `axis` (length 2) with a smooth bend."""
    poles = []
    for j in range(n):
        s = j / (n - 1)
        p = [0.0, 0.0, 0.0]
        p[axis] = 2.0 * s
        p[(axis + 1) % 3] = offset[0] + bend * math.sin(math.pi * s)
        p[(axis + 2) % 3] = offset[1] + wiggle * math.sin(2 * math.pi * s + 0.5)
        poles.append([round(x, 6) for x in p])
    return poles


def flat_knots(curve):
    return [k for k, m in zip(curve["knots"], curve["multiplicities"]) for _ in range(m)]


def basis(U, i, p, t):
    """Cox-de Boor N_{i,p}(t) (right end included)."""
    if p == 0:
        if U[i] <= t < U[i + 1] or (t == U[-1] and U[i] < U[i + 1] == U[-1]):
            return 1.0
        return 0.0
    a = 0.0 if U[i + p] == U[i] else (t - U[i]) / (U[i + p] - U[i]) * basis(U, i, p - 1, t)
    b = 0.0 if U[i + p + 1] == U[i + 1] else \
        (U[i + p + 1] - t) / (U[i + p + 1] - U[i + 1]) * basis(U, i + 1, p - 1, t)
    return a + b


def point_and_derivative(curve, t):
    U, p, P = flat_knots(curve), curve["degree"], curve["poles"]
    c = [sum(basis(U, i, p, t) * P[i][k] for i in range(len(P))) for k in range(3)]
    d = [0.0, 0.0, 0.0]
    for i in range(len(P) - 1):
        den = U[i + p + 1] - U[i + 1]
        if den > 0:
            b = basis(U, i + 1, p - 1, t) * p / den
            for k in range(3):
                d[k] += b * (P[i + 1][k] - P[i][k])
    return c, d


def det3(a, b, c):
    return (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0]))


def web_point(curves, cc, u, v):
    """x(u,v) = P1(u) ∩ P2(v) ∩ P3(c-u-v) by Cramer's rule (eq. 3)."""
    rows, rhs = [], []
    for curve, t in zip(curves, (u, v, cc - u - v)):
        c, d = point_and_derivative(curve, t)
        rows.append(d)
        rhs.append(sum(x * y for x, y in zip(c, d)))
    D = det3(*rows)
    cols = list(zip(*rows))
    x = []
    for k in range(3):
        m = [list(col) for col in cols]
        m[k] = rhs
        x.append(det3(*zip(*m)) / D)
    return x


def dragged(curves, cc, uv, amount):
    """x*(uv) moved by `amount` along the surface normal."""
    h = 1e-5
    x = web_point(curves, cc, *uv)
    xu = [(a - b) / (2 * h) for a, b in zip(web_point(curves, cc, uv[0] + h, uv[1]),
                                           web_point(curves, cc, uv[0] - h, uv[1]))]
    xv = [(a - b) / (2 * h) for a, b in zip(web_point(curves, cc, uv[0], uv[1] + h),
                                           web_point(curves, cc, uv[0], uv[1] - h))]
    n = [xu[1] * xv[2] - xu[2] * xv[1], xu[2] * xv[0] - xu[0] * xv[2], xu[0] * xv[1] - xu[1] * xv[0]]
    ln = math.sqrt(sum(a * a for a in n))
    return [round(a + amount * b / ln, 6) for a, b in zip(x, n)]


def write(name, data):
    with open(name, "w") as f:
        json.dump(data, f, indent=1)
        f.write("\n")


# Fig. 3: three pencils of planes, discrete parameters (h = 1).
write("fig03_pencils.json", {
    "format": "hexweb-planar/1", "name": "fig03-pencils", "units": "m",
    "planes": [
        {"pencil": {"point": [0, 0, -8], "axis": [0, 1, 0], "angle0": -0.9, "step": 0.06}},
        {"pencil": {"point": [0, 0, -8], "axis": [1, 0, 0], "angle0": 0.9, "step": -0.06}},
        {"pencil": {"point": [5, 5, -8], "axis": [1, -1, 0], "angle0": 1.0, "step": 0.04}}],
    "c": 10, "domain": {"u": [0, 10], "v": [0, 10], "w": [-10, 10]}, "h": 1})

# Fig. 5: normal planes of three B-spline curves.
fig5 = [bspline(curve_along(0, 6, 0.3, 0.15, (0.0, 0.0)), 2),
        bspline(curve_along(1, 6, -0.25, 0.2, (0.1, 0.0)), 2),
        bspline(curve_along(2, 6, 0.2, 0.1, (0.2, 0.1)), 2)]
write("fig05_normal_planes.json", {
    "format": "hexweb-planar/1", "name": "fig05-normal-planes", "units": "m",
    "curves": fig5, "c": 1.5, "domain": {"u": [0, 1], "v": [0, 1]}, "h": 0.025})


# A fabrication-ready continuous planar web: the Fig. 5 construction five times larger (about
# 9 x 6 x 12 m), gentler curves and the domain kept off its edge, so that every member bends
# gently enough for 0.3 m ribs. `hexweb planar` samples it, `hexweb export --job
# vault_export.json` makes the STEP with ribs (README "Using it").
def scaled(poles, s):
    return [[round(s * x, 6) for x in p] for p in poles]


vault = [bspline(scaled(curve_along(0, 6, 0.12, 0.05, (0.0, 0.0)), 5), 2),
         bspline(scaled(curve_along(1, 6, -0.12, 0.05, (0.1, 0.0)), 5), 2),
         bspline(scaled(curve_along(2, 6, 0.096, 0.05, (0.2, 0.1)), 5), 2)]
write("vault_normal_planes.json", {
    "format": "hexweb-planar/1", "name": "vault-normal-planes", "units": "m",
    "curves": vault, "c": 1.5, "domain": {"u": [0.1, 0.9], "v": [0.1, 0.9]}, "h": 0.05})
write("vault_export.json", {
    "format": "hexweb-job/1",
    "export": {"step": True, "cutlist": True, "layout": True,
               "profiles": {"depth": 0.3, "thickness": 0.04}}})

def deform(name, n, aux, fairing, mode, drag):
    # u, v in [0, 1], w = 1 - u - v in [-1, 1]: the whole square is the domain.
    curves = [bspline(curve_along(0, n, 0.3, 0.15, (0.0, 0.0)), n - 4),
              bspline(curve_along(1, n, -0.25, 0.2, (0.1, 0.0)), n - 4),
              shift(bspline(curve_along(2, n, 0.2, 0.1, (0.2, 0.1)), n - 4), -1.0, 1.0)]
    write(name, {
        "format": "hexweb-deform/1", "name": name[:-5], "units": "m",
        "curves": curves, "c": 1.0, "domain": {"u": [0, 1], "v": [0, 1]}, "h": 0.025,
        "targets": [{"uv": drag, "point": dragged(curves, 1.0, drag, 0.15)}],
        "weights": {"mode": mode, "alpha": 0.5, "beta": 0.0},
        "auxiliary": [aux, aux],
        "fairing": {"samples": [fairing, fairing], "order": 3, "weight": 0.01},
        "epsilon": 0,
        "solver": {"max_evaluations": 500, "time_limit_s": 30, "relative_tolerance": 1e-6}})


# Fig. 12 row 1: 15 control points (45 variables), 7x7 targets, 49^2 = 2401 fairing samples.
# Fig. 12 row 2: 21 control points (63 variables), 6x6 targets, 48^2 = 2304 fairing samples.
# One dragged point each, moved by 0.15 (about 4% of the bbox) along the surface normal.
DRAG1 = [0.5, 0.5]
DRAG2 = [0.35, 0.6]
for mode, tag in (("euclidean", "b"), ("parametric", "c")):
    deform(f"fig13_{tag}1_{mode}.json", 5, 7, 49, mode, DRAG1)
    deform(f"fig13_{tag}2_{mode}.json", 7, 6, 48, mode, DRAG2)
