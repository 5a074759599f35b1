#include "kernel/lattice/lattice.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

using hexweb::lattice::Lattice;

namespace {

// Every edge of the triangulation belongs to exactly one polyline of exactly one family.
void expectFamiliesPartitionEdges(const Lattice& L) {
  std::set<std::pair<int, int>> meshEdges;
  for (const auto& t : L.triangles())
    for (int k = 0; k < 3; ++k) meshEdges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  std::map<std::pair<int, int>, int> seen;
  for (int r = 1; r <= 3; ++r)
    for (const auto& e : L.edges(r)) seen[std::minmax(e[0], e[1])] += 1;
  for (const auto& e : meshEdges) EXPECT_EQ(seen[e], 1) << e.first << "-" << e.second;
  for (const auto& [e, n] : seen) EXPECT_EQ(n, 1);
}

}  // namespace

TEST(Lattice, HexagonCounts) {
  for (int n = 1; n <= 12; ++n) {
    const Lattice L = Lattice::hexagon(n);
    EXPECT_EQ(L.numVertices(), 3 * n * n - 3 * n + 1);
    EXPECT_EQ(static_cast<int>(L.triangles().size()), 6 * (n - 1) * (n - 1));
    // Interior vertices of a hexagon of side n form a hexagon of side n-1.
    if (n >= 2) {
      EXPECT_EQ(L.numInterior(), 3 * (n - 1) * (n - 1) - 3 * (n - 1) + 1);
    }
    for (int r = 1; r <= 3; ++r)
      EXPECT_EQ(static_cast<int>(L.polylines(r).size()), n == 1 ? 0 : 2 * n - 1);
    expectFamiliesPartitionEdges(L);
  }
}

TEST(Lattice, ParallelogramAndTriangle) {
  const Lattice P = Lattice::parallelogram(5, 7);
  EXPECT_EQ(P.numVertices(), 35);
  EXPECT_EQ(P.triangles().size(), 2u * 4 * 6);
  EXPECT_EQ(P.polylines(1).size(), 5u);
  EXPECT_EQ(P.polylines(2).size(), 7u);
  EXPECT_EQ(P.polylines(3).size(), 5u + 7u - 1u - 2u);  // i+j = 1 .. 10 (corners are single points)
  expectFamiliesPartitionEdges(P);
  const Lattice T = Lattice::triangle(6);
  EXPECT_EQ(T.numVertices(), 21);
  EXPECT_EQ(T.triangles().size(), 25u);
  expectFamiliesPartitionEdges(T);
  ASSERT_EQ(P.boundaryLoops().size(), 1u);
  EXPECT_EQ(P.boundaryLoops()[0].size(), 2u * (4 + 6));
}

TEST(Lattice, PolylineOrderFollowsPaperEq1) {
  const Lattice L = Lattice::parallelogram(6, 6);
  for (int r = 1; r <= 3; ++r) {
    for (const auto& pl : L.polylines(r)) {
      for (size_t k = 0; k + 1 < pl.vertices.size(); ++k) {
        const auto a = L.ij(pl.vertices[k]), b = L.ij(pl.vertices[k + 1]);
        const hexweb::lattice::IJ step = {b.i - a.i, b.j - a.j};
        const hexweb::lattice::IJ expected = r == 1   ? hexweb::lattice::IJ{0, 1}
                                             : r == 2 ? hexweb::lattice::IJ{1, 0}
                                                      : hexweb::lattice::IJ{1, -1};
        EXPECT_EQ(step, expected);
      }
      const auto p = L.ij(pl.vertices[0]);
      EXPECT_EQ(pl.index, r == 1 ? p.i : r == 2 ? p.j : p.i + p.j);
    }
  }
}

TEST(Lattice, RingIsCyclicWithOppositeEdgesInOneFamily) {
  const Lattice L = Lattice::hexagon(4);
  const int v = L.vertex(0, 0);
  ASSERT_TRUE(L.isInterior(v));
  const auto rg = L.ring(v);
  // e_r and e_{r+3} are the two edges of the polyline of family r through v.
  for (int r = 1; r <= 3; ++r) {
    bool found = false;
    for (const auto& pl : L.polylines(r))
      for (size_t k = 1; k + 1 < pl.vertices.size(); ++k)
        if (pl.vertices[k] == v) {
          found = true;
          std::set<int> nb = {pl.vertices[k - 1], pl.vertices[k + 1]};
          EXPECT_EQ(nb, (std::set<int>{rg[r - 1], rg[r + 2]}));
        }
    EXPECT_TRUE(found);
  }
  // Consecutive ring vertices are adjacent (share a triangle with v): cyclic order.
  std::set<std::set<int>> tris;
  for (const auto& t : L.triangles()) tris.insert({t[0], t[1], t[2]});
  for (int k = 0; k < 6; ++k) EXPECT_TRUE(tris.count({v, rg[k], rg[(k + 1) % 6]})) << k;
}

TEST(Lattice, CylinderHasClosedL1AndTwoBoundaryLoops) {
  const int n = 12, m = 7;
  const Lattice L = Lattice::cylinder(n, m);
  EXPECT_EQ(L.numVertices(), n * m);
  ASSERT_EQ(L.polylines(1).size(), static_cast<size_t>(m));
  for (const auto& pl : L.polylines(1)) {
    EXPECT_TRUE(pl.closed);
    EXPECT_EQ(pl.vertices.size(), static_cast<size_t>(n));
  }
  EXPECT_EQ(L.polylines(2).size(), static_cast<size_t>(n));
  EXPECT_EQ(L.polylines(3).size(), static_cast<size_t>(n));
  for (const auto& pl : L.polylines(3)) EXPECT_EQ(pl.vertices.size(), static_cast<size_t>(m));
  EXPECT_EQ(L.numInterior(), n * (m - 2));
  EXPECT_EQ(L.boundaryLoops().size(), 2u);
  expectFamiliesPartitionEdges(L);
}

TEST(Lattice, FootprintWithGapSplitsLines) {
  std::vector<hexweb::lattice::IJ> pts;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j)
      if (!(j == 4 && i >= 2 && i <= 6)) pts.push_back({i, j});
  const Lattice L = Lattice::fromPoints(pts);
  int parts = 0;
  for (const auto& pl : L.polylines(1))
    if (pl.index == 3) ++parts;
  EXPECT_EQ(parts, 2);
  expectFamiliesPartitionEdges(L);
}

TEST(Lattice, EveryKth) {
  using hexweb::lattice::selectsIndex;
  EXPECT_TRUE(selectsIndex(0, 4, 0));
  EXPECT_TRUE(selectsIndex(-4, 4, 0));
  EXPECT_TRUE(selectsIndex(5, 4, 1));
  EXPECT_FALSE(selectsIndex(6, 4, 1));
  EXPECT_TRUE(selectsIndex(7, 1, 0));
}
