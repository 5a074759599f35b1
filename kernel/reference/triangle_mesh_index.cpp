#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kernel/reference/bvh_detail.h"
#include "kernel/reference/surface.h"

namespace hexweb::reference {

struct TriangleMeshIndex::Impl {
  std::vector<std::array<Eigen::Vector3d, 3>> corners;  // per triangle
  std::vector<Eigen::Vector3d> normals;                 // unit face normals (zero if degenerate)
  Eigen::MatrixX3i F;                                   // for refit
  detail::BoxTree tree;
};

TriangleMeshIndex::TriangleMeshIndex() : impl_(std::make_unique<Impl>()) {}
TriangleMeshIndex::~TriangleMeshIndex() = default;
TriangleMeshIndex::TriangleMeshIndex(TriangleMeshIndex&&) noexcept = default;
TriangleMeshIndex& TriangleMeshIndex::operator=(TriangleMeshIndex&&) noexcept = default;

namespace {

// Corners, unit normals and boxes of the triangles F over V; checks V and F.
void gather(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
            std::vector<std::array<Eigen::Vector3d, 3>>& corners,
            std::vector<Eigen::Vector3d>& normals, std::vector<Eigen::AlignedBox3d>& boxes) {
  const Eigen::Index nv = V.rows();
  if (!V.allFinite())
    throw std::invalid_argument("TriangleMeshIndex: non-finite vertex coordinate");
  corners.resize(static_cast<std::size_t>(F.rows()));
  normals.resize(corners.size());
  boxes.resize(corners.size());
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    auto& c = corners[static_cast<std::size_t>(t)];
    for (int k = 0; k < 3; ++k) {
      const int id = F(t, k);
      if (id < 0 || id >= nv)
        throw std::invalid_argument("TriangleMeshIndex: triangle " + std::to_string(t) +
                                    " has vertex id " + std::to_string(id) + " out of range (" +
                                    std::to_string(nv) + " vertices)");
      c[k] = V.row(id).transpose();
    }
    const Eigen::Vector3d n = (c[1] - c[0]).cross(c[2] - c[0]);
    const double len = n.norm();
    normals[static_cast<std::size_t>(t)] =
        len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
    Eigen::AlignedBox3d& b = boxes[static_cast<std::size_t>(t)];
    b.setEmpty();
    for (int k = 0; k < 3; ++k) b.extend(c[k]);
  }
}

}  // namespace

void TriangleMeshIndex::build(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  if (!impl_) impl_ = std::make_unique<Impl>();
  std::vector<Eigen::AlignedBox3d> boxes;
  gather(V, F, impl_->corners, impl_->normals, boxes);
  impl_->F = F;
  impl_->tree.build(boxes);
}

void TriangleMeshIndex::refit(const Eigen::MatrixX3d& V) {
  if (!impl_ || impl_->tree.empty())
    throw std::invalid_argument("TriangleMeshIndex::refit: build the index first");
  std::vector<Eigen::AlignedBox3d> boxes;
  gather(V, impl_->F, impl_->corners, impl_->normals, boxes);
  impl_->tree.refit(boxes);
}

ClosestPoint TriangleMeshIndex::closest(const Eigen::Vector3d& p) const {
  if (!impl_ || impl_->tree.empty())
    throw std::invalid_argument("TriangleMeshIndex::closest: the index holds no triangles");
  const Impl& m = *impl_;
  detail::PointOnTriangle bestHit{};
  int bestTri = -1;
  m.tree.search([&](const BVH_Vec3d& lo,
                    const BVH_Vec3d& hi) { return detail::squaredDistanceToBox(p, lo, hi); },
                [&](int t, double best) {
                  const auto& c = m.corners[static_cast<std::size_t>(t)];
                  const detail::PointOnTriangle h =
                      detail::closestPointOnTriangle(p, c[0], c[1], c[2]);
                  // Ties go to the lower triangle id so the answer does not depend on the tree
                  // layout.
                  if (h.squaredDistance < best || (h.squaredDistance == best && t < bestTri)) {
                    bestHit = h;
                    bestTri = t;
                    return h.squaredDistance;
                  }
                  return best;
                });
  ClosestPoint r;
  r.point = bestHit.point;
  r.bary = bestHit.bary;
  r.triangle = bestTri;
  r.distance = std::sqrt(bestHit.squaredDistance);
  const Eigen::Vector3d& n = m.normals[static_cast<std::size_t>(bestTri)];
  if (n.squaredNorm() > 0.0) r.normal = n;
  return r;
}

std::optional<ClosestPoint> TriangleMeshIndex::lineHit(const Eigen::Vector3d& p,
                                                       const Eigen::Vector3d& d) const {
  if (!(d.squaredNorm() > 0.0) || !d.allFinite())
    throw std::invalid_argument("TriangleMeshIndex::lineHit: direction must be finite, non-zero");
  if (!impl_ || impl_->tree.empty()) return std::nullopt;
  const Impl& m = *impl_;
  int bestTri = -1;
  detail::LineTriangleHit bestHit{};
  m.tree.search([&](const BVH_Vec3d& lo,
                    const BVH_Vec3d& hi) { return detail::lineBoxDistance(p, d, lo, hi); },
                [&](int t, double best) {
                  const auto& c = m.corners[static_cast<std::size_t>(t)];
                  const auto h = detail::intersectLineTriangle(p, d, c[0], c[1], c[2]);
                  if (!h) return best;
                  const double a = std::abs(h->t);
                  if (a < best || (a == best && t < bestTri)) {
                    bestHit = *h;
                    bestTri = t;
                    return a;
                  }
                  return best;
                });
  if (bestTri < 0) return std::nullopt;
  const auto& c = m.corners[static_cast<std::size_t>(bestTri)];
  ClosestPoint r;
  r.triangle = bestTri;
  r.bary = bestHit.bary;
  r.point = bestHit.bary[0] * c[0] + bestHit.bary[1] * c[1] + bestHit.bary[2] * c[2];
  r.distance = (r.point - p).norm();
  const Eigen::Vector3d& n = m.normals[static_cast<std::size_t>(bestTri)];
  if (n.squaredNorm() > 0.0) r.normal = n;
  return r;
}

}  // namespace hexweb::reference
