#include <gtest/gtest.h>

#include <cmath>

#include "kernel/analysis/dof.h"
#include "kernel/analysis/quality.h"

using namespace hexweb;

// Paper Example 6: a cylinder lattice of m closed L1 polylines with n vertices each, L2 and L3
// geodesic, every k-th L1 polyline horizontal: d.o.f. = n(m+4) - (n-1)⌊m/k⌋.
TEST(Dof, Example6CylinderFormula) {
  for (int n : {12, 20}) {
    for (int m : {8, 13}) {
      for (int k : {1, 3, 6}) {
        const auto L = lattice::Lattice::cylinder(n, m);
        const auto d = analysis::countDof(
            L, {{2, "geodesic", 1, 0}, {3, "geodesic", 1, 0}, {1, "horizontal", k, 0}});
        EXPECT_EQ(d.variables, 3L * n * m);
        EXPECT_EQ(d.lines[0].conditions + d.lines[1].conditions, 2L * n * (m - 2));
        // Indices 0..m-1 selected every k from 0: ceil(m/k) polylines; the paper's ⌊m/k⌋
        // counts them when k divides m or the offset skips the remainder.
        const long horizontal = (m + k - 1) / k;
        EXPECT_EQ(d.lines[2].conditions, (n - 1) * horizontal);
        EXPECT_EQ(d.remaining(), static_cast<long>(n) * (m + 4) - (n - 1) * horizontal);
      }
    }
  }
  // k divides m: exactly the paper's formula.
  const auto L = lattice::Lattice::cylinder(16, 12);
  const auto d = analysis::countDof(
      L, {{2, "geodesic", 1, 0}, {3, "geodesic", 1, 0}, {1, "horizontal", 6, 0}});
  EXPECT_EQ(d.remaining(), 16L * (12 + 4) - 15L * (12 / 6));
}

// Sec. 3.2: three geodesic families leave 3·#boundary vertices.
TEST(Dof, ThreeGeodesicFamiliesLeaveBoundaryCoordinates) {
  for (int side : {4, 7, 10}) {
    const auto L = lattice::Lattice::hexagon(side);
    const auto d = analysis::countDof(
        L, {{1, "geodesic", 1, 0}, {2, "geodesic", 1, 0}, {3, "geodesic", 1, 0}});
    EXPECT_EQ(d.remaining(), 3L * (L.numVertices() - L.numInterior()));
  }
}

// Sec. 3.1: C_planar = #vertices - 3 #planes over polylines with more than 3 vertices, and three
// planar families leave at least 3 d.o.f. per plane. Counted from the hexagon's shape, not from
// the lattice code: hexagon(s) (|i|, |j|, |i+j| <= s-1) has 3s²-3s+1 vertices and, in each
// family, 2s-1 polylines; the one with index k has 2s-1-|k| vertices.
TEST(Dof, PlanarFamilies) {
  const int s = 9;
  const auto L = lattice::Lattice::hexagon(s);
  const long V = 3L * s * s - 3 * s + 1;  // 217
  ASSERT_EQ(L.numVertices(), V);
  const auto d =
      analysis::countDof(L, {{1, "planar", 1, 0}, {2, "planar", 1, 0}, {3, "planar", 1, 0}});
  // Every polyline has at least s = 9 > 3 vertices: per family C = #V - 3(2s-1).
  const long planesPerFamily = 2 * s - 1;
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(d.lines[r].conditions, V - 3 * planesPerFamily) << "L" << r + 1;
    EXPECT_EQ(d.lines[r].polylines, planesPerFamily) << "L" << r + 1;
  }
  EXPECT_EQ(d.variables, 3 * V);
  EXPECT_EQ(d.conditions(), 3 * (V - 3 * planesPerFamily));  // 498
  // With no polyline below 4 vertices the paper's bound 3·#planes is met with equality.
  EXPECT_EQ(d.remaining(), 3 * 3 * planesPerFamily);  // 153
  // Circular (2(n-3) per polyline) on L1 every 4th from 0: indices -8, -4, 0, 4, 8 with
  // 9, 13, 17, 13, 9 vertices: 2·(6 + 10 + 14 + 10 + 6) = 92. Vertical (n-2) on L2 every 2nd
  // from 1: indices ±1, ±3, ±5, ±7 with 16, 14, 12, 10 vertices: 2·(14 + 12 + 10 + 8) = 88.
  const auto c = analysis::countDof(L, {{1, "circular", 4, 0}, {2, "vertical", 2, 1}});
  EXPECT_EQ(c.lines[0].conditions, 92);
  EXPECT_EQ(c.lines[0].polylines, 5);
  EXPECT_EQ(c.lines[1].conditions, 88);
  EXPECT_EQ(c.lines[1].polylines, 8);
  // Short polylines add nothing: a 3 x 3 parallelogram's L1 polylines have 3 vertices.
  const auto p = analysis::countDof(lattice::Lattice::parallelogram(3, 3), {{1, "planar", 1, 0}});
  EXPECT_EQ(p.lines[0].conditions, 0);
  EXPECT_EQ(p.lines[0].polylines, 0);
}

TEST(Quality, FiguresOfAKnownWeb) {
  // A flat regular lattice: planar, geodesic, zero fairness III; scaled by the diagonal.
  lattice::Web web;
  web.lattice = lattice::Lattice::hexagon(6);
  web.V.resize(web.lattice.numVertices(), 3);
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    const auto p = web.lattice.ij(v);
    web.V.row(v) << 2.0 * (p.i + 0.5 * p.j), 2.0 * std::sqrt(3.0) / 2.0 * p.j, 0.0;
  }
  web.resetInfo();
  for (int r = 0; r < 3; ++r)
    for (auto& info : web.info[r]) info.properties = {"planar", "geodesic"};
  analysis::QualityRequest req;
  req.fairingOrders = {std::vector<int>{2, 3}, std::vector<int>{3}, std::vector<int>{}};
  const auto q = analysis::measureQuality(web, req);
  ASSERT_TRUE(q.planarity.applies());
  EXPECT_NEAR(*q.planarity.overall, 0.0, 1e-12);
  EXPECT_NEAR(*q.kappaG.overall, 0.0, 1e-12);
  EXPECT_NEAR(*q.fairnessIII.overall, 0.0, 1e-12);
  EXPECT_TRUE(q.fairnessII.family[0].has_value());
  EXPECT_FALSE(q.fairnessII.family[1].has_value());
  EXPECT_FALSE(q.proximity.applies());
  EXPECT_NEAR(q.meanEdge, 2.0, 1e-12);
  // Bend the lattice so that its lines become twisted space curves (a line over a straight
  // trace in xy would stay in a vertical plane): planarity reacts, relative figures use the
  // diagonal.
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    const double x = web.V(v, 0), y = web.V(v, 1);
    web.V.row(v) << x + 0.05 * y * y, y, 0.02 * x * y * y;
  }
  const auto q2 = analysis::measureQuality(web, req);
  EXPECT_GT(*q2.planarity.overall, 0.01);
  EXPECT_GT(*q2.kappaG.overall, 1e-4);
  EXPECT_NEAR(*q2.planarity.relative(), *q2.planarity.overall / q2.bboxDiagonal, 1e-15);
  EXPECT_NEAR(*q2.kappaG.relative(), *q2.kappaG.overall * q2.bboxDiagonal, 1e-12);
  EXPECT_NEAR(analysis::horizontalityOf({{0, 0, 1}, {1, 0, 3}}), 1.0, 1e-15);
  EXPECT_NEAR(analysis::verticalityOf({{0, 0, 0}, {1, 0.5, 7}, {2, 0, 1}}), 1.0 / 3.0, 1e-12);
}
