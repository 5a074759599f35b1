// The footprint domain (kernel/lattice/footprint): points inside the outline and, with a margin,
// within margin·edge outside it.
#include "kernel/lattice/footprint.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

using hexweb::lattice::IJ;
using hexweb::lattice::Lattice;
namespace lattice = hexweb::lattice;
using Outline = std::vector<std::vector<Eigen::Vector2d>>;

namespace {

Outline ellipse(double a, double b, int n = 90) {
  Outline o(1);
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * M_PI * k / n;
    o[0].emplace_back(a * std::cos(t) + 0.3, b * std::sin(t) - 0.2);
  }
  return o;
}

// An L-shaped (non-convex) outline.
Outline lShape() {
  return {{{0.0, 0.0}, {10.0, 0.0}, {10.0, 4.0}, {4.0, 4.0}, {4.0, 9.0}, {0.0, 9.0}}};
}

double distanceToOutline(const Outline& o, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& loop : o)
    for (size_t a = 0; a < loop.size(); ++a) {
      const Eigen::Vector2d A = loop[a], B = loop[(a + 1) % loop.size()];
      const double t = std::clamp((p - A).dot(B - A) / (B - A).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (A + t * (B - A) - p).norm());
    }
  return best;
}

// Inside by winding of a simple polygon (independent of insideOutline's even-odd test).
bool insideSimple(const Outline& o, const Eigen::Vector2d& p) {
  double w = 0.0;
  const auto& loop = o[0];
  for (size_t a = 0; a < loop.size(); ++a) {
    const Eigen::Vector2d u = loop[a] - p, v = loop[(a + 1) % loop.size()] - p;
    w += std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
  }
  return std::abs(w) > M_PI;
}

std::set<std::pair<int, int>> ijSet(const Lattice& L) {
  std::set<std::pair<int, int>> s;
  for (const IJ& q : L.ijs()) s.insert({q.i, q.j});
  return s;
}

// Lattice points (edge h) over a window covering the outline's bbox grown by `grow`, with
// pred(point) true.
template <class Pred>
std::set<std::pair<int, int>> bruteForce(const Outline& o, double h, double grow, Pred pred) {
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& loop : o)
    for (const auto& p : loop) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  lo.array() -= grow + 2.0 * h;
  hi.array() += grow + 2.0 * h;
  std::set<std::pair<int, int>> out;
  const int jr = static_cast<int>(std::ceil(std::max(lo.norm(), hi.norm()) / (0.8 * h))) + 4;
  for (int j = -jr; j <= jr; ++j)
    for (int i = -2 * jr; i <= 2 * jr; ++i) {
      const Eigen::Vector2d q = lattice::latticePoint({i, j}, h);
      if ((q.array() < lo.array()).any() || (q.array() > hi.array()).any()) continue;
      if (pred(q)) out.insert({i, j});
    }
  return out;
}

// Vertices of the triangles of the lattice on `pts`.
std::set<std::pair<int, int>> triangleVertices(const std::set<std::pair<int, int>>& pts) {
  std::vector<IJ> v;
  for (const auto& [i, j] : pts) v.push_back({i, j});
  const Lattice L = Lattice::fromPoints(v);
  std::set<std::pair<int, int>> out;
  for (const auto& t : L.triangles())
    for (int k : t) out.insert({L.ij(k).i, L.ij(k).j});
  return out;
}

}  // namespace

TEST(Footprint, InsideOutlineEvenOdd) {
  const Outline sq = {{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{1, 1}, {3, 1}, {3, 3}, {1, 3}}};
  EXPECT_TRUE(lattice::insideOutline(sq, {0.5, 0.5}));
  EXPECT_FALSE(lattice::insideOutline(sq, {2.0, 2.0}));  // in the hole
  EXPECT_FALSE(lattice::insideOutline(sq, {5.0, 2.0}));
}

TEST(Footprint, MarginZeroIsThePlainFootprint) {
  const Outline o = ellipse(9.0, 6.0);
  const double h = 0.7;
  const auto fp = lattice::footprintLattice(o, 0, h);
  const auto fp0 = lattice::footprintLattice(o, 0, h, 0.0);
  EXPECT_EQ(ijSet(fp.lattice), ijSet(fp0.lattice));
  EXPECT_EQ(fp.edge, fp0.edge);
  // Exactly the vertices of the triangles of the inside points (a convex outline: one piece).
  const auto want =
      triangleVertices(bruteForce(o, h, 0.0, [&](const auto& q) { return insideSimple(o, q); }));
  EXPECT_EQ(ijSet(fp.lattice), want);
  // By vertex target too: every kept point inside.
  const auto fpt = lattice::footprintLattice(o, 500, 0.0, 0.0);
  EXPECT_GE(fpt.lattice.numVertices(), 500);
  for (const auto& p : fpt.planar) EXPECT_TRUE(insideSimple(o, p)) << p.transpose();
}

TEST(Footprint, MarginKeepsExactlyThePointsNearTheOutline) {
  for (const Outline& o : {ellipse(9.0, 6.0), lShape()})
    for (double m : {1.5, 2.0, 3.25}) {
      const double h = 0.6;
      const auto fp = lattice::footprintLattice(o, 0, h, m);
      EXPECT_DOUBLE_EQ(fp.edge, h);
      ASSERT_EQ(fp.planar.size(), static_cast<size_t>(fp.lattice.numVertices()));
      int outside = 0;
      for (int v = 0; v < fp.lattice.numVertices(); ++v) {
        const Eigen::Vector2d p = fp.planar[v];
        EXPECT_LT((p - lattice::latticePoint(fp.lattice.ij(v), h)).norm(), 1e-12);
        const bool in = insideSimple(o, p);
        outside += !in;
        EXPECT_TRUE(in || distanceToOutline(o, p) <= m * h + 1e-9)
            << "margin " << m << ": kept point " << p.transpose() << " at "
            << distanceToOutline(o, p) << " > " << m * h;
      }
      EXPECT_GT(outside, 0) << "margin " << m;
      // Every point inside or within m·h is kept (the band is at least one edge wide, so every
      // such point is a vertex of a triangle in it).
      const auto want = bruteForce(o, h, m * h, [&](const auto& q) {
        return insideSimple(o, q) || distanceToOutline(o, q) <= m * h - 1e-9;
      });
      const auto got = ijSet(fp.lattice);
      for (const auto& ij : want)
        EXPECT_TRUE(got.count(ij)) << "margin " << m << ": lattice point (" << ij.first << ","
                                   << ij.second << ") within the margin is missing";
    }
}

TEST(Footprint, MarginWithVertexTarget) {
  const Outline o = ellipse(9.0, 6.0);
  for (double m : {0.0, 1.0, 4.0}) {
    for (int target : {200, 800}) {
      const auto fp = lattice::footprintLattice(o, target, 0.0, m);
      EXPECT_GE(fp.lattice.numVertices(), target) << "margin " << m;
      // Not wildly more than asked (the target counts the margin's points).
      EXPECT_LE(fp.lattice.numVertices(), 1.5 * target) << "margin " << m;
      for (const auto& p : fp.planar)
        EXPECT_TRUE(insideSimple(o, p) || distanceToOutline(o, p) <= m * fp.edge + 1e-9);
    }
  }
  EXPECT_THROW(lattice::footprintLattice(o, 200, 0.0, -1.0), std::invalid_argument);
}
