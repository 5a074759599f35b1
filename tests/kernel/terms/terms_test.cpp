#include <gtest/gtest.h>

#include <random>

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
  const auto L = lattice::Lattice::hexagon(5);
  for (int order : {2, 3}) {
    solve::Problem pb = randomProblem(L, 3);
    terms::FairingTerm t(all(L, 1), order, "fair");
    EXPECT_LT(test::maxJacobianError(t, randomized(pb.x(), 4, 0.1)), 1e-7);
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
  EXPECT_EQ(t.summands(), 3 * 8);  // every vertex of a closed loop starts a stencil
}

TEST(Terms, PlanarJacobianAllKinds) {
  const auto L = lattice::Lattice::hexagon(6);
  for (auto kind :
       {terms::PlaneKind::Free, terms::PlaneKind::Vertical, terms::PlaneKind::Horizontal}) {
    solve::Problem pb = randomProblem(L, 5);
    terms::PlanarTerm t(pb, all(L, 2), kind, 1.3, "planar");
    EXPECT_LT(test::maxJacobianError(t, randomized(pb.x(), 6, 0.2)), 1e-7);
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
  w2r.update(pb.x().data());
  EXPECT_LT(test::maxJacobianError(w2r, randomized(pb.x(), 1, 0.05)), 1e-7);
  // At the current iterate the linearized residual is the true distance.
  std::vector<double> r(1);
  for (int b = 0; b < w2r.numBlocks(); ++b) {
    w2r.evaluateBlock(b, pb.x().data(), r.data(), nullptr);
    const Eigen::Vector3d p = pb.x().segment<3>(3 * all[b]);
    EXPECT_NEAR(std::abs(r[0]), S.closest(p).distance, 1e-9);
  }

  // Reference to web: the reference's samples held to their closest web points.
  terms::CurveOnWebTerm r2w(lattice::triangleMatrix(L), S.sampleUniform(200), "proximity");
  r2w.update(pb.x().data());
  EXPECT_TRUE(r2w.dynamic());
  EXPECT_LT(test::maxJacobianError(r2w, randomized(pb.x(), 2, 0.05)), 1e-7);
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
  tangent.update(pb.x().data());
  EXPECT_LT(test::maxJacobianError(tangent, randomized(pb.x(), 3, 0.05)), 1e-7);
  terms::BoundaryClosestTerm closest(loop, true, curve.sampleUniform(120));
  closest.update(pb.x().data());
  EXPECT_LT(test::maxJacobianError(closest, randomized(pb.x(), 4, 0.05)), 1e-7);
}
