// Webs with known geometry for the CAD export tests.
#pragma once

#include <cmath>

#include "kernel/lattice/web.h"

namespace hexweb::io::cad::testing {

// The height field of heightFieldWeb and its partial derivatives.
inline double heightField(double x, double y) {
  return 0.25 * std::sin(1.1 * x + 0.3) * std::cos(0.7 * y) + 0.08 * x * y;
}
inline double heightFieldX(double x, double y) {
  return 0.275 * std::cos(1.1 * x + 0.3) * std::cos(0.7 * y) + 0.08 * y;
}
inline double heightFieldY(double x, double y) {
  return -0.175 * std::sin(1.1 * x + 0.3) * std::sin(0.7 * y) + 0.08 * x;
}
inline double heightFieldXX(double x, double y) {
  return -0.3025 * std::sin(1.1 * x + 0.3) * std::cos(0.7 * y);
}

// A parallelogram lattice n x n on the height field z = f(x, y), projected vertically: every
// lattice line is straight in plan, so every polyline lies exactly in a vertical plane
// (info.plane is that plane, property "planar"; family 2 is "geodesic" when
// `family2Geodesic`, then it gets no plane).
inline lattice::Web heightFieldWeb(int n, double edge = 0.1, bool family2Geodesic = false) {
  lattice::Web w;
  w.lattice = lattice::Lattice::parallelogram(n, n);
  const int nv = w.lattice.numVertices();
  w.V.resize(nv, 3);
  const double s3 = std::sqrt(3.0) / 2;
  const auto f = heightField;
  for (int v = 0; v < nv; ++v) {
    const auto ij = w.lattice.ij(v);
    const double x = edge * (ij.i + 0.5 * ij.j), y = edge * s3 * ij.j;
    w.V.row(v) << x, y, f(x, y);
  }
  w.resetInfo();
  // Plan direction of each family (docs/ARCHITECTURE.md lattice conventions).
  const double dir[3][2] = {{0.5, s3}, {1.0, 0.0}, {0.5, -s3}};
  for (int r = 1; r <= 3; ++r) {
    const auto& polys = w.lattice.polylines(r);
    for (size_t k = 0; k < polys.size(); ++k) {
      auto& info = w.info[r - 1][k];
      if (r == 2 && family2Geodesic) {
        info.properties = {"geodesic"};
        continue;
      }
      info.properties = {"planar"};
      lattice::Plane p;
      p.n = Eigen::Vector3d(-dir[r - 1][1], dir[r - 1][0], 0).normalized();
      p.d = p.n.dot(w.V.row(polys[k].vertices.front()).transpose());
      info.plane = p;
    }
  }
  return w;
}

// A cylinder lattice on the cylinder of radius R about the z axis: L1 (i const) are closed
// horizontal circles ("circular", with info.circle and info.plane), L2 and L3 are helices,
// exact geodesics of the cylinder ("geodesic").
inline lattice::Web cylinderWeb(int around = 24, int rows = 6, double R = 1.0) {
  lattice::Web w;
  w.lattice = lattice::Lattice::cylinder(around, rows);
  const int nv = w.lattice.numVertices();
  w.V.resize(nv, 3);
  const double pi = 3.14159265358979323846;
  const double hz = R * 2 * pi / around * std::sqrt(3.0) / 2;
  for (int v = 0; v < nv; ++v) {
    const auto ij = w.lattice.ij(v);
    const double t = 2 * pi * (ij.j + 0.5 * ij.i) / around;
    w.V.row(v) << R * std::cos(t), R * std::sin(t), hz * ij.i;
  }
  w.resetInfo();
  for (int r = 1; r <= 3; ++r) {
    const auto& polys = w.lattice.polylines(r);
    for (size_t k = 0; k < polys.size(); ++k) {
      auto& info = w.info[r - 1][k];
      if (r == 1) {
        info.properties = {"circular"};
        const double z = w.V(polys[k].vertices.front(), 2);
        info.circle = lattice::Circle{Eigen::Vector3d(0, 0, z), Eigen::Vector3d::UnitZ(), R};
        info.plane = lattice::Plane{Eigen::Vector3d::UnitZ(), z};
      } else {
        info.properties = {"geodesic"};
      }
    }
  }
  return w;
}

}  // namespace hexweb::io::cad::testing
