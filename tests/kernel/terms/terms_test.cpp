#include <gtest/gtest.h>

#include <array>
#include <random>
#include <set>

#include "kernel/lattice/lattice.h"
#include "kernel/lattice/web.h"
#include "kernel/terms/boundary.h"
#include "kernel/terms/fairing.h"
#include "kernel/terms/planar.h"
#include "kernel/terms/proximity.h"
#include "tests/kernel/jacobian_check.h"

using namespace hexweb;

namespace {

// A randomly perturbed, gently curved lattice of n×n vertices.
solve::Problem randomProblem(const lattice::Lattice& L, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  Eigen::MatrixX3d V(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v) {
    const double x = L.ij(v).i + 0.5 * L.ij(v).j, y = 0.866 * L.ij(v).j;
    V.row(v) << x + u(rng), y + u(rng), 0.05 * (x * x - y * y) + u(rng);
  }
  return solve::Problem(V);
}

std::vector<const lattice::Polyline*> all(const lattice::Lattice& L, int r) {
  std::vector<const lattice::Polyline*> p;
  for (const auto& pl : L.polylines(r)) p.push_back(&pl);
  return p;
}

std::vector<double> randomized(const Eigen::VectorXd& x, unsigned seed, double amp) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amp, amp);
  std::vector<double> y(x.data(), x.data() + x.size());
  for (double& v : y) v += u(rng);
  return y;
}

reference::Surface bumpSurface() {
  const int n = 30;
  Eigen::MatrixX3d V(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -2.0 + 12.0 * i / (n - 1), y = -2.0 + 12.0 * j / (n - 1);
      V.row(i * n + j) << x, y, 0.3 * std::sin(0.5 * x) * std::cos(0.4 * y);
    }
  Eigen::MatrixX3i F(2 * (n - 1) * (n - 1), 3);
  int f = 0;
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      F.row(f++) << i * n + j, (i + 1) * n + j, i * n + j + 1;
      F.row(f++) << (i + 1) * n + j, (i + 1) * n + j + 1, i * n + j + 1;
    }
  return reference::Surface::fromMesh(V, F);
}

}  // namespace

TEST(Terms, FairingJacobianAndValues) {
  // hexagon(s): 2s-1 polylines per family, 3s²-3s+1 vertices in all, so Σ(n - order) stencils
  // = 3s²-3s+1 - order·(2s-1); one block per stencil and coordinate.
  const int s = 5;
  const auto L = lattice::Lattice::hexagon(s);
  for (int order : {2, 3}) {
    solve::Problem pb = randomProblem(L, 3);
    terms::FairingTerm t(all(L, 1), order, "fair");
    const int stencils = 3 * s * s - 3 * s + 1 - order * (2 * s - 1);
    ASSERT_EQ(t.numBlocks(), 3 * stencils);
    EXPECT_EQ(t.summands(), stencils);
    EXPECT_TRUE(test::jacobianMatches(t, randomized(pb.x(), 4, 0.1), 1e-7));
    // Straight evenly spaced polylines have zero second and third differences.
    Eigen::MatrixX3d V(L.numVertices(), 3);
    for (int v = 0; v < L.numVertices(); ++v) V.row(v) << L.ij(v).i, L.ij(v).j, 0.0;
    solve::Problem flat(V);
    std::vector<double> r(1);
    for (int b = 0; b < t.numBlocks(); ++b) {
      t.evaluateBlock(b, flat.x().data(), r.data(), nullptr);
      EXPECT_NEAR(r[0], 0.0, 1e-12);
    }
  }
}

TEST(Terms, FairingOnClosedPolylinesWraps) {
  const auto L = lattice::Lattice::cylinder(8, 3);
  terms::FairingTerm t(all(L, 1), 3, "fair");
  ASSERT_EQ(t.numBlocks(), 3 * 3 * 8);
  EXPECT_EQ(t.summands(), 3 * 8);  // every vertex of a closed loop starts a stencil
  // The wrap-around stencil of L1(0) (vertices j = 6, 7, 0, 1) at positions x_j = j³ on the
  // x axis: 6³ - 3·7³ + 3·0 - 1 = 216 - 1029 - 1 = -814 (a straight stencil would give 0).
  Eigen::MatrixX3d V = Eigen::MatrixX3d::Zero(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v) V(v, 0) = std::pow(L.ij(v).j, 3);
  solve::Problem pb(V);
  bool found = false;
  for (int b = 0; b < t.numBlocks(); ++b) {
    const int* c = t.cols(b);
    if (c[0] == 3 * L.vertex(0, 6) && c[1] == 3 * L.vertex(0, 7) && c[2] == 3 * L.vertex(0, 0) &&
        c[3] == 3 * L.vertex(0, 1)) {
      double r;
      t.evaluateBlock(b, pb.x().data(), &r, nullptr);
      EXPECT_DOUBLE_EQ(r, -814.0);
      found = true;
    }
  }
  EXPECT_TRUE(found) << "no stencil wraps from j = 6 to j = 1";
}

TEST(Terms, PlanarJacobianAllKinds) {
  const auto L = lattice::Lattice::hexagon(6);
  for (auto kind :
       {terms::PlaneKind::Free, terms::PlaneKind::Vertical, terms::PlaneKind::Horizontal}) {
    solve::Problem pb = randomProblem(L, 5);
    terms::PlanarTerm t(pb, all(L, 2), kind, 1.3, "planar");
    // hexagon(6): 11 polylines, 91 vertices: a block per (vertex, polyline), and one
    // normalization block per plane with a normal (not for horizontal planes).
    ASSERT_GT(t.numBlocks(), 0);
    EXPECT_EQ(t.summands(), 91);
    EXPECT_EQ(t.numPlanes(), 11);
    EXPECT_EQ(t.numBlocks(), kind == terms::PlaneKind::Horizontal ? 91 : 91 + 11);
    EXPECT_TRUE(test::jacobianMatches(t, randomized(pb.x(), 6, 0.2), 1e-7));
  }
}

TEST(Terms, PlanarInitializationIsExactForPlanarPolylines) {
  const auto L = lattice::Lattice::parallelogram(6, 6);
  Eigen::MatrixX3d V(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v) {
    const double a = L.ij(v).i, b = L.ij(v).j;
    V.row(v) << b, 0.3 * b * b, 2.0 * a;  // L1(i) lies in the plane z = 2i
  }
  solve::Problem pb(V);
  auto& t = static_cast<terms::PlanarTerm&>(pb.addTerm(
      std::make_unique<terms::PlanarTerm>(pb, all(L, 1), terms::PlaneKind::Free, 1.0, "planar")));
  EXPECT_NEAR(pb.termEnergies(pb.x())[0], 0.0, 1e-20);
  for (int k = 0; k < t.numPlanes(); ++k)
    EXPECT_NEAR(std::abs(t.plane(k, pb.x().data()).n.z()), 1.0, 1e-12);
}

TEST(Terms, ProximityBothVariants) {
  const auto L = lattice::Lattice::parallelogram(7, 7);
  solve::Problem pb = randomProblem(L, 9);
  const reference::Surface S = bumpSurface();
  std::vector<int> all;
  for (int v = 0; v < L.numVertices(); ++v) all.push_back(v);
  terms::ProximityWebToReferenceTerm w2r(S, all);
  ASSERT_EQ(w2r.numBlocks(), 49);
  w2r.update(pb.x().data());
  EXPECT_TRUE(test::jacobianMatches(w2r, randomized(pb.x(), 1, 0.05), 1e-7));
  // At the current iterate the linearized residual is the true distance.
  std::vector<double> r(3);
  for (int b = 0; b < w2r.numBlocks(); ++b) {
    w2r.evaluateBlock(b, pb.x().data(), r.data(), nullptr);
    const Eigen::Vector3d p = pb.x().segment<3>(3 * all[b]);
    EXPECT_NEAR(Eigen::Vector3d(r[0], r[1], r[2]).norm(), S.closest(p).distance, 1e-9);
  }

  // Reference to web: the reference's samples held to their closest web points.
  terms::CurveOnWebTerm r2w(lattice::triangleMatrix(L), S.sampleUniform(200), "proximity");
  ASSERT_EQ(r2w.numBlocks(), 200);
  r2w.update(pb.x().data());
  EXPECT_TRUE(r2w.dynamic());
  EXPECT_TRUE(test::jacobianMatches(r2w, randomized(pb.x(), 2, 0.05), 1e-7));
}

TEST(Terms, BoundaryBothVariants) {
  const auto L = lattice::Lattice::hexagon(5);
  solve::Problem pb = randomProblem(L, 11);
  std::vector<Eigen::Vector3d> circle;
  for (int k = 0; k < 400; ++k) {
    const double a = 2 * M_PI * k / 400;
    circle.emplace_back(2 + 4.5 * std::cos(a), 1.5 + 4.5 * std::sin(a), 0.2 * std::sin(3 * a));
  }
  const reference::BoundaryCurve curve(circle, true);
  const auto& loop = L.boundaryLoops().at(0);
  terms::BoundaryTangentTerm tangent(curve, loop);
  // hexagon(5): the rim has 6·(5-1) = 24 vertices.
  ASSERT_EQ(loop.size(), 24u);
  ASSERT_EQ(tangent.numBlocks(), 24);
  tangent.update(pb.x().data());
  EXPECT_TRUE(test::jacobianMatches(tangent, randomized(pb.x(), 3, 0.05), 1e-7));
  terms::BoundaryClosestTerm closest(loop, true, curve.sampleUniform(120));
  ASSERT_EQ(closest.numBlocks(), 3 * 120);
  EXPECT_EQ(closest.summands(), 120);
  closest.update(pb.x().data());
  EXPECT_TRUE(test::jacobianMatches(closest, randomized(pb.x(), 4, 0.05), 1e-7));
}

// Values, not only derivatives: BoundaryClosestTerm on a square loop with hand-computed closest
// points. Loop (0,0,0), (2,0,0), (2,2,0), (0,2,0), closed.
TEST(Terms, BoundaryClosestValues) {
  Eigen::MatrixX3d V(4, 3);
  V << 0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0;
  solve::Problem pb(V);
  const std::vector<Eigen::Vector3d> samples = {
      {0.5, -1.0, 0.3},  // below edge 0-1: foot (0.5, 0, 0), t = 0.25
      {2.5, 1.5, -0.2},  // right of edge 1-2: foot (2, 1.5, 0), t = 0.75
      {1.0, 1.2, 0.0},   // inside, nearest edge 2-3 (0.8 away): foot (1, 2, 0), t = 0.5
  };
  terms::BoundaryClosestTerm t({0, 1, 2, 3}, true, samples);
  ASSERT_EQ(t.numBlocks(), 9);
  EXPECT_TRUE(t.dynamic());
  t.update(pb.x().data());
  // Per sample: the segment's vertices, t, and the residual sample − foot per coordinate.
  const int seg[3][2] = {{0, 1}, {1, 2}, {2, 3}};
  const double tt[3] = {0.25, 0.75, 0.5};
  const Eigen::Vector3d foot[3] = {{0.5, 0, 0}, {2, 1.5, 0}, {1, 2, 0}};
  for (int s = 0; s < 3; ++s)
    for (int c = 0; c < 3; ++c) {
      const int b = 3 * s + c;
      ASSERT_EQ(t.numCols(b), 2);
      EXPECT_EQ(t.cols(b)[0], 3 * seg[s][0] + c) << "sample " << s;
      EXPECT_EQ(t.cols(b)[1], 3 * seg[s][1] + c) << "sample " << s;
      double r, J[2];
      t.evaluateBlock(b, pb.x().data(), &r, J);
      EXPECT_NEAR(r, samples[s][c] - foot[s][c], 1e-15) << "sample " << s << " coordinate " << c;
      EXPECT_NEAR(J[0], -(1 - tt[s]), 1e-15);
      EXPECT_NEAR(J[1], -tt[s], 1e-15);
    }
  // Away from the update point the foot moves with the vertices at fixed t: vertex 1 moved by
  // (0, 0, 1) lifts sample 0's foot by t = 0.25 and sample 1's by 1 − 0.75.
  Eigen::VectorXd x = pb.x();
  x[3 * 1 + 2] += 1.0;
  double r;
  t.evaluateBlock(2, x.data(), &r, nullptr);
  EXPECT_NEAR(r, 0.3 - 0.25, 1e-15);
  t.evaluateBlock(5, x.data(), &r, nullptr);
  EXPECT_NEAR(r, -0.2 - 0.25, 1e-15);
  EXPECT_TRUE(test::jacobianMatches(t, {x.data(), x.data() + x.size()}, 1e-9));
}

// potentialPairs of BoundaryClosestTerm: exactly the segments' same-coordinate pairs, so that
// a sample can move to any segment; the open loop has no closing segment.
TEST(Terms, BoundaryClosestPotentialPairs) {
  for (bool closed : {true, false}) {
    terms::BoundaryClosestTerm t({4, 7, 9, 2}, closed, {{0, 0, 0}});
    std::vector<std::pair<int, int>> pairs;
    t.potentialPairs(pairs);
    std::set<std::pair<int, int>> got;
    for (const auto& [a, b] : pairs) got.insert(std::minmax(a, b));
    std::set<std::pair<int, int>> want;
    const int seg[4][2] = {{4, 7}, {7, 9}, {9, 2}, {2, 4}};
    for (int k = 0; k < (closed ? 4 : 3); ++k)
      for (int c = 0; c < 3; ++c) want.insert(std::minmax(3 * seg[k][0] + c, 3 * seg[k][1] + c));
    EXPECT_EQ(got, want) << (closed ? "closed" : "open");
    EXPECT_EQ(want.size(), closed ? 12u : 9u);
  }
}

// BoundaryTangentTerm: distance to the curve's tangent line, hand-computed on a straight curve
// along x and on a circle.
TEST(Terms, BoundaryTangentValues) {
  const reference::BoundaryCurve line({{-10, 0, 0}, {10, 0, 0}}, false);
  Eigen::MatrixX3d V(2, 3);
  V << 1, 2, 3, -4, -0.5, 0.25;
  solve::Problem pb(V);
  terms::BoundaryTangentTerm t(line, {0, 1});
  ASSERT_EQ(t.numBlocks(), 2);
  t.update(pb.x().data());
  double r[3], J[9];
  // (I − x xᵀ)(v − foot): the y and z components.
  t.evaluateBlock(0, pb.x().data(), r, J);
  EXPECT_NEAR(r[0], 0.0, 1e-15);
  EXPECT_NEAR(r[1], 2.0, 1e-15);
  EXPECT_NEAR(r[2], 3.0, 1e-15);
  const double P[9] = {0, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(J[k], P[k], 1e-15) << k;
  t.evaluateBlock(1, pb.x().data(), r, nullptr);
  EXPECT_NEAR(r[0], 0.0, 1e-15);
  EXPECT_NEAR(r[1], -0.5, 1e-15);
  EXPECT_NEAR(r[2], 0.25, 1e-15);
  // A vertex moved along the tangent keeps its residual (the foot and tangent are held).
  Eigen::VectorXd x = pb.x();
  x[0] += 0.7;
  t.evaluateBlock(0, x.data(), r, nullptr);
  EXPECT_NEAR(r[1], 2.0, 1e-15);
  EXPECT_NEAR(r[2], 3.0, 1e-15);

  // A circle of radius 3 in z = 0 (a 2000-gon); a vertex at radius 3.5, 0.4 above the plane,
  // at the mid-angle of a polygon edge, has residual (0.5 radially, 0.4 up) but for the
  // polygon's sagitta 3(1 − cos(π/2000)) there.
  std::vector<Eigen::Vector3d> circle;
  for (int k = 0; k < 2000; ++k) {
    const double a = 2 * M_PI * k / 2000;
    circle.emplace_back(3 * std::cos(a), 3 * std::sin(a), 0);
  }
  const reference::BoundaryCurve ring(circle, true);
  const double a = 2 * M_PI * 95.5 / 2000;
  Eigen::MatrixX3d W(1, 3);
  W << 3.5 * std::cos(a), 3.5 * std::sin(a), 0.4;
  solve::Problem pc(W);
  terms::BoundaryTangentTerm tc(ring, {0});
  tc.update(pc.x().data());
  tc.evaluateBlock(0, pc.x().data(), r, nullptr);
  const Eigen::Vector3d want(0.5 * std::cos(a), 0.5 * std::sin(a), 0.4);
  EXPECT_LT((Eigen::Vector3d(r[0], r[1], r[2]) - want).norm(),
            3 * (1 - std::cos(M_PI / 2000)) + 1e-9);
}

// ProximityWebToReferenceTerm values on the flat square [0, 2]² (z = 0, normal +z): the signed
// height above it inside; outside, the distance to the border edge's line or to the corner.
TEST(Terms, ProximityWebToReferenceValues) {
  const reference::Surface S = [] {
    Eigen::MatrixX3d V(4, 3);
    V << 0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0;
    Eigen::MatrixX3i F(2, 3);
    F << 0, 1, 2, 0, 2, 3;
    return reference::Surface::fromMesh(V, F);
  }();
  Eigen::MatrixX3d V(5, 3);
  V << 1.0, 0.5, 0.5, 1.5, 1.0, -0.25, 3.0, 1.0, 1.0, 3.0, 3.0, 1.0, 2.1, 1.0, 1.0;
  solve::Problem pb(V);
  terms::ProximityWebToReferenceTerm t(S, {0, 1, 2, 3, 4});
  // Before any update no position is one the closest points were found for (NaN).
  for (const auto& p : t.updatedAt()) EXPECT_FALSE(p == p);
  t.update(pb.x().data());
  const double want[5] = {0.5, -0.25, std::sqrt(2.0), std::sqrt(3.0), std::sqrt(1.01)};
  auto residual = [&](int b, const Eigen::Vector3d& p) {
    Eigen::VectorXd x = pb.x();
    x.segment<3>(3 * b) = p;
    double r[3];
    t.evaluateBlock(b, x.data(), r, nullptr);
    return Eigen::Vector3d(r[0], r[1], r[2]);
  };
  for (int b = 0; b < 5; ++b) {
    double r[3], J[9];
    t.evaluateBlock(b, pb.x().data(), r, J);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Jm(J);
    // At the update only the first row is not zero: the signed distance.
    EXPECT_NEAR(r[0], want[b], 1e-12) << "vertex " << b;
    EXPECT_NEAR(r[1], 0.0, 1e-12);
    EXPECT_NEAR(r[2], 0.0, 1e-12);
    if (b < 2) {  // inside: along the normal, one row
      EXPECT_NEAR((Jm.row(0) - Eigen::RowVector3d(0, 0, 1)).norm(), 0.0, 1e-12);
      EXPECT_EQ(Jm.bottomRows(2).norm(), 0.0);
    }
    // What the quality figures may take from the update: the position and |distance|.
    EXPECT_EQ(t.updatedAt()[b], Eigen::Vector3d(V.row(b).transpose())) << "vertex " << b;
    EXPECT_NEAR(t.distances()[b], std::abs(want[b]), 1e-12) << "vertex " << b;
  }
  // The third vertex's direction is from the foot (2, 1, 0) on the border edge x = 2 towards
  // it: (1, 0, 1)/√2. Until the next update its model is the distance to the edge's line
  // (x = 2, z = 0): sliding along it to (3, 1.5, 1) stays √2; moved to (3, 1, 0) it is 1 (the
  // distance along n' alone would be 1/√2).
  double r[3], J[9];
  t.evaluateBlock(2, pb.x().data(), r, J);
  EXPECT_NEAR(
      (Eigen::Vector3d(J[0], J[1], J[2]) - Eigen::Vector3d(1, 0, 1) / std::sqrt(2.0)).norm(), 0.0,
      1e-12);
  EXPECT_NEAR(residual(2, {3, 1.5, 1}).norm(), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(residual(2, {3, 1, 0}).norm(), 1.0, 1e-12);
  // The fourth is past the corner (2, 2, 0), where the border turns by 90 degrees: the
  // distance to the corner, √(1 + 2.25 + 1) at (3, 3.5, 1).
  EXPECT_NEAR(residual(3, {3, 3.5, 1}).norm(), std::sqrt(4.25), 1e-12);
  // The fifth is past the border edge too, but within 15 degrees of the normal there (0.1 across,
  // 1 up: 5.7 degrees): one row, so moving inwards over the square is free, as it is for the
  // distance, which becomes the height 1 there.
  t.evaluateBlock(4, pb.x().data(), r, J);
  EXPECT_EQ(Eigen::Map<const Eigen::VectorXd>(J + 3, 6).norm(), 0.0);
  EXPECT_TRUE(test::jacobianMatches(t, randomized(pb.x(), 3, 0.05), 1e-7));
}

// potentialPairs of CurveOnWebTerm on two triangles sharing an edge: all coordinate pairs
// within each triangle, none between the two vertices that share no triangle.
TEST(Terms, CurveOnWebPotentialPairs) {
  const auto L = lattice::Lattice::parallelogram(2, 2);  // triangles (0,0),(1,0),(0,1) and
  ASSERT_EQ(L.triangles().size(), 2u);                   // (1,0),(1,1),(0,1)
  terms::CurveOnWebTerm t(lattice::triangleMatrix(L), {{0.2, 0.2, 1.0}});
  std::vector<std::pair<int, int>> pairs;
  t.potentialPairs(pairs);
  std::set<std::pair<int, int>> got;
  for (const auto& [a, b] : pairs) {
    EXPECT_NE(a, b);
    got.insert(std::minmax(a, b));
  }
  const int v00 = L.vertex(0, 0), v10 = L.vertex(1, 0), v01 = L.vertex(0, 1), v11 = L.vertex(1, 1);
  std::set<std::pair<int, int>> want;
  for (const auto& tri : {std::array<int, 3>{v00, v10, v01}, std::array<int, 3>{v10, v11, v01}})
    for (int p = 0; p < 9; ++p)
      for (int q = 0; q < 9; ++q) {
        const int a = 3 * tri[p / 3] + p % 3, b = 3 * tri[q / 3] + q % 3;
        if (a != b) want.insert(std::minmax(a, b));
      }
  // 36 pairs per triangle, the 15 among the shared edge's 6 coordinates counted once.
  EXPECT_EQ(want.size(), 36u + 36u - 15u);
  EXPECT_EQ(got, want);
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) EXPECT_FALSE(got.count(std::minmax(3 * v00 + c, 3 * v11 + d)));
}
