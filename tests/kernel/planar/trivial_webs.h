// Trivial planar webs (paper Sec. 2, Fig. 4) with known centre: a flat web of lines projected
// from a point Z0 onto a sphere, or along a direction t onto a height field. Every polyline's
// plane is built from its lattice line and Z0 (or t), not fitted: the oracles of the triviality
// tests (tests/kernel/planar, tests/io).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "kernel/lattice/web.h"

namespace hexweb::planar::testing {

// The flat triangular lattice: vertex (i, j) at h((i + j/2), (√3/2) j, 0), so that L1, L2, L3
// are straight lines (i, j, i + j constant).
inline Eigen::Vector3d flatPoint(const lattice::IJ& ij, double h) {
  return h * Eigen::Vector3d(ij.i + 0.5 * ij.j, 0.5 * std::sqrt(3.0) * ij.j, 0.0);
}

// Polylines get property "planar" and, with `storePlanes`, the plane through their lattice
// line and the centre (point Z0, or the direction t when `ideal`).
inline void setProjectedPlanes(lattice::Web& web, double h, const Eigen::Vector3d& centre,
                               bool ideal, bool storePlanes) {
  web.resetInfo();
  for (int r = 1; r <= 3; ++r) {
    const auto& pls = web.lattice.polylines(r);
    for (size_t k = 0; k < pls.size(); ++k) {
      auto& info = web.info[r - 1][k];
      info.properties = {"planar"};
      if (!storePlanes || pls[k].vertices.size() < 2) continue;
      const Eigen::Vector3d p0 = flatPoint(web.lattice.ij(pls[k].vertices[0]), h);
      const Eigen::Vector3d p1 = flatPoint(web.lattice.ij(pls[k].vertices[1]), h);
      const Eigen::Vector3d n = (p1 - p0).cross(ideal ? centre : Eigen::Vector3d(p0 - centre));
      info.plane = lattice::Plane{n.normalized(), n.normalized().dot(p0)};
    }
  }
}

// The hexagon lattice of `side` in the plane z = 0, projected from Z0 onto the sphere
// |x − c| = R (the intersection of the ray from Z0 nearest to it).
inline lattice::Web centralProjection(const Eigen::Vector3d& Z0, bool storePlanes = true,
                                      int side = 7, double h = 0.3,
                                      const Eigen::Vector3d& c = Eigen::Vector3d(0, 0, -3),
                                      double R = 4.0) {
  lattice::Web web;
  web.lattice = lattice::Lattice::hexagon(side);
  web.V.resize(web.lattice.numVertices(), 3);
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    const Eigen::Vector3d p = flatPoint(web.lattice.ij(v), h);
    const Eigen::Vector3d d = (p - Z0).normalized(), o = Z0 - c;
    const double b = o.dot(d), q = o.squaredNorm() - R * R;
    web.V.row(v) = (Z0 + (-b - std::sqrt(b * b - q)) * d).transpose();
  }
  setProjectedPlanes(web, h, Z0, false, storePlanes);
  return web;
}

// The same lattice moved along t onto the height field {p + g(p) t} over the plane z = 0.
inline lattice::Web parallelProjection(const Eigen::Vector3d& t, bool storePlanes = true,
                                       int side = 7, double h = 0.3) {
  lattice::Web web;
  web.lattice = lattice::Lattice::hexagon(side);
  web.V.resize(web.lattice.numVertices(), 3);
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    const Eigen::Vector3d p = flatPoint(web.lattice.ij(v), h);
    const double g =
        0.5 + 0.3 * std::sin(1.3 * p.x()) * std::cos(0.9 * p.y()) + 0.2 * p.x() * p.x();
    web.V.row(v) = (p + g * t).transpose();
  }
  setProjectedPlanes(web, h, t, true, storePlanes);
  return web;
}

// Every stored plane turned by `angle` (radians) about a random axis in the plane through the
// polyline's centroid: a near-trivial web (angle ~1e-4) or a clearly non-trivial one (~0.1).
inline void perturbPlanes(lattice::Web& web, double angle, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int r = 1; r <= 3; ++r) {
    const auto& pls = web.lattice.polylines(r);
    for (size_t k = 0; k < pls.size(); ++k) {
      auto& info = web.info[r - 1][k];
      if (!info.plane) continue;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (int v : pls[k].vertices) centroid += web.V.row(v).transpose();
      centroid /= static_cast<double>(pls[k].vertices.size());
      const Eigen::Vector3d n = info.plane->n;
      Eigen::Vector3d a(N(rng), N(rng), N(rng));
      a = (a - a.dot(n) * n).normalized();
      const Eigen::Vector3d m = Eigen::AngleAxisd(angle, a) * n;
      info.plane = lattice::Plane{m, m.dot(centroid)};
    }
  }
}

}  // namespace hexweb::planar::testing
