#include "kernel/terms/boundary.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace hexweb::terms {

BoundaryClosestTerm::BoundaryClosestTerm(std::vector<int> loop, bool closed,
                                         std::vector<Eigen::Vector3d> samples)
    : loop_(std::move(loop)), closed_(closed), samples_(std::move(samples)) {
  if (loop_.size() < 2) throw std::invalid_argument("BoundaryClosestTerm: loop needs 2 vertices");
  t_.assign(samples_.size(), 0.0);
  for (size_t s = 0; s < samples_.size(); ++s)
    for (int c = 0; c < 3; ++c) addBlock(1, {3 * loop_[0] + c, 3 * loop_[1] + c});
}

void BoundaryClosestTerm::potentialPairs(std::vector<std::pair<int, int>>& pairs) const {
  const size_t n = loop_.size();
  const size_t segs = closed_ ? n : n - 1;
  for (size_t k = 0; k < segs; ++k)
    for (int c = 0; c < 3; ++c) pairs.emplace_back(3 * loop_[k] + c, 3 * loop_[(k + 1) % n] + c);
}

void BoundaryClosestTerm::update(const double* x) {
  const size_t n = loop_.size();
  const size_t segs = closed_ ? n : n - 1;
  auto pos = [&](int v) { return Eigen::Vector3d(x[3 * v], x[3 * v + 1], x[3 * v + 2]); };
  // The web boundary has a few hundred segments: a linear scan per sample is cheap.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, samples_.size(), 16), [&](const auto& rg) {
    for (size_t s = rg.begin(); s < rg.end(); ++s) {
      double best = std::numeric_limits<double>::infinity();
      size_t bestSeg = 0;
      double bestT = 0.0;
      for (size_t k = 0; k < segs; ++k) {
        const Eigen::Vector3d a = pos(loop_[k]), b = pos(loop_[(k + 1) % n]);
        const Eigen::Vector3d ab = b - a;
        const double len2 = ab.squaredNorm();
        const double t = len2 > 0.0 ? std::clamp((samples_[s] - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        const double d = (a + t * ab - samples_[s]).squaredNorm();
        if (d < best) best = d, bestSeg = k, bestT = t;
      }
      t_[s] = bestT;
      for (int c = 0; c < 3; ++c) {
        const int cc[2] = {3 * loop_[bestSeg] + c, 3 * loop_[(bestSeg + 1) % n] + c};
        setCols(static_cast<int>(3 * s + c), cc);
      }
    }
  });
}

void BoundaryClosestTerm::evaluateBlock(int b, const double* x, double* r, double* J) const {
  const int s = b / 3, coord = b % 3;
  const int* c = cols(b);
  const double t = t_[s];
  r[0] = samples_[s][coord] - ((1.0 - t) * x[c[0]] + t * x[c[1]]);
  if (J) J[0] = -(1.0 - t), J[1] = -t;
}

BoundaryTangentTerm::BoundaryTangentTerm(const reference::BoundaryCurve& curve,
                                         const std::vector<int>& vertices)
    : curve_(curve) {
  for (int v : vertices) addBlock(3, {3 * v, 3 * v + 1, 3 * v + 2});
  foot_.assign(vertices.size(), Eigen::Vector3d::Zero());
  tangent_.assign(vertices.size(), Eigen::Vector3d::UnitX());
}

void BoundaryTangentTerm::update(const double* x) {
  tbb::parallel_for(tbb::blocked_range<int>(0, numBlocks(), 16), [&](const auto& rg) {
    for (int b = rg.begin(); b < rg.end(); ++b) {
      const int* c = cols(b);
      const reference::CurvePoint cp = curve_.closest(Eigen::Vector3d(x[c[0]], x[c[1]], x[c[2]]));
      foot_[b] = cp.point;
      tangent_[b] = cp.tangent;
    }
  });
}

void BoundaryTangentTerm::evaluateBlock(int b, const double* x, double* r, double* J) const {
  const int* c = cols(b);
  const Eigen::Vector3d d = Eigen::Vector3d(x[c[0]], x[c[1]], x[c[2]]) - foot_[b];
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - tangent_[b] * tangent_[b].transpose();
  const Eigen::Vector3d res = P * d;
  for (int k = 0; k < 3; ++k) r[k] = res[k];
  if (J)
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) J[i * 3 + k] = P(i, k);
}

}  // namespace hexweb::terms
