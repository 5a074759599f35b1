#include "kernel/terms/proximity.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace hexweb::terms {

ProximityWebToReferenceTerm::ProximityWebToReferenceTerm(const reference::Surface& surface,
                                                         const std::vector<int>& vertices)
    : surface_(surface) {
  for (int v : vertices) addBlock(1, {3 * v, 3 * v + 1, 3 * v + 2});
  foot_.assign(vertices.size(), Eigen::Vector3d::Zero());
  normal_.assign(vertices.size(), Eigen::Vector3d::UnitZ());
}

void ProximityWebToReferenceTerm::update(const double* x) {
  tbb::parallel_for(tbb::blocked_range<int>(0, numBlocks(), 64), [&](const auto& rg) {
    for (int b = rg.begin(); b < rg.end(); ++b) {
      const int* c = cols(b);
      const Eigen::Vector3d p(x[c[0]], x[c[1]], x[c[2]]);
      const reference::ClosestPoint cp = surface_.closest(p);
      foot_[b] = cp.point;
      // The gradient of the distance is the unit direction from the foot point; it agrees
      // with the surface normal inside a face and stays right at edges and the border. The
      // sign follows the normal, so the residual is a signed distance.
      const Eigen::Vector3d d = p - cp.point;
      const double len = d.norm();
      if (len > 1e-12 * (1.0 + p.norm())) {
        normal_[b] = (cp.normal.dot(d) >= 0.0 ? 1.0 : -1.0) * d / len;
      } else {
        normal_[b] = cp.normal;
      }
    }
  });
}

void ProximityWebToReferenceTerm::evaluateBlock(int b, const double* x, double* r,
                                                double* J) const {
  const int* c = cols(b);
  const Eigen::Vector3d p(x[c[0]], x[c[1]], x[c[2]]);
  r[0] = normal_[b].dot(p - foot_[b]);
  if (J)
    for (int k = 0; k < 3; ++k) J[k] = normal_[b][k];
}

ProximityReferenceToWebTerm::ProximityReferenceToWebTerm(const Eigen::MatrixX3i& F,
                                                         std::vector<Eigen::Vector3d> samples)
    : F_(F), samples_(std::move(samples)) {
  bary_.assign(samples_.size(), Eigen::Vector3d(1.0, 0.0, 0.0));
  for (size_t s = 0; s < samples_.size(); ++s)
    for (int c = 0; c < 3; ++c) {
      const int v = F_(0, 0);
      addBlock(1, {3 * v + c, 3 * F_(0, 1) + c, 3 * F_(0, 2) + c});
    }
}

void ProximityReferenceToWebTerm::potentialPairs(std::vector<std::pair<int, int>>& pairs) const {
  for (Eigen::Index f = 0; f < F_.rows(); ++f)
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        for (int c = 0; c < 3; ++c) pairs.emplace_back(3 * F_(f, a) + c, 3 * F_(f, b) + c);
}

void ProximityReferenceToWebTerm::update(const double* x) {
  Eigen::MatrixX3d V(F_.maxCoeff() + 1, 3);
  for (Eigen::Index v = 0; v < V.rows(); ++v) V.row(v) << x[3 * v], x[3 * v + 1], x[3 * v + 2];
  // Same triangles every iteration: refit the tree's boxes instead of rebuilding it.
  if (built_) {
    index_.refit(V);
  } else {
    index_.build(V, F_);
    built_ = true;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, samples_.size(), 64), [&](const auto& rg) {
    for (size_t s = rg.begin(); s < rg.end(); ++s) {
      const reference::ClosestPoint cp = index_.closest(samples_[s]);
      bary_[s] = cp.bary;
      for (int c = 0; c < 3; ++c) {
        const int cols3[3] = {3 * F_(cp.triangle, 0) + c, 3 * F_(cp.triangle, 1) + c,
                              3 * F_(cp.triangle, 2) + c};
        setCols(static_cast<int>(3 * s + c), cols3);
      }
    }
  });
}

void ProximityReferenceToWebTerm::evaluateBlock(int b, const double* x, double* r,
                                                double* J) const {
  const int s = b / 3, coord = b % 3;
  const int* c = cols(b);
  const Eigen::Vector3d& w = bary_[s];
  r[0] = samples_[s][coord] - (w[0] * x[c[0]] + w[1] * x[c[1]] + w[2] * x[c[2]]);
  if (J)
    for (int k = 0; k < 3; ++k) J[k] = -w[k];
}

}  // namespace hexweb::terms
