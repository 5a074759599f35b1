// Quality figures measured against the web surface (boundary mode on-web, proximity
// reference-to-web) and with several boundary curves (kernel/analysis/quality).
#include "kernel/analysis/quality.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/kernel/planar/trivial_webs.h"

using namespace hexweb;

namespace {

// A flat square web: the parallelogram lattice on the square grid (i, j, 0)·h, [0, 10]².
lattice::Web squareWeb(int n = 11) {
  lattice::Web web;
  web.lattice = lattice::Lattice::parallelogram(n, n);
  web.V.resize(web.lattice.numVertices(), 3);
  const double h = 10.0 / (n - 1);
  for (int v = 0; v < web.lattice.numVertices(); ++v)
    web.V.row(v) << h * web.lattice.ij(v).i, h * web.lattice.ij(v).j, 0.0;
  web.resetInfo();
  return web;
}

reference::BoundaryCurve circle(const Eigen::Vector3d& c, double r, int n = 200) {
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * M_PI * k / n;
    pts.push_back(c + r * Eigen::Vector3d(std::cos(t), std::sin(t), 0.0));
  }
  return reference::BoundaryCurve(pts, true);
}

reference::Surface rectangle(double x0, double y0, double x1, double y1, double z) {
  Eigen::MatrixX3d V(4, 3);
  V << x0, y0, z, x1, y0, z, x1, y1, z, x0, y1, z;
  Eigen::MatrixX3i F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  return reference::Surface::fromMesh(V, F);
}

// Distance of p (in the plane z = 0) to the square [0, 10]².
double toSquare(const Eigen::Vector2d& p) {
  const Eigen::Vector2d q = p.cwiseMax(Eigen::Vector2d(0, 0)).cwiseMin(Eigen::Vector2d(10, 10));
  return (p - q).norm();
}

// A cylinder lattice of radius R, rows at height i·dz.
lattice::Web cylinderWeb(int around, int rows, double R, double dz) {
  lattice::Web web;
  web.lattice = lattice::Lattice::cylinder(around, rows);
  web.V.resize(web.lattice.numVertices(), 3);
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    const auto p = web.lattice.ij(v);
    const double a = 2.0 * M_PI * (p.j + 0.5 * p.i) / around;
    web.V.row(v) << R * std::cos(a), R * std::sin(a), dz * p.i;
  }
  web.resetInfo();
  return web;
}

// The rim of row i of the cylinder web, moved by `shift`, as a closed curve.
reference::BoundaryCurve rim(const lattice::Web& web, int row, const Eigen::Vector3d& shift) {
  std::vector<Eigen::Vector3d> pts;
  for (int j = 0; j < web.lattice.period(); ++j)
    pts.push_back(web.V.row(web.lattice.vertex(row, j)).transpose() + shift);
  return reference::BoundaryCurve(pts, true);
}

}  // namespace

TEST(Quality, BoundaryOnWebIsTheDistanceToTheSurface) {
  const lattice::Web web = squareWeb();
  const reference::BoundaryCurve inPlane = circle({5.0, 5.0, 0.0}, 3.0);
  analysis::QualityRequest req;
  req.boundary = &inPlane;
  req.boundaryOnWeb = true;
  req.boundarySamples = 500;
  const auto q = analysis::measureQuality(web, req);
  ASSERT_TRUE(q.boundary.applies());
  EXPECT_NEAR(*q.boundary.overall, 0.0, 1e-12);
  EXPECT_NEAR(*q.boundary.relative(), 0.0, 1e-12);
  // Lifted by h: every sample is h above the web.
  const double h = 0.37;
  const reference::BoundaryCurve lifted = circle({5.0, 5.0, h}, 3.0);
  req.boundary = &lifted;
  const auto q2 = analysis::measureQuality(web, req);
  EXPECT_NEAR(*q2.boundary.overall, h, 1e-12);
  EXPECT_NEAR(*q2.boundary.relative(), h / q2.bboxDiagonal, 1e-12);
  // The same curve in the default mode is measured against the web's rim: 2 to 2 + h away.
  req.boundaryOnWeb = false;
  req.boundarySamples = 800;  // a sample on the polygon's vertex at 45 degrees
  const auto q3 = analysis::measureQuality(web, req);
  EXPECT_NEAR(*q3.boundary.overall, std::hypot(5.0 - 3.0 * std::cos(M_PI / 4), h), 1e-6);
  // Through boundaryCurves too.
  req.boundaryOnWeb = true;
  req.boundary = nullptr;
  req.boundaryCurves = {&inPlane, &lifted};
  EXPECT_NEAR(*analysis::measureQuality(web, req).boundary.overall, h, 1e-12);
}

TEST(Quality, ProximityReferenceToWebReportsTheFarCorner) {
  const lattice::Web web = squareWeb();
  // A reference larger than the web: its corner (13, -1) is sqrt(3² + 1²) from the square.
  const reference::Surface S = rectangle(-1.0, -1.0, 13.0, 10.5, 0.0);
  analysis::QualityRequest req;
  req.surface = &S;
  req.proximityReferenceToWeb = true;
  req.proximitySamples = 2000;
  const auto q = analysis::measureQuality(web, req);
  ASSERT_TRUE(q.proximity.applies());
  double far = 0.0;
  for (const auto& c : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(13, -1), Eigen::Vector2d(13, 10.5),
                        Eigen::Vector2d(-1, 10.5)})
    far = std::max(far, toSquare(c));
  EXPECT_NEAR(far, std::sqrt(10.0), 1e-12);
  EXPECT_NEAR(*q.proximity.overall, far, 1e-9);
  // The web's vertices to the reference (default mode): all on it.
  req.proximityReferenceToWeb = false;
  EXPECT_NEAR(*analysis::measureQuality(web, req).proximity.overall, 0.0, 1e-12);
  // A reference above the web and inside it: its height.
  const reference::Surface above = rectangle(2.0, 3.0, 7.0, 8.0, 0.25);
  req.surface = &above;
  req.proximityReferenceToWeb = true;
  EXPECT_NEAR(*analysis::measureQuality(web, req).proximity.overall, 0.25, 1e-12);
}

// The proximity figure (vertices to the reference) takes the caller's closest points where a
// vertex is where they were found, and measures a vertex that moved. The known distances here
// are made up (not the true ones), so that the test sees which were used.
TEST(Quality, ProximityTakesKnownDistancesOnlyWhereTheVertexIsUnmoved) {
  lattice::Web web = squareWeb();
  const reference::Surface S = rectangle(-1.0, -1.0, 11.0, 11.0, 0.0);  // the web lies on it
  analysis::QualityRequest req;
  req.surface = &S;
  std::vector<Eigen::Vector3d> at;
  std::vector<double> known;
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    at.push_back(web.V.row(v).transpose());
    known.push_back(0.001 * (v % 5));
  }
  req.knownAt = &at;
  req.knownDistance = &known;
  EXPECT_DOUBLE_EQ(*analysis::measureQuality(web, req).proximity.overall, 0.004);
  // Vertex 7 lifted by 0.5 after its closest point was found: measured afresh, 0.5.
  web.V(7, 2) = 0.5;
  EXPECT_NEAR(*analysis::measureQuality(web, req).proximity.overall, 0.5, 1e-12);
  // Known distances of another length (another web): not used at all, all measured.
  known.pop_back();
  web.V(7, 2) = 0.0;
  EXPECT_NEAR(*analysis::measureQuality(web, req).proximity.overall, 0.0, 1e-12);
}

TEST(Quality, BoundaryCurvesUseTheirOwnRims) {
  const int rows = 7;
  const lattice::Web web = cylinderWeb(24, rows, 5.0, 1.0);
  ASSERT_EQ(web.lattice.boundaryLoops().size(), 2u);
  // Each rim's curve a known distance off its own rim (straight down / up): 0.1 and 0.3.
  const reference::BoundaryCurve bottom = rim(web, 0, {0.0, 0.0, -0.1});
  const reference::BoundaryCurve top = rim(web, rows - 1, {0.0, 0.0, 0.3});
  // boundaryLoopFor with several curves: the rim at the curve's height.
  for (const auto& [curve, row] : {std::pair{&bottom, 0}, std::pair{&top, rows - 1}}) {
    const auto& loop = analysis::boundaryLoopFor(web.lattice, web.V, *curve, true);
    ASSERT_FALSE(loop.empty());
    for (int v : loop) EXPECT_EQ(web.lattice.ij(v).i, row);
  }
  analysis::QualityRequest req;
  req.boundarySamples = 400;
  req.boundaryCurves = {&bottom, &top};
  const auto q = analysis::measureQuality(web, req);
  ASSERT_TRUE(q.boundary.applies());
  EXPECT_NEAR(*q.boundary.overall, 0.3, 1e-9);
  // Either order.
  req.boundaryCurves = {&top, &bottom};
  EXPECT_NEAR(*analysis::measureQuality(web, req).boundary.overall, 0.3, 1e-9);
  // Offsets the other way round.
  const reference::BoundaryCurve bottom2 = rim(web, 0, {0.0, 0.0, -0.2});
  const reference::BoundaryCurve top2 = rim(web, rows - 1, {0.0, 0.0, 0.05});
  req.boundaryCurves = {&top2, &bottom2};
  EXPECT_NEAR(*analysis::measureQuality(web, req).boundary.overall, 0.2, 1e-9);
  // On the web surface instead: the cylinder ends at its rims, so the same distances.
  req.boundaryOnWeb = true;
  EXPECT_NEAR(*analysis::measureQuality(web, req).boundary.overall, 0.2, 1e-9);
}

// The Fig. 4 triviality test is part of the quality report where it applies, with the
// request's tolerance (kernel/planar/triviality.h; more cases in tests/kernel/planar).
TEST(Quality, TrivialityReportedWhereItApplies) {
  lattice::Web web = planar::testing::parallelProjection(Eigen::Vector3d(0.2, -0.3, 1.0));
  planar::testing::perturbPlanes(web, 2e-3, 5);
  const auto q = analysis::measureQuality(web, {});
  ASSERT_TRUE(q.triviality.has_value());
  EXPECT_TRUE(q.triviality->trivial) << q.triviality->maxSpread;
  EXPECT_EQ(q.triviality->tolerance, planar::TrivialityOptions{}.tolerance);
  analysis::QualityRequest strict;
  strict.triviality.tolerance = 1e-4;
  const auto s = analysis::measureQuality(web, strict);
  ASSERT_TRUE(s.triviality.has_value());
  EXPECT_FALSE(s.triviality->trivial);
  EXPECT_EQ(s.triviality->maxSpread, q.triviality->maxSpread);
  // The flat square web (straight polylines, no properties) has no planes to test.
  EXPECT_FALSE(analysis::measureQuality(squareWeb(), {}).triviality.has_value());
}
