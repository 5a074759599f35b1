#include "kernel/reference/bvh_detail.h"

#include <BVH_BoxSet.hxx>
#include <BVH_LinearBuilder.hxx>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hexweb::reference::detail {

PointOnTriangle closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  auto at = [&](double u, double v, double w) {
    PointOnTriangle r;
    r.bary = Eigen::Vector3d(u, v, w);
    r.point = u * a + v * b + w * c;
    r.squaredDistance = (p - r.point).squaredNorm();
    return r;
  };
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return at(1, 0, 0);
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return at(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return at(1 - v, v, 0);
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return at(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return at(1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return at(0, 1 - w, w);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {  // degenerate (collinear) triangle: best of its three edges
    PointOnTriangle best = at(1, 0, 0);
    const Eigen::Vector3d* v[3] = {&a, &b, &c};
    for (int e = 0; e < 3; ++e) {
      const double s = closestOnSegment(p, *v[e], *v[(e + 1) % 3]);
      Eigen::Vector3d w = Eigen::Vector3d::Zero();
      w[e] = 1 - s;
      w[(e + 1) % 3] = s;
      PointOnTriangle cand = at(w[0], w[1], w[2]);
      if (cand.squaredDistance < best.squaredDistance) best = cand;
    }
    return best;
  }
  const double v = vb / sum, w = vc / sum;
  return at(1 - v - w, v, w);
}

std::optional<LineTriangleHit> intersectLineTriangle(const Eigen::Vector3d& p,
                                                     const Eigen::Vector3d& d,
                                                     const Eigen::Vector3d& a,
                                                     const Eigen::Vector3d& b,
                                                     const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  // Relative test: the line lies in the triangle's plane (or the triangle is degenerate).
  if (std::abs(det) <= 1e-14 * d.norm() * e1.norm() * e2.norm()) return std::nullopt;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = p - a;
  const double u = inv * s.dot(h);
  // A small slack so a line through a shared edge is not lost between its two triangles.
  constexpr double kSlack = 1e-12;
  if (u < -kSlack || u > 1 + kSlack) return std::nullopt;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = inv * d.dot(q);
  if (v < -kSlack || u + v > 1 + kSlack) return std::nullopt;
  LineTriangleHit hit;
  hit.t = inv * e2.dot(q);
  const double uu = std::clamp(u, 0.0, 1.0);
  const double vv = std::clamp(v, 0.0, 1.0 - uu);
  hit.bary = Eigen::Vector3d(1 - uu - vv, uu, vv);
  return hit;
}

double closestOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  if (!(l2 > 0.0)) return 0.0;
  return std::clamp((p - a).dot(ab) / l2, 0.0, 1.0);
}

double squaredDistanceToBox(const Eigen::Vector3d& p, const BVH_Vec3d& lo, const BVH_Vec3d& hi) {
  double s = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double x = p[k];
    if (x < lo[k]) {
      s += (lo[k] - x) * (lo[k] - x);
    } else if (x > hi[k]) {
      s += (x - hi[k]) * (x - hi[k]);
    }
  }
  return s;
}

double lineBoxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const BVH_Vec3d& lo,
                       const BVH_Vec3d& hi) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double t0 = -kInf, t1 = kInf;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (p[k] < lo[k] || p[k] > hi[k]) return kInf;
      continue;
    }
    double a = (lo[k] - p[k]) / d[k], b = (hi[k] - p[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  // Widen a little: the box test must never reject a hit the triangle test accepts.
  const double pad = 1e-9 * (std::abs(t0) + std::abs(t1) + 1.0);
  if (t0 > t1 + pad) return kInf;
  if (t0 <= 0.0 && t1 >= 0.0) return 0.0;
  return std::max(0.0, std::min(std::abs(t0), std::abs(t1)) - pad);
}

void BoxTree::build(const std::vector<Eigen::AlignedBox3d>& boxes) {
  tree_.Nullify();
  order_.clear();
  if (boxes.empty()) return;
  // Leaf size 4 and the linear (Morton code) builder: the web's index is rebuilt every solver
  // iteration, so build time matters more than the last percent of query speed.
  opencascade::handle<BVH_LinearBuilder<double, 3>> builder =
      new BVH_LinearBuilder<double, 3>(4, BVH_Constants_MaxTreeDepth);
  BVH_BoxSet<double, 3, int> set(builder);
  set.SetSize(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Eigen::AlignedBox3d& b = boxes[i];
    set.Add(static_cast<int>(i),
            BVH_Box<double, 3>(BVH_Vec3d(b.min().x(), b.min().y(), b.min().z()),
                               BVH_Vec3d(b.max().x(), b.max().y(), b.max().z())));
  }
  set.Build();
  tree_ = set.BVH();
  order_.resize(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) order_[k] = set.Element(static_cast<int>(k));
}

void BoxTree::refit(const std::vector<Eigen::AlignedBox3d>& boxes) {
  if (empty()) return;
  if (boxes.size() != order_.size())
    throw std::invalid_argument("BoxTree::refit: " + std::to_string(boxes.size()) +
                                " boxes for a tree over " + std::to_string(order_.size()));
  // OCCT's builders append children after their parent, so a reverse sweep sees children first.
  for (int node = tree_->Length() - 1; node >= 0; --node) {
    const BVH_Vec4i& info = tree_->NodeInfoBuffer()[node];
    Eigen::AlignedBox3d box;
    box.setEmpty();
    if (info.x() != 0) {
      for (int k = info.y(); k <= info.z(); ++k)
        box.extend(boxes[static_cast<std::size_t>(order_[k])]);
    } else {
      for (int child : {info.y(), info.z()}) {
        if (child <= node) throw std::logic_error("BoxTree::refit: unexpected node order");
        const BVH_Vec3d& lo = tree_->MinPoint(child);
        const BVH_Vec3d& hi = tree_->MaxPoint(child);
        box.extend(Eigen::Vector3d(lo.x(), lo.y(), lo.z()));
        box.extend(Eigen::Vector3d(hi.x(), hi.y(), hi.z()));
      }
    }
    tree_->MinPoint(node) = BVH_Vec3d(box.min().x(), box.min().y(), box.min().z());
    tree_->MaxPoint(node) = BVH_Vec3d(box.max().x(), box.max().y(), box.max().z());
  }
}

}  // namespace hexweb::reference::detail
