// The least-squares (PCA) plane of a point set: one fit for every caller (the footprint's frame,
// the planar term's start, the sampled planar web's figures, members, planarity and circularity).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "kernel/lattice/web.h"

namespace hexweb::lattice {

// Principal axes of points: mean, unit axes by decreasing spread (e1 largest, e3 smallest: the
// normal of the least-squares plane), e2 = e3 × e1 (a right-handed frame), and the eigenvalues
// of the scatter matrix Σ(p − mean)(p − mean)ᵀ in increasing order (spread[0] along e3).
struct PcaFit {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX(), e2 = Eigen::Vector3d::UnitY(),
                  e3 = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d spread = Eigen::Vector3d::Zero();
};

// No points: the default (origin, x, y, z axes).
PcaFit fitPca(const std::vector<Eigen::Vector3d>& points);

// The least-squares plane n·x = d (n = e3 of fitPca, d = n·mean); no points: z = 0.
Plane fitPlane(const std::vector<Eigen::Vector3d>& points);

}  // namespace hexweb::lattice
