#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kernel/reference/bvh_detail.h"
#include "kernel/reference/surface.h"

namespace hexweb::reference {

struct BoundaryCurve::SegmentIndex {
  detail::BoxTree tree;
};

BoundaryCurve::BoundaryCurve(std::vector<Eigen::Vector3d> points, bool closed) : closed_(closed) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw std::invalid_argument("BoundaryCurve: point " + std::to_string(i) +
                                  " has a non-finite coordinate");
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  if (!points.empty()) lo = hi = points[0];
  for (const auto& q : points) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const double tol = 1e-12 * (hi - lo).norm();
  for (const auto& q : points)
    if (points_.empty() || (q - points_.back()).norm() > tol) points_.push_back(q);
  if (closed_ && points_.size() > 1 && (points_.back() - points_.front()).norm() <= tol)
    points_.pop_back();
  const std::size_t need = closed_ ? 3 : 2;
  if (points_.size() < need)
    throw std::invalid_argument("BoundaryCurve: " + std::string(closed ? "a closed" : "an open") +
                                " curve needs at least " + std::to_string(need) +
                                " distinct points, got " + std::to_string(points_.size()));
  const std::size_t nseg = closed_ ? points_.size() : points_.size() - 1;
  stations_.assign(nseg + 1, 0.0);
  std::vector<Eigen::AlignedBox3d> boxes(nseg);
  for (std::size_t i = 0; i < nseg; ++i) {
    const Eigen::Vector3d& a = points_[i];
    const Eigen::Vector3d& b = points_[(i + 1) % points_.size()];
    stations_[i + 1] = stations_[i] + (b - a).norm();
    boxes[i].setEmpty();
    boxes[i].extend(a);
    boxes[i].extend(b);
  }
  auto index = std::make_shared<SegmentIndex>();
  index->tree.build(boxes);
  index_ = std::move(index);
}

double BoundaryCurve::length() const { return stations_.empty() ? 0.0 : stations_.back(); }

CurvePoint BoundaryCurve::closest(const Eigen::Vector3d& p) const {
  if (!index_) throw std::invalid_argument("BoundaryCurve::closest: empty curve");
  const std::size_t n = points_.size();
  int bestSeg = -1;
  double bestT = 0.0;
  index_->tree.search([&](const BVH_Vec3d& lo,
                          const BVH_Vec3d& hi) { return detail::squaredDistanceToBox(p, lo, hi); },
                      [&](int i, double best) {
                        const Eigen::Vector3d& a = points_[static_cast<std::size_t>(i)];
                        const Eigen::Vector3d& b = points_[(static_cast<std::size_t>(i) + 1) % n];
                        const double t = detail::closestOnSegment(p, a, b);
                        const double d2 = (a + t * (b - a) - p).squaredNorm();
                        if (d2 < best || (d2 == best && i < bestSeg)) {
                          bestSeg = i;
                          bestT = t;
                          return d2;
                        }
                        return best;
                      });
  const Eigen::Vector3d& a = points_[static_cast<std::size_t>(bestSeg)];
  const Eigen::Vector3d& b = points_[(static_cast<std::size_t>(bestSeg) + 1) % n];
  CurvePoint c;
  c.point = a + bestT * (b - a);
  c.tangent = (b - a).normalized();
  c.s = stations_[static_cast<std::size_t>(bestSeg)] +
        bestT * (stations_[static_cast<std::size_t>(bestSeg) + 1] -
                 stations_[static_cast<std::size_t>(bestSeg)]);
  return c;
}

CurvePoint BoundaryCurve::at(double s) const {
  if (!index_) throw std::invalid_argument("BoundaryCurve::at: empty curve");
  const double len = length();
  if (closed_) {
    s = std::fmod(s, len);
    if (s < 0) s += len;
  } else {
    s = std::clamp(s, 0.0, len);
  }
  const std::size_t nseg = stations_.size() - 1;
  std::size_t i = static_cast<std::size_t>(std::upper_bound(stations_.begin(), stations_.end(), s) -
                                           stations_.begin());
  i = std::min(i == 0 ? 0 : i - 1, nseg - 1);
  const Eigen::Vector3d& a = points_[i];
  const Eigen::Vector3d& b = points_[(i + 1) % points_.size()];
  const double seg = stations_[i + 1] - stations_[i];
  const double t = seg > 0 ? std::clamp((s - stations_[i]) / seg, 0.0, 1.0) : 0.0;
  CurvePoint c;
  c.point = a + t * (b - a);
  c.tangent = (b - a).normalized();
  c.s = s;
  return c;
}

std::vector<Eigen::Vector3d> BoundaryCurve::sampleUniform(int n) const {
  if (!index_) throw std::invalid_argument("BoundaryCurve::sampleUniform: empty curve");
  if (n < (closed_ ? 1 : 2))
    throw std::invalid_argument("BoundaryCurve::sampleUniform: need n >= " +
                                std::string(closed_ ? "1" : "2") + ", got " + std::to_string(n));
  const double len = length();
  const double step = closed_ ? len / n : len / (n - 1);
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    out.push_back(k == n - 1 && !closed_ ? points_.back() : at(k * step).point);
  return out;
}

}  // namespace hexweb::reference
