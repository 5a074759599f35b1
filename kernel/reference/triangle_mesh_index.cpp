#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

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

MeshBorder::MeshBorder(const Eigen::MatrixX3i& F) : F_(F) {
  // Undirected edges, sorted, with the triangle and corner opposite: an edge met once is on the
  // border.
  struct Edge {
    int a, b, t, k;
  };
  std::vector<Edge> edges;
  edges.reserve(static_cast<std::size_t>(3 * F.rows()));
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const auto [a, b] = std::minmax(F(t, (k + 1) % 3), F(t, (k + 2) % 3));
      edges.push_back({a, b, static_cast<int>(t), k});
    }
  std::sort(edges.begin(), edges.end(),
            [](const Edge& x, const Edge& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  flags_.assign(static_cast<std::size_t>(F.rows()), 0);
  neighbours_.assign(F.rows() ? static_cast<std::size_t>(F.maxCoeff()) + 1 : 0, {-1, -1});
  std::vector<int> degree(neighbours_.size(), 0);  // border edges at a vertex
  auto link = [&](int v, int w) {
    const auto i = static_cast<std::size_t>(v);
    if (degree[i] < 2) neighbours_[i][static_cast<std::size_t>(degree[i])] = w;
    ++degree[i];
  };
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    if (j == i + 1) {
      flags_[static_cast<std::size_t>(edges[i].t)] |= static_cast<unsigned char>(1 << edges[i].k);
      link(edges[i].a, edges[i].b);
      link(edges[i].b, edges[i].a);
    }
    i = j;
  }
  for (std::size_t v = 0; v < degree.size(); ++v)
    if (degree[v] != 2) neighbours_[v] = {-1, -1};
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (degree[static_cast<std::size_t>(F(t, k))] > 0)
        flags_[static_cast<std::size_t>(t)] |= static_cast<unsigned char>(1 << (3 + k));
}

std::optional<std::pair<int, int>> MeshBorder::locate(int t, const Eigen::Vector3d& bary,
                                                      double eps) const {
  if (t < 0 || static_cast<std::size_t>(t) >= flags_.size()) return std::nullopt;
  const unsigned char f = flags_[static_cast<std::size_t>(t)];
  for (int k = 0; k < 3; ++k) {
    if (bary[k] > eps) continue;
    const int o1 = (k + 1) % 3, o2 = (k + 2) % 3;
    if (bary[o1] <= eps && (f & (1 << (3 + o2)))) return std::pair{F_(t, o2), F_(t, o2)};
    if (bary[o2] <= eps && (f & (1 << (3 + o1)))) return std::pair{F_(t, o1), F_(t, o1)};
    if (f & (1 << k)) return std::pair{F_(t, o1), F_(t, o2)};  // the edge opposite corner k
  }
  return std::nullopt;
}

std::array<int, 2> MeshBorder::neighbours(int v) const {
  if (v < 0 || static_cast<std::size_t>(v) >= neighbours_.size()) return {-1, -1};
  return neighbours_[static_cast<std::size_t>(v)];
}

}  // namespace hexweb::reference
