// Congruence to a master curve (paper Sec. 3.3, remark after Example 7): the rigid fit from
// scratch (reference::fitRigidToCurve) against constructed cases, the CongruentTerm's Jacobian
// (vertex, quaternion and translation blocks, the normalization block) against central finite
// differences for a given curve and for "each other", and a solve that makes rows congruent.
#include "kernel/terms/congruent.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "kernel/lattice/lattice.h"
#include "kernel/reference/rigid_fit.h"
#include "kernel/solve/levenberg_marquardt.h"
#include "kernel/terms/fairing.h"
#include "tests/kernel/jacobian_check.h"
#include "tests/kernel/terms/shape_kept.h"

using namespace hexweb;

namespace {

// A helix of radius 3, pitch 2 per turn, sampled densely (an open master curve).
std::vector<Eigen::Vector3d> helix(int n, double turns) {
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * turns * k / (n - 1);
    p.emplace_back(3.0 * std::cos(a), 3.0 * std::sin(a), 2.0 * turns * k / (n - 1));
  }
  return p;
}

Eigen::Matrix3d someRotation() {
  return Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
}

std::vector<const lattice::Polyline*> all(const lattice::Lattice& L, int r) {
  std::vector<const lattice::Polyline*> p;
  for (const auto& pl : L.polylines(r)) p.push_back(&pl);
  return p;
}

Eigen::MatrixX3d wavyPositions(const lattice::Lattice& L, unsigned seed, double amp) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amp, amp);
  Eigen::MatrixX3d V(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v) {
    const auto p = L.ij(v);
    const double s = p.i + 0.5 * p.j, t = 0.8660254037844386 * p.j;
    V.row(v) << s + u(rng), t + u(rng), 0.05 * (s * s - 0.5 * t * t) + u(rng);
  }
  return V;
}

std::vector<double> perturbed(const Eigen::VectorXd& x, unsigned seed, double amp) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amp, amp);
  std::vector<double> y(x.data(), x.data() + x.size());
  for (double& v : y) v += u(rng);
  return y;
}

}  // namespace

TEST(RigidFit, KabschRecoversAMotion) {
  const Eigen::Matrix3d R0 = someRotation();
  const Eigen::Vector3d t0(4.0, -2.0, 7.5);
  std::vector<Eigen::Vector3d> a = helix(9, 0.7), b;
  for (const auto& p : a) b.push_back(R0 * p + t0);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  reference::kabsch(a, b, R, t);
  EXPECT_LT((R - R0).norm(), 1e-12);
  EXPECT_LT((t - t0).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

// A spiral of growing radius (no screw symmetry, unlike a helix: one congruent part only).
std::vector<Eigen::Vector3d> spiral(int n) {
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k < n; ++k) {
    const double a = 4.0 * M_PI * k / (n - 1), r = 2.0 + 0.5 * a;
    p.emplace_back(r * std::cos(a), r * std::sin(a), 0.3 * a * a);
  }
  return p;
}

// Points that are master vertices 40..140 (every 5th) moved rigidly far away: found from scratch
// with deviation 0 and the motion's inverse, whether they run along the curve or against it.
TEST(RigidFit, FindsASubArcOfTheMasterFromScratch) {
  const std::vector<Eigen::Vector3d> m = spiral(401);
  const reference::BoundaryCurve C(m, false);
  const Eigen::Matrix3d R0 = someRotation();
  const Eigen::Vector3d t0(40.0, -25.0, 12.0);
  for (int dir = 0; dir < 2; ++dir) {
    std::vector<Eigen::Vector3d> pts;
    for (int k = 40; k <= 140; k += 5) pts.push_back(R0 * m[dir ? 180 - k : k] + t0);
    const reference::RigidFit f = reference::fitRigidToCurve(pts, C);
    EXPECT_LT(f.maxDeviation, 1e-9) << dir;
    EXPECT_LT((f.R - R0.transpose()).norm(), 1e-6) << dir;
  }
}

// A zigzag (x, ±a) with y = a, −a, −a, a, ... symmetric about its middle (Σ (x − x̄) y = 0, mean
// y 0) against a long straight master: the least-squares line is y = 0, every point a from it.
TEST(RigidFit, ZigzagAgainstALineDeviatesByItsAmplitude) {
  const double a = 0.1;
  const reference::BoundaryCurve line({Eigen::Vector3d(-50, 3, 1), Eigen::Vector3d(50, 3, 1)},
                                      false);
  const double y[4] = {a, -a, -a, a};
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 4; ++k) pts.emplace_back(k, y[k], 0.0);
  const reference::RigidFit f = reference::fitRigidToCurve(pts, line);
  EXPECT_NEAR(f.maxDeviation, a, 1e-9);
  EXPECT_NEAR(f.rms, a, 1e-9);
}

// The whole term against central finite differences: rows of a wavy web against a helix
// (several of them longer than the part they find, so some vertices are past an end), at
// perturbed variables (|q| ≠ 1, so the |q|² − 1 block and the 1/|q|² of R(q) are exercised).
TEST(Congruent, JacobianMatchesFiniteDifferences) {
  const lattice::Lattice L = lattice::Lattice::parallelogram(7, 4);
  const reference::BoundaryCurve C(helix(60, 0.8), false);
  for (int r = 1; r <= 3; ++r) {
    solve::Problem problem(wavyPositions(L, 3 + r, 0.1));
    terms::CongruentTerm t(problem, all(L, r), &C, 0.7, "congruent L" + std::to_string(r));
    ASSERT_GT(t.numMotions(), 0);
    const std::vector<double> x = perturbed(problem.x(), 11 + r, 0.05);
    t.update(x.data());
    EXPECT_TRUE(test::jacobianMatches(t, x, 1e-6));
  }
}

TEST(Congruent, EachOtherJacobianMatchesFiniteDifferences) {
  const lattice::Lattice L = lattice::Lattice::parallelogram(7, 5);
  solve::Problem problem(wavyPositions(L, 5, 0.1));
  terms::CongruentTerm t(problem, all(L, 1), nullptr, 1.0, "congruent each other");
  EXPECT_EQ(t.numMotions(), 6);  // 7 polylines L1(i), the first is the master
  const std::vector<double> x = perturbed(problem.x(), 17, 0.05);
  t.update(x.data());
  EXPECT_TRUE(test::jacobianMatches(t, x, 1e-6));
  EXPECT_THROW(terms::CongruentTerm(problem, {&L.polylines(1)[0]}, nullptr, 1.0, "one"),
               std::invalid_argument);
}

// "Each other" with a master that collapses during the solve (all its vertices coincident, or
// not finite): update() keeps the last valid master shape instead of throwing.
TEST(Congruent, CollapsedMasterKeepsItsLastShape) {
  const lattice::Lattice L = lattice::Lattice::parallelogram(7, 5);
  solve::Problem problem(wavyPositions(L, 5, 0.1));
  terms::CongruentTerm t(problem, all(L, 1), nullptr, 1.0, "congruent each other");
  const double length = t.curve().length();
  ASSERT_GT(length, 0.0);
  std::vector<double> x(problem.x().data(), problem.x().data() + problem.x().size());
  for (int v : L.polylines(1)[0].vertices)
    for (int c = 0; c < 3; ++c) x[3 * v + c] = 1.0;
  EXPECT_NO_THROW(t.update(x.data()));
  EXPECT_EQ(t.collapsedUpdates(), 1);
  EXPECT_DOUBLE_EQ(t.curve().length(), length);
  x[3 * L.polylines(1)[0].vertices[1]] = std::nan("");
  EXPECT_NO_THROW(t.update(x.data()));
  EXPECT_DOUBLE_EQ(t.curve().length(), length);
  std::vector<double> r(3);
  t.evaluateBlock(0, x.data(), r.data(), nullptr);
  EXPECT_TRUE(std::isfinite(r[0]));
}

// A start whose rows are far from congruent to a circular arc of radius 6 (the master), solved
// with the term and a little fairing: every row ends within 1e-5 (relative to its size; from
// 0.2 at the start) of the master after the best rigid fit, measured from scratch.
TEST(Congruent, SolveMakesRowsCongruentToTheMaster) {
  const lattice::Lattice L = lattice::Lattice::parallelogram(8, 5);
  std::vector<Eigen::Vector3d> arc;
  for (int k = 0; k <= 720; ++k) {
    const double a = M_PI * k / 720.0;
    arc.emplace_back(6.0 * std::cos(a), 6.0 * std::sin(a), 0.0);
  }
  const reference::BoundaryCurve C(arc, false);
  const Eigen::MatrixX3d start = wavyPositions(L, 9, 0.15);
  solve::Problem problem(start);
  auto cong = std::make_unique<terms::CongruentTerm>(problem, all(L, 1), &C, 1.0, "congruent");
  cong->setNormalizedWeight(1.0);
  problem.addTerm(std::move(cong));
  std::vector<const lattice::Polyline*> fam;
  for (int r = 1; r <= 3; ++r)
    for (const auto* pl : all(L, r)) fam.push_back(pl);
  auto fair = std::make_unique<terms::FairingTerm>(fam, 3, "fair");
  fair->setNormalizedWeight(1e-9);
  problem.addTerm(std::move(fair));
  auto worst = [&](const Eigen::MatrixX3d& P) {
    double w = 0.0;
    for (const auto& pl : L.polylines(1)) {
      std::vector<Eigen::Vector3d> pts;
      for (int v : pl.vertices) pts.push_back(P.row(v).transpose());
      w = std::max(w, reference::fitRigidToCurve(pts, C).maxDeviation);
    }
    return w;
  };
  const double before = worst(problem.positions());
  ASSERT_GT(before, 0.05);
  solve::Options opt;
  opt.maxIterations = 200;
  const solve::Summary s = solve::solveLevenbergMarquardt(problem, opt);
  ASSERT_TRUE(s.usable()) << s.message;
  const Eigen::MatrixX3d P = problem.positions();
  ASSERT_TRUE(P.allFinite());
  EXPECT_LT(worst(P), 1e-5 * 8.0) << "before " << before;
  expectShapeKept(L, 1, start, P);
}
