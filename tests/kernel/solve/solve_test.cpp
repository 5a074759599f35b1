#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "kernel/lattice/lattice.h"
#include "kernel/solve/levenberg_marquardt.h"
#include "kernel/terms/fairing.h"
#include "kernel/terms/planar.h"

using namespace hexweb;

namespace {

// r = x_c - target, one block per listed variable.
class AnchorTerm : public solve::Term {
 public:
  AnchorTerm(std::vector<int> vars, std::vector<double> targets) : targets_(std::move(targets)) {
    for (int v : vars) addBlock(1, {v});
  }
  std::string name() const override { return "anchor"; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override {
    r[0] = x[cols(b)[0]] - targets_[b];
    if (J) J[0] = 1.0;
  }

 private:
  std::vector<double> targets_;
};

// Rosenbrock in residual form: r = (10(y - x²), 1 - x), minimum at (1, 1).
class RosenbrockTerm : public solve::Term {
 public:
  RosenbrockTerm() { addBlock(2, {0, 1}); }
  std::string name() const override { return "rosenbrock"; }
  void evaluateBlock(int, const double* x, double* r, double* J) const override {
    r[0] = 10.0 * (x[1] - x[0] * x[0]);
    r[1] = 1.0 - x[0];
    if (J) J[0] = -20.0 * x[0], J[1] = 10.0, J[2] = -1.0, J[3] = 0.0;
  }
};

class NanTerm : public solve::Term {
 public:
  NanTerm() { addBlock(1, {0}); }
  std::string name() const override { return "nan"; }
  void evaluateBlock(int, const double* x, double* r, double* J) const override {
    r[0] = x[0] > 0.5 ? std::sqrt(-1.0) : x[0] - 2.0;
    if (J) J[0] = 1.0;
  }
};

}  // namespace

TEST(Solve, QuadraticMatchesDenseNormalEquations) {
  const auto L = lattice::Lattice::parallelogram(1, 12);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixX3d V(12, 3);
  for (int v = 0; v < 12; ++v) V.row(v) << u(rng), u(rng), u(rng);
  solve::Problem pb(V);
  std::vector<const lattice::Polyline*> pls = {&L.polylines(1)[0]};
  pb.addTerm(std::make_unique<terms::FairingTerm>(pls, 2, "fair")).setWeight(3.0);
  std::vector<int> vars;
  std::vector<double> targets;
  for (int k = 0; k < 36; k += 5) vars.push_back(k), targets.push_back(u(rng));
  pb.addTerm(std::make_unique<AnchorTerm>(vars, targets)).setWeight(0.7);
  // Dense reference: minimize 3‖Ax‖² + 0.7‖Bx - t‖².
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(30, 36), B = Eigen::MatrixXd::Zero(8, 36);
  int row = 0;
  for (int s = 0; s + 2 < 12; ++s)
    for (int c = 0; c < 3; ++c, ++row)
      A(row, 3 * s + c) = 1, A(row, 3 * (s + 1) + c) = -2, A(row, 3 * (s + 2) + c) = 1;
  Eigen::VectorXd t(8);
  for (int k = 0; k < 8; ++k) B(k, vars[k]) = 1, t[k] = targets[k];
  const Eigen::MatrixXd H = 3 * A.transpose() * A + 0.7 * B.transpose() * B;
  Eigen::VectorXd expected = H.completeOrthogonalDecomposition().solve(0.7 * B.transpose() * t);
  solve::Options opt;
  opt.functionTolerance = 1e-15;
  const solve::Summary s = solve::solveLevenbergMarquardt(pb, opt);
  ASSERT_TRUE(s.usable()) << s.message;
  // The quadratic may have a null space (affine motions of the polyline not pinned): compare
  // energies, which are unique, and the solution where H is definite.
  const double eExpected =
      3 * (A * expected).squaredNorm() + 0.7 * (B * expected - t).squaredNorm();
  EXPECT_NEAR(s.finalEnergy, eExpected, 1e-10 * std::max(1.0, eExpected));
}

TEST(Solve, RosenbrockConverges) {
  Eigen::MatrixX3d V(1, 3);
  V << -1.2, 1.0, 0.0;
  solve::Problem pb(V);
  pb.addTerm(std::make_unique<RosenbrockTerm>());
  solve::Options opt;
  opt.functionTolerance = 0.0;
  opt.maxIterations = 500;
  const solve::Summary s = solve::solveLevenbergMarquardt(pb, opt);
  ASSERT_TRUE(s.usable()) << s.message;
  EXPECT_NEAR(pb.x()[0], 1.0, 1e-6);
  EXPECT_NEAR(pb.x()[1], 1.0, 1e-6);
  EXPECT_LT(s.finalEnergy, 1e-12);
  EXPECT_GT(s.iterations, 3);
}

TEST(Solve, NeverReturnsNaN) {
  Eigen::MatrixX3d V(1, 3);
  V << 0.0, 0.0, 0.0;
  solve::Problem pb(V);
  pb.addTerm(std::make_unique<NanTerm>());
  const solve::Summary s = solve::solveLevenbergMarquardt(pb, solve::Options{});
  EXPECT_TRUE(pb.x().allFinite());
  EXPECT_LE(pb.x()[0], 0.5);
  EXPECT_TRUE(std::isfinite(s.finalEnergy));
}

TEST(Solve, InvalidOptionsAreReported) {
  solve::Options o;
  std::string msg;
  o.maxIterations = 0;
  EXPECT_FALSE(o.isValid(&msg));
  EXPECT_NE(msg.find("max_iterations"), std::string::npos);
  o = solve::Options{};
  o.timeLimitS = -1;
  EXPECT_FALSE(o.isValid(&msg));
  EXPECT_NE(msg.find("time_limit_s"), std::string::npos);
}

TEST(Solve, PlanarizesNoisyPolylines) {
  const auto L = lattice::Lattice::parallelogram(8, 8);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.05);
  Eigen::MatrixX3d V(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v) {
    const double a = L.ij(v).i, b = L.ij(v).j;
    V.row(v) << a + 0.5 * b + n(rng), 0.87 * b + n(rng), 0.1 * a * a + n(rng);
  }
  solve::Problem pb(V);
  std::vector<const lattice::Polyline*> pls;
  for (const auto& pl : L.polylines(1)) pls.push_back(&pl);
  pb.addTerm(std::make_unique<terms::PlanarTerm>(pb, pls, terms::PlaneKind::Free, 1.0, "planar"))
      .setNormalizedWeight(1.0);
  solve::Options opt;
  opt.functionTolerance = 1e-14;
  const solve::Summary s = solve::solveLevenbergMarquardt(pb, opt);
  ASSERT_TRUE(s.usable()) << s.message;
  EXPECT_LT(s.finalEnergy, 1e-12 * s.initialEnergy + 1e-20);
  EXPECT_EQ(s.termNames.size(), 1u);
  EXPECT_GT(s.timeFactorize, 0.0);
}
