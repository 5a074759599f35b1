#include "kernel/terms/planar.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "kernel/lattice/plane_fit.h"

namespace hexweb::terms {

PlanarTerm::PlanarTerm(solve::Problem& problem,
                       const std::vector<const lattice::Polyline*>& polylines, PlaneKind kind,
                       double scale, std::string label)
    : kind_(kind), scale_(scale), name_(std::move(label)) {
  numVars_ = kind == PlaneKind::Free ? 4 : kind == PlaneKind::Vertical ? 3 : 1;
  const Eigen::VectorXd& x = problem.x();
  for (const lattice::Polyline* pl : polylines) {
    std::vector<Eigen::Vector3d> pts;
    for (int v : pl->vertices) pts.push_back(x.segment<3>(3 * v));
    std::vector<double> init;
    if (kind == PlaneKind::Free) {
      const lattice::Plane p = lattice::fitPlane(pts);
      init = {p.n.x(), p.n.y(), p.n.z(), p.d};
    } else if (kind == PlaneKind::Vertical) {
      // Least-squares line in xy: the plane normal is its 2D normal.
      std::vector<Eigen::Vector3d> flat;
      for (const auto& p : pts) flat.emplace_back(p.x(), p.y(), 0.0);
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& p : flat) mean += p;
      mean /= static_cast<double>(flat.size());
      Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
      for (const auto& p : flat) C += (p - mean).head<2>() * (p - mean).head<2>().transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(C);
      const Eigen::Vector2d n = es.eigenvectors().col(0).normalized();
      init = {n.x(), n.y(), n.dot(mean.head<2>())};
    } else {
      double z = 0.0;
      for (const auto& p : pts) z += p.z();
      init = {z / static_cast<double>(pts.size())};
    }
    const int first = problem.addVariables(init);
    planeVar_.push_back(first);
    std::vector<int> cols(3 + numVars_);
    for (int k = 0; k < numVars_; ++k) cols[3 + k] = first + k;
    for (int v : pl->vertices) {
      for (int c = 0; c < 3; ++c) cols[c] = 3 * v + c;
      addBlock(1, cols);
      ++numVertexBlocks_;
    }
  }
  // Normalization blocks after all vertex blocks.
  if (kind != PlaneKind::Horizontal)
    for (int first : planeVar_) {
      std::vector<int> cols;
      for (int k = 0; k < (kind == PlaneKind::Free ? 3 : 2); ++k) cols.push_back(first + k);
      addBlock(1, cols);
    }
}

void PlanarTerm::evaluateBlock(int b, const double* x, double* r, double* J) const {
  const int* c = cols(b);
  if (b >= numVertexBlocks_) {  // scale · (|n|² - 1)
    const int m = numCols(b);
    double nn = 0.0;
    for (int k = 0; k < m; ++k) nn += x[c[k]] * x[c[k]];
    r[0] = scale_ * (nn - 1.0);
    if (J)
      for (int k = 0; k < m; ++k) J[k] = 2.0 * scale_ * x[c[k]];
    return;
  }
  const double* v = x;  // vertex coordinates at c[0..2]
  const double p0 = v[c[0]], p1 = v[c[1]], p2 = v[c[2]];
  if (kind_ == PlaneKind::Free) {
    const double n0 = x[c[3]], n1 = x[c[4]], n2 = x[c[5]], u = x[c[6]];
    r[0] = p0 * n0 + p1 * n1 + p2 * n2 - u;
    if (J) {
      J[0] = n0, J[1] = n1, J[2] = n2;
      J[3] = p0, J[4] = p1, J[5] = p2, J[6] = -1.0;
    }
  } else if (kind_ == PlaneKind::Vertical) {
    const double n0 = x[c[3]], n1 = x[c[4]], u = x[c[5]];
    r[0] = p0 * n0 + p1 * n1 - u;
    if (J) {
      J[0] = n0, J[1] = n1, J[2] = 0.0;
      J[3] = p0, J[4] = p1, J[5] = -1.0;
    }
  } else {
    r[0] = p2 - x[c[3]];
    if (J) {
      J[0] = 0.0, J[1] = 0.0, J[2] = 1.0, J[3] = -1.0;
    }
  }
}

void PlanarTerm::project(double* x) const {
  if (kind_ == PlaneKind::Horizontal) return;
  const int m = kind_ == PlaneKind::Free ? 3 : 2;
  for (int first : planeVar_) {
    double nn = 0.0;
    for (int k = 0; k < m; ++k) nn += x[first + k] * x[first + k];
    const double len = std::sqrt(nn);
    if (!(len > 0.0)) continue;
    for (int k = 0; k <= m; ++k) x[first + k] /= len;  // n and u together: same plane
  }
}

lattice::Plane PlanarTerm::plane(int k, const double* x) const {
  const int f = planeVar_[k];
  lattice::Plane p;
  if (kind_ == PlaneKind::Free) {
    p.n = Eigen::Vector3d(x[f], x[f + 1], x[f + 2]);
    p.d = x[f + 3];
  } else if (kind_ == PlaneKind::Vertical) {
    p.n = Eigen::Vector3d(x[f], x[f + 1], 0.0);
    p.d = x[f + 2];
  } else {
    p.n = Eigen::Vector3d::UnitZ();
    p.d = x[f];
  }
  const double len = p.n.norm();
  if (len > 0.0) {
    p.n /= len;
    p.d /= len;
  }
  return p;
}

}  // namespace hexweb::terms
