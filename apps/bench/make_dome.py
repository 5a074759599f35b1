#!/usr/bin/env python3
"""The dome of the solver benchmarks (bench_solver_paths.sh, bench_ceres_peer.py; the case on
which a Ceres build of the same functional was first measured, issue 18):
z = 0.9 - 0.25x^2 - 0.18y^2 + 0.05xy over [-1.3, 1.3] x [-1, 1] as a 121 x 93 grid mesh.

  make_dome.py OUT.obj
"""
import sys


def write_dome(path, nx=121, ny=93):
    with open(path, "w") as o:
        for j in range(ny):
            for i in range(nx):
                x = -1.3 + 2.6 * i / (nx - 1)
                y = -1.0 + 2.0 * j / (ny - 1)
                o.write("v %.9f %.9f %.9f\n" % (x, y, 0.9 - 0.25 * x * x - 0.18 * y * y + 0.05 * x * y))
        for j in range(ny - 1):
            for i in range(nx - 1):
                a = j * nx + i + 1
                o.write("f %d %d %d\nf %d %d %d\n" % (a, a + 1, a + nx + 1, a, a + nx + 1, a + nx))


if __name__ == "__main__":
    write_dome(sys.argv[1])
