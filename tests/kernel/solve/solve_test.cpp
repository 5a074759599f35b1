#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <Eigen/Dense>
#include <random>

#include "kernel/lattice/lattice.h"
#include "kernel/solve/levenberg_marquardt.h"
#include "kernel/solve/symmetric_product.h"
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

// The second differences x_s - 2x_{s+1} + x_{s+2} of a polyline through vertices 0..n-1, per
// coordinate, as dense rows over `columns` variables (the fairing term's residuals, written
// out).
Eigen::MatrixXd secondDifferences(int n, int columns) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3 * (n - 2), columns);
  int row = 0;
  for (int s = 0; s + 2 < n; ++s)
    for (int c = 0; c < 3; ++c, ++row)
      A(row, 3 * s + c) = 1, A(row, 3 * (s + 1) + c) = -2, A(row, 3 * (s + 2) + c) = 1;
  return A;
}

// n vertices with coordinates uniform in [-1, 1].
Eigen::MatrixX3d randomVertices(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixX3d V(n, 3);
  for (int v = 0; v < n; ++v) {
    const double a = u(rng);
    const double b = u(rng);
    const double c = u(rng);
    V.row(v) << a, b, c;
  }
  return V;
}

// A polyline through n random vertices with fairing II (weight 3) and anchors (weight 0.7) on
// every `stride`-th coordinate at random targets: a linear least-squares problem. Its minimum
// energy, the oracle, comes from the dense normal equations (3AᵀA + 0.7BᵀB)x = 0.7Bᵀt.
struct AnchoredChain {
  lattice::Lattice L;
  Eigen::MatrixX3d V;
  std::vector<int> vars;
  std::vector<double> targets;
  double minEnergy = 0.0;

  // The fairing and anchor terms on pb, a problem of V.
  void addTerms(solve::Problem& pb) const {
    std::vector<const lattice::Polyline*> pls = {&L.polylines(1)[0]};
    pb.addTerm(std::make_unique<terms::FairingTerm>(pls, 2, "fair")).setWeight(3.0);
    pb.addTerm(std::make_unique<AnchorTerm>(vars, targets)).setWeight(0.7);
  }
};

AnchoredChain anchoredChain(int n, int stride, unsigned seed) {
  AnchoredChain c{lattice::Lattice::parallelogram(1, n), {}, {}, {}, 0.0};
  std::mt19937 rng(seed);
  c.V = randomVertices(n, rng);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 3 * n; k += stride) {
    c.vars.push_back(k);
    c.targets.push_back(u(rng));
  }
  const Eigen::MatrixXd A = secondDifferences(n, 3 * n);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(static_cast<int>(c.vars.size()), 3 * n);
  Eigen::VectorXd t(c.vars.size());
  for (size_t k = 0; k < c.vars.size(); ++k) B(k, c.vars[k]) = 1, t[k] = c.targets[k];
  const Eigen::MatrixXd H = 3 * A.transpose() * A + 0.7 * B.transpose() * B;
  // H may have a null space (affine motions of the polyline not pinned): the energy is unique.
  const Eigen::VectorXd x = H.completeOrthogonalDecomposition().solve(0.7 * B.transpose() * t);
  c.minEnergy = 3 * (A * x).squaredNorm() + 0.7 * (B * x - t).squaredNorm();
  return c;
}

}  // namespace

TEST(Solve, QuadraticMatchesDenseNormalEquations) {
  const AnchoredChain c = anchoredChain(12, 5, 1);
  ASSERT_EQ(c.vars.size(), 8u);
  solve::Problem pb(c.V);
  c.addTerms(pb);
  solve::Options opt;
  opt.functionTolerance = 1e-15;
  const solve::Summary s = solve::solveLevenbergMarquardt(pb, opt);
  ASSERT_TRUE(s.usable()) << s.message;
  EXPECT_NEAR(s.finalEnergy, c.minEnergy, 1e-10 * std::max(1.0, c.minEnergy));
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

namespace {
// Lattice points on the parabolic cylinder z = 0.1 a² with noise of 0.05: any polyline can be
// made planar exactly, so a solve of the planar term alone ends at energy 0.
Eigen::MatrixX3d noisySheet(const lattice::Lattice& L, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 0.05);
  Eigen::MatrixX3d V(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v) {
    const double a = L.ij(v).i, b = L.ij(v).j;
    const double e0 = n(rng);
    const double e1 = n(rng);
    const double e2 = n(rng);
    V.row(v) << a + 0.5 * b + e0, 0.87 * b + e1, 0.1 * a * a + e2;
  }
  return V;
}

// The problem of noisySheet with a planar term on family 1.
std::unique_ptr<solve::Problem> planarSheetProblem(const lattice::Lattice& L, unsigned seed) {
  auto pb = std::make_unique<solve::Problem>(noisySheet(L, seed));
  std::vector<const lattice::Polyline*> pls;
  for (const auto& pl : L.polylines(1)) pls.push_back(&pl);
  pb->addTerm(std::make_unique<terms::PlanarTerm>(*pb, pls, terms::PlaneKind::Free, 1.0, "planar"))
      .setNormalizedWeight(1.0);
  return pb;
}
}  // namespace

TEST(Solve, PlanarizesNoisyPolylines) {
  const auto L = lattice::Lattice::parallelogram(8, 8);
  auto problem = planarSheetProblem(L, 3);
  solve::Problem& pb = *problem;
  solve::Options opt;
  opt.functionTolerance = 1e-14;
  const solve::Summary s = solve::solveLevenbergMarquardt(pb, opt);
  ASSERT_TRUE(s.usable()) << s.message;
  EXPECT_LT(s.finalEnergy, 1e-12 * s.initialEnergy + 1e-20);
  EXPECT_EQ(s.termNames.size(), 1u);
  EXPECT_GT(s.timeFactorize, 0.0);
}

// The solve takes the same steps on one thread and on two: PCG's product and its sums are
// taken in a fixed order (kernel/solve/symmetric_product, the fused vector passes). A sheet of
// 28900 vertices: the vector passes split into several tasks (of 32768 entries) and the
// product into chunks and wide columns (the planes).
TEST(Solve, SameStepsOnAnyNumberOfThreads) {
  const auto L = lattice::Lattice::parallelogram(170, 170);
  Eigen::VectorXd x[2];
  int iterations[2] = {0, 0}, cg[2] = {0, 0};
  long nonZeros = 0;
  for (int k = 0; k < 2; ++k) {
    tbb::task_arena(k + 1).execute([&] {
      auto problem = planarSheetProblem(L, 11);
      solve::Options opt;
      opt.maxIterations = 6;
      const solve::Summary s = solve::solveLevenbergMarquardt(*problem, opt);
      ASSERT_TRUE(s.usable()) << s.message;
      x[k] = problem->x();
      iterations[k] = s.iterations;
      cg[k] = s.pcgIterations;
      nonZeros = s.nonZeros;
    });
  }
  ASSERT_GT(x[0].size(), 2 * 32768);
  ASSERT_GT(nonZeros, solve::SymmetricProduct::kSerialEntries);
  EXPECT_EQ(iterations[0], iterations[1]);
  EXPECT_EQ(cg[0], cg[1]);
  EXPECT_GT(cg[0], 0);
  ASSERT_EQ(x[0].size(), x[1].size());
  for (Eigen::Index i = 0; i < x[0].size(); ++i) ASSERT_EQ(x[0][i], x[1][i]) << "variable " << i;
}

// Points exactly in the plane z = 0 (fixed by anchors) and a plane variable started at the
// normal n = (sin θ, 0, cos θ), u = 0: the linearized residuals vᵀn - u (with the normal's
// unit-length residual) are met by a step that, after project()'s normalization, gives the
// normal (0, 0, ±1) whatever θ. So one Gauss-Newton step (μ negligible) lands on the plane.
TEST(Solve, OneStepOfAPlaneNormalIsExactForPlanarPoints) {
  const auto L = lattice::Lattice::parallelogram(1, 9);
  Eigen::MatrixX3d V(9, 3);
  for (int v = 0; v < 9; ++v) V.row(v) << (v % 3) - 1.0, (v / 3) - 1.0, 0.0;
  for (double theta : {0.3, 0.9, 1.3}) {
    solve::Problem pb(V);
    std::vector<const lattice::Polyline*> pls;
    for (const auto& pl : L.polylines(1)) pls.push_back(&pl);
    ASSERT_EQ(pls.size(), 1u);
    pb.addTerm(std::make_unique<terms::PlanarTerm>(pb, pls, terms::PlaneKind::Free, 1.0, "planar"))
        .setNormalizedWeight(1.0);
    std::vector<int> vars;
    std::vector<double> targets;
    for (int k = 0; k < 27; ++k) {
      vars.push_back(k);
      targets.push_back(V(k / 3, k % 3));
    }
    pb.addTerm(std::make_unique<AnchorTerm>(vars, targets)).setWeight(1e6);
    const int f = 27;  // the plane's variables follow the vertices
    pb.x()[f] = std::sin(theta), pb.x()[f + 1] = 0.0, pb.x()[f + 2] = std::cos(theta);
    pb.x()[f + 3] = 0.0;
    solve::Options opt;
    opt.maxIterations = 1;
    opt.initialLambda = 1e-14;
    opt.linearSolver = solve::Options::LinearSolver::Direct;
    const solve::Summary s = solve::solveLevenbergMarquardt(pb, opt);
    ASSERT_TRUE(s.usable()) << s.message;
    EXPECT_EQ(s.acceptedSteps, 1);
    EXPECT_NEAR(pb.x()[f], 0.0, 1e-9) << theta;
    EXPECT_NEAR(pb.x()[f + 1], 0.0, 1e-9) << theta;
    EXPECT_NEAR(std::abs(pb.x()[f + 2]), 1.0, 1e-12) << theta;
    EXPECT_NEAR(pb.x()[f + 3], 0.0, 1e-9) << theta;
  }
}

namespace {
// r = x_a - x_b for pairs (a, b): links auxiliary variables to vertex coordinates.
class LinkTerm : public solve::Term {
 public:
  explicit LinkTerm(const std::vector<std::pair<int, int>>& pairs) {
    for (const auto& [a, b] : pairs) addBlock(1, {a, b});
  }
  std::string name() const override { return "link"; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override {
    r[0] = x[cols(b)[0]] - x[cols(b)[1]];
    if (J) J[0] = 1.0, J[1] = -1.0;
  }
};
}  // namespace

// A quadratic with auxiliary blocks (two of three variables, each linked to vertex coordinates
// and anchored): every linear-solver path — PCG with the block-Jacobi preconditioner, PCG with
// the vertex-decoupled one, the direct factor — reaches the energy of the dense normal
// equations.
TEST(Solve, EveryLinearSolverMatchesDenseNormalEquations) {
  const auto L = lattice::Lattice::parallelogram(1, 12);
  std::mt19937 rng(5);
  const Eigen::MatrixX3d V = randomVertices(12, rng);
  using Choice = std::pair<solve::Options::LinearSolver, solve::Options::Preconditioner>;
  for (const Choice& choice :
       {Choice{solve::Options::LinearSolver::Pcg, solve::Options::Preconditioner::BlockJacobi},
        Choice{solve::Options::LinearSolver::Pcg, solve::Options::Preconditioner::VertexDecoupled},
        Choice{solve::Options::LinearSolver::Direct,
               solve::Options::Preconditioner::BlockJacobi}}) {
    solve::Problem pb(V);
    std::vector<const lattice::Polyline*> pls = {&L.polylines(1)[0]};
    pb.addTerm(std::make_unique<terms::FairingTerm>(pls, 2, "fair")).setWeight(3.0);
    const int a0 = pb.addVariables({0.1, 0.2});
    const int a1 = pb.addVariables({-0.3, 0.4, 0.5});
    ASSERT_EQ(pb.auxBlocks().size(), 2u);
    const std::vector<std::pair<int, int>> links = {
        {a0, 0}, {a0 + 1, 7}, {a1, 13}, {a1 + 1, 20}, {a1 + 2, 35}};
    pb.addTerm(std::make_unique<LinkTerm>(links)).setWeight(2.0);
    std::vector<int> vars = {a0, a0 + 1, a1, a1 + 1, a1 + 2, 3, 11, 28};
    std::vector<double> targets = {0.5, -0.5, 0.25, 1.0, -1.0, 0.3, -0.2, 0.6};
    pb.addTerm(std::make_unique<AnchorTerm>(vars, targets)).setWeight(0.7);
    const int n = pb.numVariables();
    ASSERT_EQ(n, 41);
    // Dense reference: 3‖Ax‖² + 2‖Cx‖² + 0.7‖Bx - t‖².
    const Eigen::MatrixXd A = secondDifferences(12, n);
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(5, n), B = Eigen::MatrixXd::Zero(8, n);
    for (int k = 0; k < 5; ++k) C(k, links[k].first) = 1, C(k, links[k].second) = -1;
    Eigen::VectorXd t(8);
    for (int k = 0; k < 8; ++k) B(k, vars[k]) = 1, t[k] = targets[k];
    const Eigen::MatrixXd H =
        3 * A.transpose() * A + 2 * C.transpose() * C + 0.7 * B.transpose() * B;
    const Eigen::VectorXd x = H.completeOrthogonalDecomposition().solve(0.7 * B.transpose() * t);
    const double eExpected =
        3 * (A * x).squaredNorm() + 2 * (C * x).squaredNorm() + 0.7 * (B * x - t).squaredNorm();
    solve::Options opt;
    opt.functionTolerance = 1e-15;
    opt.pcgTolerance = 1e-10;
    opt.linearSolver = choice.first;
    opt.pcgPreconditioner = choice.second;
    opt.exactFinish = false;  // each method alone
    const solve::Summary s = solve::solveLevenbergMarquardt(pb, opt);
    ASSERT_TRUE(s.usable()) << s.message;
    EXPECT_NEAR(s.finalEnergy, eExpected, 1e-9 * std::max(1.0, eExpected)) << s.linearSolver;
    EXPECT_EQ(s.linearSolver, choice.first == solve::Options::LinearSolver::Direct ? "direct"
                              : choice.second == solve::Options::Preconditioner::BlockJacobi
                                  ? "pcg-jacobi"
                                  : "pcg");
  }
}

// Truncated steps (pcgModelTolerance) with the block-Jacobi preconditioner: noisy polylines
// that can be planar exactly still end at energy 0, as with exact steps (truncated Newton
// converges, only less fast per iteration).
TEST(Solve, TruncatedStepsStillConverge) {
  const auto L = lattice::Lattice::parallelogram(10, 10);
  for (double eta : {0.0, 0.1, 0.5}) {
    auto problem = planarSheetProblem(L, 7);
    solve::Problem& pb = *problem;
    solve::Options opt;
    opt.functionTolerance = 1e-14;
    opt.maxIterations = 200;
    opt.linearSolver = solve::Options::LinearSolver::Pcg;
    opt.pcgPreconditioner = solve::Options::Preconditioner::BlockJacobi;
    opt.pcgModelTolerance = eta;
    opt.exactFinish = false;  // the truncated steps alone
    const solve::Summary s = solve::solveLevenbergMarquardt(pb, opt);
    ASSERT_TRUE(s.usable()) << s.message;
    EXPECT_LT(s.finalEnergy, 1e-12 * s.initialEnergy + 1e-20) << eta;
    EXPECT_EQ(s.linearSolver, "pcg-jacobi") << eta;
    EXPECT_EQ(s.exactFinishAt, 0) << eta;
  }
  solve::Options bad;
  bad.pcgModelTolerance = 1.0;
  std::string msg;
  EXPECT_FALSE(bad.isValid(&msg));
  EXPECT_NE(msg.find("pcg_model_tolerance"), std::string::npos);
}

// The exact finish (Options::exactFinish): on the anchored chain (a linear least-squares problem
// whose minimum the dense normal equations give), block-Jacobi steps truncated at η 0.5 gain less
// than the loose function tolerance 1e-2 long before the minimum. Without the exact finish that
// stop ends the solve above the minimum; with it, the stop hands over to exact steps (residual
// tolerance 1e-12), which reach the minimum; every iteration before the hand-over is reported
// inexact and none after it. A caller's FinishExactly while the steps are inexact also hands over;
// once they are exact, it stops the solve.
TEST(Solve, ExactFinishTakesOverWhenTruncatedStepsStop) {
  const AnchoredChain c = anchoredChain(60, 7, 5);
  auto options = [](bool finish) {
    solve::Options opt;
    opt.functionTolerance = 1e-2;
    opt.maxIterations = 500;
    opt.linearSolver = solve::Options::LinearSolver::Pcg;
    opt.pcgPreconditioner = solve::Options::Preconditioner::BlockJacobi;
    opt.pcgTolerance = 1e-12;
    opt.pcgModelTolerance = 0.5;
    opt.exactFinish = finish;
    return opt;
  };
  const double tol = 1e-9 * std::max(1.0, c.minEnergy);
  {
    solve::Problem pb(c.V);
    c.addTerms(pb);
    const solve::Summary s = solve::solveLevenbergMarquardt(pb, options(false));
    ASSERT_TRUE(s.usable()) << s.message;
    EXPECT_EQ(s.exactFinishAt, 0);
    EXPECT_EQ(s.linearSolver, "pcg-jacobi");
    EXPECT_GT(s.finalEnergy - c.minEnergy, 1e3 * tol)
        << "the truncated steps should stop above the minimum (" << s.message << ")";
  }
  {
    solve::Problem pb(c.V);
    c.addTerms(pb);
    solve::Options opt = options(true);
    std::vector<std::pair<int, bool>> seen;  // (iteration, inexact) of accepted steps
    opt.callback = [&](const solve::IterationInfo& it) {
      if (it.accepted) seen.emplace_back(it.iteration, it.inexact);
      return solve::Verdict::Continue;
    };
    const solve::Summary s = solve::solveLevenbergMarquardt(pb, opt);
    ASSERT_TRUE(s.usable()) << s.message;
    EXPECT_EQ(s.termination, solve::Termination::Converged);
    EXPECT_GT(s.exactFinishAt, 0);
    EXPECT_LT(s.exactFinishAt, s.iterations);
    EXPECT_EQ(s.linearSolver, "pcg");
    EXPECT_NEAR(s.finalEnergy, c.minEnergy, tol);
    ASSERT_FALSE(seen.empty());
    for (const auto& [iteration, inexact] : seen)
      EXPECT_EQ(inexact, iteration <= s.exactFinishAt) << iteration;
  }
  {
    // The caller hands over at its second accepted step, and stops at the second after that.
    solve::Problem pb(c.V);
    c.addTerms(pb);
    solve::Options opt = options(true);
    opt.functionTolerance = 0.0;
    int accepted = 0, finishedAt = -1, exactSteps = 0;
    opt.callback = [&](const solve::IterationInfo& it) {
      if (!it.accepted) return solve::Verdict::Continue;
      ++accepted;
      if (it.inexact) {
        if (accepted == 2) finishedAt = it.iteration;
        return accepted == 2 ? solve::Verdict::FinishExactly : solve::Verdict::Continue;
      }
      return ++exactSteps == 2 ? solve::Verdict::FinishExactly : solve::Verdict::Continue;
    };
    const solve::Summary s = solve::solveLevenbergMarquardt(pb, opt);
    ASSERT_TRUE(s.usable()) << s.message;
    EXPECT_EQ(s.exactFinishAt, finishedAt);
    EXPECT_EQ(exactSteps, 2);
    EXPECT_EQ(s.termination, solve::Termination::UserStopped);
    EXPECT_EQ(s.acceptedSteps, 4);
  }
}

// One Gauss-Newton step (μ negligible) on a linear least-squares problem: the energy after it is
// E0 + 2q(δ) for the quadratic model q. Conjugate gradients lower q at every iteration, and the
// truncation test (an iteration's decrease below η times the mean decrease) first holds no
// later for a larger η: so fewer PCG iterations and a higher energy for a larger η, every one
// below E0, and η = 0 (residual tolerance 1e-12) lands on the dense normal equations' minimum.
TEST(Solve, TruncatedStepsFollowTheModelTest) {
  const AnchoredChain c = anchoredChain(40, 13, 11);
  int lastIterations = 1 << 30, exactIterations = 0, strictIterations = 0;
  double lastEnergy = -1.0;
  for (double eta : {0.0, 0.01, 0.1, 0.5}) {
    solve::Problem pb(c.V);
    c.addTerms(pb);
    solve::Options opt;
    opt.maxIterations = 1;
    opt.initialLambda = 1e-14;
    opt.linearSolver = solve::Options::LinearSolver::Pcg;
    opt.pcgPreconditioner = solve::Options::Preconditioner::BlockJacobi;
    opt.pcgTolerance = 1e-12;
    opt.pcgModelTolerance = eta;
    const solve::Summary s = solve::solveLevenbergMarquardt(pb, opt);
    ASSERT_TRUE(s.usable()) << s.message;
    ASSERT_EQ(s.acceptedSteps, 1) << eta;
    EXPECT_LT(s.finalEnergy, s.initialEnergy) << eta;
    EXPECT_LE(s.pcgIterations, lastIterations) << eta;
    EXPECT_GE(s.finalEnergy, lastEnergy - 1e-12 * s.initialEnergy) << eta;
    if (eta == 0.0) {
      EXPECT_NEAR(s.finalEnergy, c.minEnergy, 1e-9 * std::max(1.0, c.minEnergy));
      exactIterations = static_cast<int>(s.pcgIterations);
    }
    if (eta == 0.5) {
      EXPECT_LT(s.pcgIterations, exactIterations / 2) << "η 0.5 truncates";
    }
    // The test compares with the mean decrease so far, which is the first decrease at the
    // first iteration (ratio 1 > η): never a one-iteration step, and η = 0.01 is stricter.
    EXPECT_GE(s.pcgIterations, 2) << eta;
    if (eta == 0.01) strictIterations = static_cast<int>(s.pcgIterations);
    if (eta == 0.5) {
      EXPECT_LT(s.pcgIterations, strictIterations) << "η 0.5 against 0.01";
    }
    EXPECT_EQ(s.linearSolver, "pcg-jacobi") << eta;
    lastIterations = s.pcgIterations;
    lastEnergy = s.finalEnergy;
  }
}
