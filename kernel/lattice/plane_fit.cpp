#include "kernel/lattice/plane_fit.h"

#include <Eigen/Eigenvalues>

namespace hexweb::lattice {

PcaFit fitPca(const std::vector<Eigen::Vector3d>& points) {
  PcaFit f;
  if (points.empty()) return f;
  for (const auto& p : points) f.mean += p;
  f.mean /= static_cast<double>(points.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : points) C += (p - f.mean) * (p - f.mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  f.e3 = es.eigenvectors().col(0).normalized();
  f.e1 = es.eigenvectors().col(2).normalized();
  f.e2 = f.e3.cross(f.e1);
  f.spread = es.eigenvalues();
  return f;
}

Plane fitPlane(const std::vector<Eigen::Vector3d>& points) {
  Plane pl;
  if (points.empty()) return pl;
  const PcaFit f = fitPca(points);
  pl.n = f.e3;
  pl.d = pl.n.dot(f.mean);
  return pl;
}

}  // namespace hexweb::lattice
