// A discrete web: lattice combinatorics, vertex positions and the auxiliary geometry fitted to
// its polylines (planes, circles), as the optimizer returns it and io/ writes it.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "kernel/lattice/lattice.h"

namespace hexweb::lattice {

// Plane n·x = d with |n| = 1.
struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;
};

// Circle in space: centre, unit axis, radius (radius <= 0 or infinite for a straight line).
struct Circle {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double radius = 0.0;
};

// What a polyline was asked to be, with the geometry the optimizer fitted to it.
struct PolylineInfo {
  std::vector<std::string> properties;  // "planar", "geodesic", ...
  std::optional<Plane> plane;
  std::optional<Circle> circle;
};

struct Web {
  Lattice lattice;
  Eigen::MatrixX3d V;  // #V by 3 vertex positions
  // Per family (0..2), per polyline of lattice.polylines(r): properties and fits.
  std::array<std::vector<PolylineInfo>, 3> info;
  std::string units = "m";

  // Resets `info` to one empty entry per polyline.
  void resetInfo();
};

// The lattice's triangles as a #F by 3 matrix of vertex ids (for triangle-mesh queries).
Eigen::MatrixX3i triangleMatrix(const Lattice& L);

}  // namespace hexweb::lattice
