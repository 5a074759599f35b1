#!/usr/bin/env python3
"""The curves of the web evolution models (paper Fig. 15: a web of cylinder topology grown from a
closed base curve and guide curves, no reference surface), reproducibly (fixed precision, same
bytes on every run). Units: metres.

  models/evolution/fig15_base.json      the base curve: a closed curve in the plane z = 0,
                                        r(t) = 11 + 1.6 cos 2t + 0.7 sin 3t (about 25 x 22 m)
  models/evolution/fig15_guide_a.json   guide A from the base curve at t = 0, rising 14 m,
                                        drawn in by 2.6 m half way and drifting 2 m sideways
  models/evolution/fig15_guide_b.json   guide B from the base curve at t = 3.3, rising 15 m
                                        (the web ends at the 14 m both reach), leaning out 1.5 m
                                        above a waist of 1.8 m
  models/evolution/trefoil_base.json    an untuned second case: a three-lobed base curve
                                        r(t) = 9 + 2 cos 3t in z = 0, 22 m across
  models/evolution/trefoil_guide_*.json three guides rising 10 m from t = 0, 2.1, 4.2, each
                                        leaning in by a different amount (1.0, 2.0, 0.5 m)

Usage: python3 models/evolution/make_evolution.py   (from anywhere)
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def f6(x):
    s = "%.6f" % x
    return 0.0 if s == "-0.000000" else float(s)


def write(name, note, points, closed):
    doc = {"note": note, "closed": closed, "points": [[f6(c) for c in p] for p in points]}
    with open(os.path.join(HERE, name), "w") as f:
        f.write(json.dumps(doc, separators=(",", ":")) + "\n")


def polar(r, t, z=0.0):
    return (r * math.cos(t), r * math.sin(t), z)


# --- Fig. 15 ---
def r15(t):
    return 11.0 + 1.6 * math.cos(2 * t) + 0.7 * math.sin(3 * t)


def guide(r_of, t0, height, inward, drift, lean_out=0.0, steps=160):
    """A guide from the base point at angle t0, rising `height`: drawn in by `inward` at mid
    height (a sine), leaning out by `lean_out` at the top (a square), drifting `drift`
    tangentially (a square)."""
    r0 = r_of(t0)
    c, s = math.cos(t0), math.sin(t0)
    pts = []
    for k in range(steps + 1):
        u = k / steps
        r = r0 - inward * math.sin(math.pi * u) + lean_out * u * u
        d = drift * u * u
        pts.append((r * c - d * s, r * s + d * c, height * u))
    return pts


N = 720
write("fig15_base.json", "Fig. 15 base curve: r(t) = 11 + 1.6 cos 2t + 0.7 sin 3t in z = 0",
      [polar(r15(2 * math.pi * k / N), 2 * math.pi * k / N) for k in range(N)], True)
write("fig15_guide_a.json", "Fig. 15 guide A: from t = 0, 14 m up, 2.6 m in at mid height, 2 m drift",
      guide(r15, 0.0, 14.0, 2.6, 2.0), False)
write("fig15_guide_b.json", "Fig. 15 guide B: from t = 3.3, 15 m up, 1.8 m waist, 1.5 m out at the top",
      guide(r15, 3.3, 15.0, 1.8, -1.0, lean_out=1.5), False)


# --- untuned: a three-lobed base and three guides ---
def r3(t):
    return 9.0 + 2.0 * math.cos(3 * t)


write("trefoil_base.json", "three-lobed base curve r(t) = 9 + 2 cos 3t in z = 0",
      [polar(r3(2 * math.pi * k / N), 2 * math.pi * k / N) for k in range(N)], True)
for name, t0, inward in (("a", 0.0, 1.0), ("b", 2.1, 2.0), ("c", 4.2, 0.5)):
    write("trefoil_guide_%s.json" % name,
          "three-lobed evolution guide from t = %.1f, 10 m up, %.1f m in" % (t0, inward),
          guide(r3, t0, 10.0, inward, 0.8), False)
