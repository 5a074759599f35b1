#include "kernel/reference/guided_sweep.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace hexweb::reference {

namespace {

double bboxDiagonal(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d lo = pts.front(), hi = pts.front();
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

std::string guideName(int k) { return "guide " + std::to_string(k); }

// Where the polyline p with heights h first reaches height `at`: p[s − 1] + f (p[s] − p[s − 1])
// for the first s with h[s] >= at (its last point if none does).
template <class P>
P firstCrossing(const std::vector<P>& p, const std::vector<double>& h, double at) {
  for (size_t s = 1; s < h.size(); ++s)
    if (h[s] >= at) {
      const double f = h[s] > h[s - 1] ? (at - h[s - 1]) / (h[s] - h[s - 1]) : 1.0;
      return p[s - 1] + std::clamp(f, 0.0, 1.0) * (p[s] - p[s - 1]);
    }
  return p.back();
}

}  // namespace

GuidedSweep::GuidedSweep(const BoundaryCurve& base, const std::vector<const BoundaryCurve*>& guides,
                         double footTolerance)
    : base_(base) {
  const auto& bp = base.points();
  if (!base.closed() || bp.size() < 3)
    throw GuideError(-1, "the base curve must be closed (its ends meet), it is open");
  if (guides.empty()) throw GuideError(-1, "no guide curve: the evolution needs at least one");
  const double diag = bboxDiagonal(bp);
  if (!(diag > 0.0)) throw GuideError(-1, "the base curve's points coincide");
  // The base plane: centroid and PCA normal.
  centre_ = Eigen::Vector3d::Zero();
  for (const auto& p : bp) centre_ += p;
  centre_ /= static_cast<double>(bp.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : bp) C += (p - centre_) * (p - centre_).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  if (eig.eigenvalues()[1] <= 1e-18 * diag * diag * static_cast<double>(bp.size()))
    throw GuideError(-1, "the base curve is straight (it spans no plane)");
  axis_ = eig.eigenvectors().col(0).normalized();

  // Each guide from its foot, the end nearer the base curve.
  std::vector<std::vector<Eigen::Vector3d>> from;
  double rise = 0.0;
  for (size_t k = 0; k < guides.size(); ++k) {
    std::vector<Eigen::Vector3d> g = guides[k]->points();
    const double d0 = (base.closest(g.front()).point - g.front()).norm();
    const double d1 = (base.closest(g.back()).point - g.back()).norm();
    if (d1 < d0) std::reverse(g.begin(), g.end());
    const double d = std::min(d0, d1);
    if (d > footTolerance * diag)
      throw GuideError(static_cast<int>(k),
                       guideName(static_cast<int>(k)) + " starts " + std::to_string(d) +
                           " from the base curve (more than " + std::to_string(footTolerance) +
                           " of its size " + std::to_string(diag) +
                           "); a guide rises from the base curve");
    rise += (g.back() - g.front()).dot(axis_);
    from.push_back(std::move(g));
  }
  if (rise < 0.0) axis_ = -axis_;
  e1_ = axis_.unitOrthogonal();
  e2_ = axis_.cross(e1_);

  height_ = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < from.size(); ++k) {
    const auto& g = from[k];
    std::vector<double> h;
    std::vector<std::complex<double>> z;
    for (const auto& p : g) {
      h.push_back((p - g.front()).dot(axis_));
      z.push_back(inPlane(p));
    }
    const double top = *std::max_element(h.begin(), h.end());
    if (!(top > 1e-6 * diag))
      throw GuideError(static_cast<int>(k), guideName(static_cast<int>(k)) +
                                                " does not rise from the base curve's plane");
    height_ = std::min(height_, top);
    feet_.push_back(z.front());
    heights_.push_back(std::move(h));
    planar_.push_back(std::move(z));
  }
  if (feet_.size() == 2 && std::abs(feet_[0] - feet_[1]) <= 1e-6 * diag)
    throw GuideError(1, "guide 1 starts where guide 0 starts (two guides must start apart)");
  // The part of each guide up to its first crossing of height_.
  for (size_t k = 0; k < from.size(); ++k) {
    const auto& h = heights_[k];
    std::vector<Eigen::Vector3d> part{from[k].front()};
    for (size_t s = 1; s < h.size() && h[s] < height_; ++s) part.push_back(from[k][s]);
    part.push_back(firstCrossing(from[k], h, height_));
    parts_.push_back(std::move(part));
  }
}

std::complex<double> GuidedSweep::inPlane(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - centre_;
  return {d.dot(e1_), d.dot(e2_)};
}

void GuidedSweep::similarity(double h, std::complex<double>& alpha,
                             std::complex<double>& beta) const {
  // Where each guide first reaches height h, in the plane.
  std::vector<std::complex<double>> g(feet_.size());
  for (size_t k = 0; k < feet_.size(); ++k)
    g[k] = h <= 0.0 ? feet_[k] : firstCrossing(planar_[k], heights_[k], h);
  if (feet_.size() == 1) {
    alpha = 1.0;
    beta = g[0] - feet_[0];
    return;
  }
  // Least squares Σ |α b_k + β − g_k|² (exact for two guides): centred, α = Σ conj(b')g' / Σ|b'|².
  std::complex<double> bm = 0.0, gm = 0.0;
  for (size_t k = 0; k < feet_.size(); ++k) bm += feet_[k], gm += g[k];
  bm /= static_cast<double>(feet_.size());
  gm /= static_cast<double>(feet_.size());
  std::complex<double> num = 0.0;
  double den = 0.0;
  for (size_t k = 0; k < feet_.size(); ++k) {
    num += std::conj(feet_[k] - bm) * (g[k] - gm);
    den += std::norm(feet_[k] - bm);
  }
  alpha = den > 0.0 ? num / den : std::complex<double>(1.0);
  beta = gm - alpha * bm;
}

Eigen::Vector3d GuidedSweep::point(double u, double t) const {
  const double h = std::clamp(t, 0.0, 1.0) * height_;
  const Eigen::Vector3d p = base_.at((u - std::floor(u)) * base_.length()).point;
  std::complex<double> alpha, beta;
  similarity(h, alpha, beta);
  const std::complex<double> z = alpha * inPlane(p) + beta;
  return centre_ + z.real() * e1_ + z.imag() * e2_ + ((p - centre_).dot(axis_) + h) * axis_;
}

int GuidedSweep::rowsFor(int around) const {
  // The ring's edge at a few heights: the base curve's length scaled by |α|.
  double scale = 0.0;
  constexpr int kSamples = 5;
  for (int s = 0; s < kSamples; ++s) {
    std::complex<double> alpha, beta;
    similarity(height_ * s / (kSamples - 1), alpha, beta);
    scale += std::abs(alpha) / kSamples;
  }
  const double edge = scale * base_.length() / std::max(around, 1);
  // An even number of row spacings (odd rows): nested iteration's coarser lattices keep both rims.
  const double spacings = height_ / (0.5 * std::sqrt(3.0) * edge);
  return std::max(3, 2 * static_cast<int>(std::lround(0.5 * spacings)) + 1);
}

}  // namespace hexweb::reference
