// The "footprint" domain (ARCHITECTURE.md, lattice.domain): a regular triangular lattice in a
// plane, kept where it lies inside an outline (even-odd over the loops, so holes work), sized
// by a target vertex count or an edge length. Only vertices of triangles of the largest
// connected piece are kept.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "kernel/lattice/lattice.h"

namespace hexweb::lattice {

// An orthonormal frame: origin, in-plane axes e1, e2 and normal e3.
struct PlaneFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX(), e2 = Eigen::Vector3d::UnitY(),
                  e3 = Eigen::Vector3d::UnitZ();
  Eigen::Vector2d toPlane(const Eigen::Vector3d& p) const {
    return {e1.dot(p - origin), e2.dot(p - origin)};
  }
  Eigen::Vector3d fromPlane(const Eigen::Vector2d& q) const {
    return origin + q.x() * e1 + q.y() * e2;
  }
};

// Best-fit plane frame (PCA) of points; e1 along the largest spread, e3 with e3·z >= 0.
PlaneFrame fitFrame(const std::vector<Eigen::Vector3d>& points);

// Position of lattice point (i,j) with edge h: (i + j/2, j·√3/2)·h in the plane.
Eigen::Vector2d latticePoint(const IJ& p, double h);

struct Footprint {
  Lattice lattice;
  std::vector<Eigen::Vector2d> planar;  // per vertex, plane coordinates
  double edge = 0.0;
};

// outline: loops in plane coordinates. Exactly one of targetVertices (> 0) or edge (> 0).
// margin: points within margin·edge outside the outline are kept too (a web reaching past a
// boundary curve, to be trimmed afterwards: paper Fig. 7); the vertex target counts them.
// Throws std::invalid_argument when the outline has no area or nothing fits.
Footprint footprintLattice(const std::vector<std::vector<Eigen::Vector2d>>& outline,
                           int targetVertices, double edge, double margin = 0.0);

// Even-odd inside test of p against the loops.
bool insideOutline(const std::vector<std::vector<Eigen::Vector2d>>& loops,
                   const Eigen::Vector2d& p);

}  // namespace hexweb::lattice
