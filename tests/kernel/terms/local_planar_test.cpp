// The local planarity functional f̃_planar (paper Sec. 3.1, LocalPlanarTerm): the line distance
// against hand-computed cases, its regularized degenerate cases (parallel and collinear lines),
// the whole term's Jacobian against central finite differences, and a solve that flattens.
#include "kernel/terms/local_planar.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "kernel/analysis/quality.h"
#include "kernel/lattice/lattice.h"
#include "kernel/solve/levenberg_marquardt.h"
#include "kernel/terms/fairing.h"
#include "tests/kernel/jacobian_check.h"
#include "tests/kernel/terms/shape_kept.h"

using namespace hexweb;

namespace {

double delta(const Eigen::Vector3d& v0, const Eigen::Vector3d& v1, const Eigen::Vector3d& v2,
             const Eigen::Vector3d& v3, double eta, double* grad = nullptr) {
  return terms::localPlanarResidual(v0.data(), v1.data(), v2.data(), v3.data(), eta, 0.0, grad);
}

std::vector<const lattice::Polyline*> all(const lattice::Lattice& L, int r) {
  std::vector<const lattice::Polyline*> p;
  for (const auto& pl : L.polylines(r)) p.push_back(&pl);
  return p;
}

std::vector<double> curvedPositions(const lattice::Lattice& L, unsigned seed, double amp) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amp, amp);
  std::vector<double> x(3 * L.numVertices());
  for (int v = 0; v < L.numVertices(); ++v) {
    const auto p = L.ij(v);
    const double s = p.i + 0.5 * p.j, t = 0.8660254037844386 * p.j;
    x[3 * v] = s + u(rng);
    x[3 * v + 1] = t + u(rng);
    x[3 * v + 2] = 0.1 * (s * s - 0.6 * t * t) + u(rng);
  }
  return x;
}

}  // namespace

// The x axis and the line x = 0, z = 2 along y: perpendicular lines at distance 2 (common
// normal z). Without regularization δ = 2 exactly; with η it is 2 / sqrt(1 + η²) (|a| = |b| =
// 1, sin θ = 1). The sign is that of det[a, b, c]: swapping the second line's direction flips it.
TEST(LocalPlanar, PerpendicularLinesAtKnownDistance) {
  const Eigen::Vector3d v0(0, 0, 0), v1(1, 0, 0), v2(0, 1, 2), v3(0, 2, 2);
  EXPECT_NEAR(delta(v0, v1, v2, v3, 0.0), 2.0, 1e-15);
  EXPECT_NEAR(delta(v0, v1, v2, v3, 0.01), 2.0 / std::sqrt(1.0 + 1e-4), 1e-15);
  EXPECT_NEAR(delta(v0, v1, v3, v2, 0.0), -2.0, 1e-15);
}

// Line 1 the x axis (edge length 3), line 2 through (5, 7, 3) in direction (1, √3, 0) (60° to
// line 1, edge length 2): both are parallel to the plane z = const, so their distance is the
// height difference 3. With η: 3 · sin60 / sqrt(sin²60 + η²).
TEST(LocalPlanar, SkewLinesAtKnownDistance) {
  const Eigen::Vector3d v0(-1, 0, 0), v1(2, 0, 0), v2(5, 7, 3), v3(6, 7 + std::sqrt(3.0), 3);
  EXPECT_NEAR(std::abs(delta(v0, v1, v2, v3, 0.0)), 3.0, 1e-14);
  const double s = std::sqrt(3.0) / 2.0, eta = 0.05;
  EXPECT_NEAR(std::abs(delta(v0, v1, v2, v3, eta)), 3.0 * s / std::sqrt(s * s + eta * eta), 1e-14);
  // Coplanar lines (v3 in the plane of v0, v1, v2): distance 0.
  const Eigen::Vector3d w2(5, 7, 0), w3(6, 9, 0);
  EXPECT_NEAR(delta(v0, v1, w2, w3, 0.0), 0.0, 1e-15);
}

// Degenerate cases: parallel lines (distance 1, but no unique common normal) and four collinear
// points. The regularized residual is 0 there, finite with finite derivatives, and continuous:
// lines at a small angle φ ≪ η give |δ| ≈ 1 · sin φ / η, not the jump to 1.
TEST(LocalPlanar, ParallelAndCollinearLinesStaySmooth) {
  const double eta = 0.01;
  double g[12];
  const Eigen::Vector3d v0(0, 0, 0), v1(1, 0, 0), v2(0, 0, 1), v3(1, 0, 1);
  EXPECT_EQ(delta(v0, v1, v2, v3, eta, g), 0.0);
  for (double x : g) EXPECT_TRUE(std::isfinite(x));
  const Eigen::Vector3d c0(0, 0, 0), c1(1, 0, 0), c2(2, 0, 0), c3(3, 0, 0);
  EXPECT_EQ(delta(c0, c1, c2, c3, eta, g), 0.0);
  for (double x : g) EXPECT_TRUE(std::isfinite(x));
  // Tilt line 2 by φ about the z axis through (0, 0, 1): distance 1 for every φ > 0 (the
  // unregularized δ jumps from 0 to 1), δ_η = sin φ / sqrt(sin²φ + η²).
  for (double phi : {1e-6, 1e-4, 1e-3, 0.1}) {
    const Eigen::Vector3d t3(std::cos(phi), std::sin(phi), 1);
    const double expect = std::sin(phi) / std::sqrt(std::sin(phi) * std::sin(phi) + eta * eta);
    EXPECT_NEAR(std::abs(delta(v0, v1, v2, t3, eta)), expect, 1e-12) << phi;
    EXPECT_NEAR(std::abs(delta(v0, v1, v2, t3, 0.0)), 1.0, 1e-9) << phi;
  }
}

// The whole term (open polylines of three families, closed rings of a cylinder) against central
// finite differences, including a nearly straight run and exactly parallel edges.
TEST(LocalPlanar, JacobianMatchesFiniteDifferences) {
  const lattice::Lattice L = lattice::Lattice::parallelogram(6, 5);
  for (int r = 1; r <= 3; ++r) {
    terms::LocalPlanarTerm t(all(L, r), 1.0, "local planar L" + std::to_string(r));
    ASSERT_GT(t.numBlocks(), 0);
    EXPECT_TRUE(test::jacobianMatches(t, curvedPositions(L, 7 + r, 0.2), 1e-6));
    // Without noise: the smooth height field (curved rows; exactly collinear and parallel
    // quadruples are checked directly in ResidualGradientMatchesFiniteDifferences).
    EXPECT_TRUE(test::jacobianMatches(t, curvedPositions(L, 1, 0.0), 1e-6));
  }
  const lattice::Lattice C = lattice::Lattice::cylinder(8, 4);
  std::vector<double> x(3 * C.numVertices());
  for (int v = 0; v < C.numVertices(); ++v) {
    const auto p = C.ij(v);
    const double a = 2.0 * M_PI * (p.j + 0.5 * p.i) / 8.0;
    x[3 * v] = 3.0 * std::cos(a) + 0.1 * std::sin(3.0 * a);
    x[3 * v + 1] = 3.0 * std::sin(a);
    x[3 * v + 2] = p.i + 0.3 * std::cos(2.0 * a);
  }
  terms::LocalPlanarTerm ring(all(C, 1), 1.0, "local planar rings");
  // Closed polylines wrap around: 8 quadruples per ring of 8.
  EXPECT_EQ(ring.numBlocks(), 8 * 4);
  EXPECT_TRUE(test::jacobianMatches(ring, x, 1e-6));
}

// localPlanarResidual's gradient against central finite differences on exactly collinear,
// exactly parallel and slightly tilted quadruples (with the term's ε for edge length 1), and
// coincident vertices: δ = 0 with a zero (not huge) gradient.
TEST(LocalPlanar, ResidualGradientMatchesFiniteDifferences) {
  const double eta = terms::LocalPlanarTerm::kDefaultEta, eps = 1e-18;
  auto check = [&](std::array<double, 12> p, const char* what) {
    double g[12];
    terms::localPlanarResidual(p.data(), p.data() + 3, p.data() + 6, p.data() + 9, eta, eps, g);
    const double h = 1e-6;
    for (int i = 0; i < 12; ++i) {
      auto q = p;
      q[i] = p[i] + h;
      const double up = terms::localPlanarResidual(q.data(), q.data() + 3, q.data() + 6,
                                                   q.data() + 9, eta, eps, nullptr);
      q[i] = p[i] - h;
      const double dn = terms::localPlanarResidual(q.data(), q.data() + 3, q.data() + 6,
                                                   q.data() + 9, eta, eps, nullptr);
      EXPECT_NEAR(g[i], (up - dn) / (2.0 * h), 1e-6) << what << " coordinate " << i;
    }
  };
  check({0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0}, "collinear");
  check({0, 0, 0, 1, 0, 0, 0, 1, 0.5, 1, 1, 0.5}, "parallel");
  check({0, 0, 0, 1, 0, 0, 0, 1, 0.5, 1, 1.001, 0.502}, "slightly tilted");
  check({0, 0, 0, 1, 0.3, 0.1, 2, 0.5, 0.4, 3.1, 0.2, 0.9}, "skew");
  // Coincident vertices: v0 = v1.
  double g[12];
  const std::array<double, 12> c = {1, 2, 3, 1, 2, 3, 0, 1, 0.5, 1, 1, 0.5};
  EXPECT_EQ(
      terms::localPlanarResidual(c.data(), c.data() + 3, c.data() + 6, c.data() + 9, eta, eps, g),
      0.0);
  for (double v : g) EXPECT_EQ(v, 0.0);
}

// Polylines of fewer than four vertices have no quadruple; an open one of n has n − 3.
TEST(LocalPlanar, CountsQuadruples) {
  const lattice::Lattice L = lattice::Lattice::parallelogram(3, 7);  // i < 3, j < 7
  terms::LocalPlanarTerm t(all(L, 1), 1.0, "L1");  // 3 polylines L1(i) of 7 vertices
  EXPECT_EQ(t.numBlocks(), 3 * 4);
  terms::LocalPlanarTerm u(all(L, 2), 1.0, "L2");  // 7 polylines L2(j) of 3 vertices
  EXPECT_EQ(u.numBlocks(), 0);
  EXPECT_THROW(terms::LocalPlanarTerm(all(L, 1), 0.0, "x"), std::invalid_argument);
}

// Minimizing f̃_planar (with a little fairing against collapse) makes the rows of a wavy web
// planar: the PCA planarity of every row drops by 8 orders of magnitude, and nothing is NaN.
TEST(LocalPlanar, SolveMakesRowsPlanar) {
  const lattice::Lattice L = lattice::Lattice::parallelogram(12, 8);
  std::vector<double> x0 = curvedPositions(L, 3, 0.0);
  for (int v = 0; v < L.numVertices(); ++v) {
    const auto p = L.ij(v);
    // Sideways along L1(i) (j varies): out of the vertical plane its height field lies in.
    x0[3 * v] += 0.3 * std::sin(1.3 * p.j) * std::cos(0.9 * p.i);
  }
  Eigen::MatrixX3d V(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v) V.row(v) << x0[3 * v], x0[3 * v + 1], x0[3 * v + 2];
  auto planarity = [&](const Eigen::MatrixX3d& P) {
    double worst = 0.0;
    for (const auto& pl : L.polylines(1)) {
      std::vector<Eigen::Vector3d> pts;
      for (int v : pl.vertices) pts.push_back(P.row(v).transpose());
      worst = std::max(worst, analysis::planarityOf(pts));
    }
    return worst;
  };
  const double before = planarity(V);
  ASSERT_GT(before, 0.05);
  solve::Problem problem(V);
  auto lp = std::make_unique<terms::LocalPlanarTerm>(all(L, 1), 1.0, "local planar L1");
  lp->setNormalizedWeight(1.0);
  problem.addTerm(std::move(lp));
  std::vector<const lattice::Polyline*> fam;
  for (int r = 1; r <= 3; ++r)
    for (const auto* pl : all(L, r)) fam.push_back(pl);
  auto fair = std::make_unique<terms::FairingTerm>(fam, 3, "fair");
  fair->setNormalizedWeight(1e-6);
  problem.addTerm(std::move(fair));
  // The local functional propagates planarity along a polyline only through overlapping
  // quadruples: a long-wavelength deviation costs little, so convergence is slow (measured:
  // 1e-13 after ~370 iterations, 3e-2 of the start after 100 at the default tolerance).
  solve::Options opt;
  opt.maxIterations = 1000;
  opt.functionTolerance = 1e-15;
  const solve::Summary s = solve::solveLevenbergMarquardt(problem, opt);
  ASSERT_TRUE(s.usable()) << s.message;
  const Eigen::MatrixX3d P = problem.positions();
  ASSERT_TRUE(P.allFinite());
  EXPECT_LT(planarity(P), 1e-8 * before) << before;
  expectShapeKept(L, 1, V, P);
}
