#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "kernel/deform/deformation.h"
#include "kernel/deform/dual_qp.h"
#include "kernel/planar/plane_web.h"
#include "test_curves.h"

namespace hexweb::deform {
namespace {

using planar::PlanarWebSurface;

// Bounding-box diagonal of a 30×30 sample of the web.
double webSize(const PlanarWebSurface& W, const planar::ParameterDomain& D) {
  const auto sample =
      planar::sampleWeb(planar::PlaneWeb::fromSurface(W), D, (D.u[1] - D.u[0]) / 29.0);
  return planar::bboxDiagonal(sample.V);
}

Target dragNormal(const PlanarWebSurface& W, double u, double v, double amount) {
  const planar::SurfacePoint S = W.evaluate(u, v);
  Target t;
  t.uv = {u, v};
  t.point = S.x + amount * S.xu.cross(S.xv).normalized();
  return t;
}

TEST(Deformation, EnergyGradientMatchesCentralDifferences) {
  const PlanarWebSurface W = planar::testing::fig5Web();
  const auto D = W.fullDomain();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-0.02, 0.02);
  for (int order : {2, 3})
    for (WeightMode mode : {WeightMode::kParametric, WeightMode::kEuclidean}) {
      Options o;
      o.fairingOrder = order;
      o.weightMode = mode;
      o.fairingSamples = {12, 12};
      o.auxiliary = {5, 5};
      o.fairingWeight = 0.7;
      const Deformation def(W, D, {dragNormal(W, 0.4, 0.4, 0.2)}, o);
      Eigen::VectorXd x = W.poleVector();
      for (int k = 0; k < x.size(); ++k) x[k] += U(rng);
      Eigen::VectorXd g;
      def.energy(x, &g);
      const double h = 1e-6;
      for (int k = 0; k < x.size(); ++k) {
        Eigen::VectorXd xp = x, xm = x;
        xp[k] += h;
        xm[k] -= h;
        const double fd = (def.energy(xp, nullptr) - def.energy(xm, nullptr)) / (2 * h);
        EXPECT_NEAR(fd, g[k], 1e-6 * (1 + std::abs(g[k]))) << "order " << order << " var " << k;
      }
      Eigen::MatrixXd J;
      const Eigen::VectorXd c = def.constraintValues(x, &J);
      for (int k = 0; k < x.size(); ++k) {
        Eigen::VectorXd xp = x, xm = x;
        xp[k] += h;
        xm[k] -= h;
        const Eigen::VectorXd fd =
            (def.constraintValues(xp, nullptr) - def.constraintValues(xm, nullptr)) / (2 * h);
        EXPECT_LT((fd - J.col(k)).norm(), 1e-7);
      }
      EXPECT_EQ(c.size(), def.constraints().size());
    }
}

// With every residual zero (targets at the current points, no fairing) the Hessian of eq. 12
// is its Gauss-Newton Hessian: compare with central differences of the analytic gradient.
TEST(Deformation, GaussNewtonHessianMatchesCentralDifferences) {
  const PlanarWebSurface W = planar::testing::fig5Web();
  Options o;
  o.fairingWeight = 0.0;
  o.auxiliary = {6, 6};
  Target t;
  t.uv = {0.3, 0.4};
  t.point = W.point(0.3, 0.4);
  const Deformation def(W, W.fullDomain(), {t}, o);
  const Eigen::VectorXd x = W.poleVector();
  const Eigen::MatrixXd H = def.gaussNewtonHessian(x);
  const double h = 1e-6;
  double worst = 0.0;
  for (int k = 0; k < x.size(); ++k) {
    Eigen::VectorXd xp = x, xm = x, gp, gm;
    xp[k] += h;
    xm[k] -= h;
    def.energy(xp, &gp);
    def.energy(xm, &gm);
    worst = std::max(worst, ((gp - gm) / (2 * h) - H.col(k)).norm() / (1 + H.col(k).norm()));
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
}

// Σ u_i ∇²c_i (the Cor. 4 curvature in the SQP's Lagrangian Hessian) against central
// differences of the analytic constraint Jacobian: d/dx (Jᵀu).
TEST(Deformation, ConstraintCurvatureMatchesCentralDifferences) {
  const PlanarWebSurface W = planar::testing::fig5Web();
  Options o;
  o.fairingSamples = {8, 8};
  const Deformation def(W, W.fullDomain(), {dragNormal(W, 0.4, 0.4, 0.1)}, o);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-0.05, 0.05), P(0.0, 1.0);
  Eigen::VectorXd x = W.poleVector();
  for (int k = 0; k < x.size(); ++k) x[k] += U(rng);
  Eigen::VectorXd u(def.constraints().size());
  for (int i = 0; i < u.size(); ++i) u[i] = P(rng) < 0.3 ? P(rng) : 0.0;
  const Eigen::MatrixXd C = def.constraintCurvature(x, u);
  EXPECT_LT((C - C.transpose()).norm(), 1e-14 * (1 + C.norm()));
  EXPECT_GT(C.norm(), 0.0);
  const double h = 1e-6;
  for (int k = 0; k < x.size(); ++k) {
    Eigen::VectorXd xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    Eigen::MatrixXd Jp, Jm;
    def.constraintValues(xp, &Jp);
    def.constraintValues(xm, &Jm);
    const Eigen::VectorXd fd = (Jp.transpose() * u - Jm.transpose() * u) / (2 * h);
    EXPECT_LT((fd - C.col(k)).norm(), 1e-7 * (1 + C.col(k).norm())) << "var " << k;
  }
}

TEST(Deformation, WeightsFollowOmegaOfDelta) {
  const PlanarWebSurface W = planar::testing::fig5Web();
  Options o;
  o.alpha = 0.6;
  o.beta = 0.05;
  for (WeightMode mode : {WeightMode::kParametric, WeightMode::kEuclidean}) {
    o.weightMode = mode;
    const Deformation def(W, W.fullDomain(), {dragNormal(W, 0.5, 0.5, 0.1)}, o);
    const auto& w = def.weights();
    ASSERT_EQ(w.size(), def.allTargets().size());
    EXPECT_EQ(w[0], 1.0);
    double lo = 1e9, hi = 0;
    for (size_t i = 1; i < w.size(); ++i) lo = std::min(lo, w[i]), hi = std::max(hi, w[i]);
    EXPECT_NEAR(lo, o.beta * o.beta, 1e-15);
    EXPECT_NEAR(hi, o.alpha * o.alpha, 1e-15);
    // Auxiliary points: the 7×7 grid (u, v) = (a/6, b/6) of the domain box [0, 1]², kept where
    // w = 1.5 − u − v lies in [0, 1], i.e. 3 <= a + b <= 9. Left out: a + b <= 2 (1 + 2 + 3
    // nodes) and a + b >= 10 (3 + 2 + 1 nodes), so 49 − 12 = 37 after the one dragged target.
    ASSERT_EQ(def.allTargets().size(), 1u + 37u);
    for (size_t i = 1; i < def.allTargets().size(); ++i) {
      const auto& uv = def.allTargets()[i].uv;
      const double a = 6 * uv[0], b = 6 * uv[1];
      EXPECT_NEAR(a, std::round(a), 1e-12);
      EXPECT_NEAR(b, std::round(b), 1e-12);
      EXPECT_GE(std::round(a) + std::round(b), 3.0);
      EXPECT_LE(std::round(a) + std::round(b), 9.0);
    }
  }
}

// Issue 4, item 3: the dragged point reaches its target (1% of the bbox), every Cor. 4
// constraint holds at the result, and far points stay close, for both weightings.
TEST(Deformation, MovesDraggedPointKeepsCor4AndFarPoints) {
  const PlanarWebSurface W = planar::testing::fig5Web();  // 15 control points
  const auto D = W.fullDomain();
  const double size = webSize(W, D);
  for (Algorithm algorithm : {Algorithm::kGaussNewton, Algorithm::kSlsqp})
    for (WeightMode mode : {WeightMode::kEuclidean, WeightMode::kParametric}) {
      Options o;
      o.algorithm = algorithm;
      o.weightMode = mode;
      o.alpha = 0.5;
      o.beta = 0.0;
      o.fairingSamples = {49, 49};
      o.fairingWeight = 1e-2;
      const Target t = dragNormal(W, 0.5, 0.5, 0.08 * size);
      const Deformation def(W, D, {t}, o);
      Summary S;
      const PlanarWebSurface out = def.solve(&S);
      EXPECT_TRUE(S.success) << S.message;
      std::cout << toString(algorithm) << ", " << toString(mode) << ": " << S.message << ", "
                << S.timeS * 1e3 << " ms, target " << S.targetDistances[0] / size
                << " of bbox, far " << S.maxFarDisplacement / size << "\n";
      ASSERT_EQ(S.targetDistances.size(), 1u);
      EXPECT_LT(S.targetDistances[0], 0.01 * size) << toString(mode) << ": " << S.message;
      EXPECT_LT((out.point(0.5, 0.5) - t.point).norm(), 0.01 * size);
      const planar::Cor4Report R = def.constraints().report(out.poleVector());
      EXPECT_TRUE(R.satisfied);
      EXPECT_GE(R.minSignedDet, def.epsilon() * (1 - 1e-6));
      EXPECT_TRUE(S.constraintsSatisfied);
      EXPECT_LT(S.maxFarDisplacement, 0.5 * 0.08 * size) << toString(mode);
      const auto sample = planar::sampleDenominator(out, D, 41);
      EXPECT_FALSE(sample.signChange);
      EXPECT_LT(S.finalEnergy, S.initialEnergy);
    }
}

TEST(Deformation, ConstraintsBindWhenTheTargetWouldCreatePointsAtInfinity) {
  const PlanarWebSurface W = planar::testing::fig5Web();
  const auto D = W.fullDomain();
  const double size = webSize(W, D);
  for (Algorithm algorithm : {Algorithm::kGaussNewton, Algorithm::kSlsqp}) {
    Options o;
    o.algorithm = algorithm;
    o.fairingSamples = {20, 20};
    // A huge drag: the Cor. 4 margin must still hold at the result.
    const Deformation def(W, D, {dragNormal(W, 0.5, 0.5, 3.0 * size)}, o);
    Summary S;
    const PlanarWebSurface out = def.solve(&S);
    const planar::Cor4Report R = def.constraints().report(out.poleVector());
    EXPECT_TRUE(R.satisfied);
    EXPECT_GE(R.minSignedDet, def.epsilon() * (1 - 1e-6)) << S.message;
    EXPECT_TRUE(S.constraintsSatisfied);
    // The target is out of reach: the constraints, not the target, decide the result.
    EXPECT_GT(S.targetDistances[0], 0.01 * size);
    std::cout << "huge drag: " << S.message << ", distance " << S.targetDistances[0] / size
              << " of bbox, min sign*det " << R.minSignedDet << " eps " << def.epsilon() << "\n";
  }
}

// The Cor. 4 triples of fig5Web, counted from its curves rather than by Cor4Constraints: each
// curve is cubic with knots {0, 0.5, 1} (multiplicities 4, 1, 4) and 5 poles, so 4 pole
// differences whose quadratic B-splines have supports [0, .5], [0, 1], [0, 1], [.5, 1]; every
// box of three supports meets the plane u + v + w = 1.5 of the domain, so all 4³ = 64 count.
constexpr int kFig5Triples = 64;

// Triples whose initial sign·det(Δp_j¹, Δp_k², Δp_l³), computed here from the poles, is at most
// `factor` times the smallest: those screening passes to SLSQP in the first round.
int tightestTriples(const PlanarWebSurface& W, double factor) {
  std::vector<double> d;
  for (int j = 0; j + 1 < W.curve(0).numPoles(); ++j)
    for (int k = 0; k + 1 < W.curve(1).numPoles(); ++k)
      for (int l = 0; l + 1 < W.curve(2).numPoles(); ++l) {
        Eigen::Matrix3d M;
        M << W.curve(0).difference(j), W.curve(1).difference(k), W.curve(2).difference(l);
        d.push_back(M.determinant());
      }
  EXPECT_EQ(static_cast<int>(d.size()), kFig5Triples);
  const double sign = d[0] > 0 ? 1.0 : -1.0;  // Cor. 4 holds: one sign throughout
  double lo = sign * d[0];
  for (double x : d) lo = std::min(lo, sign * x);
  return static_cast<int>(
      std::count_if(d.begin(), d.end(), [&](double x) { return sign * x <= factor * lo; }));
}

// Screening to the tightest triples only: left-out triples the result violates are added and
// the solve repeated, so every triple holds at the result. Screening must actually leave
// triples out: a small drag is solved with exactly the tightest triples in one round, and the
// huge drag needs more rounds with more triples, but still fewer than all 64.
TEST(Deformation, ScreenedConstraintsStillHoldEverywhere) {
  const PlanarWebSurface W = planar::testing::fig5Web();
  const auto D = W.fullDomain();
  const double size = webSize(W, D);
  Options o;
  o.algorithm = Algorithm::kSlsqp;  // screening is SLSQP's
  o.screening = 1.0;
  o.fairingSamples = {20, 20};
  const int tightest = tightestTriples(W, o.screening);
  ASSERT_GE(tightest, 1);
  ASSERT_LT(tightest, kFig5Triples);
  {
    const Deformation def(W, D, {dragNormal(W, 0.5, 0.5, 0.02 * size)}, o);
    EXPECT_EQ(def.constraints().size(), kFig5Triples);
    Summary S;
    const PlanarWebSurface out = def.solve(&S);
    EXPECT_TRUE(def.constraints().report(out.poleVector()).satisfied);
    EXPECT_TRUE(S.constraintsSatisfied);
    EXPECT_EQ(S.numConstraints, kFig5Triples);
    EXPECT_EQ(S.rounds, 1) << S.message;
    EXPECT_EQ(S.activeConstraints, tightest) << S.message;
  }
  const Deformation def(W, D, {dragNormal(W, 0.5, 0.5, 3.0 * size)}, o);
  Summary S;
  const PlanarWebSurface out = def.solve(&S);
  const planar::Cor4Report R = def.constraints().report(out.poleVector());
  EXPECT_TRUE(R.satisfied);
  EXPECT_GE(R.minSignedDet, def.epsilon() * (1 - 1e-6)) << S.message;
  EXPECT_TRUE(S.constraintsSatisfied);
  EXPECT_EQ(S.numConstraints, kFig5Triples);
  EXPECT_GT(S.rounds, 1) << S.message;
  EXPECT_GT(S.activeConstraints, tightest) << "left-out triples were added";
  EXPECT_LT(S.activeConstraints, kFig5Triples) << "screening left triples out";
  std::cout << "screened: " << S.rounds << " rounds, " << S.activeConstraints << " of "
            << S.numConstraints << " triples passed to SLSQP (" << tightest
            << " in the first round), " << S.message << "\n";
}

// The dual active-set QP against the KKT conditions of random problems (some with d = 0
// infeasible, some with many active constraints).
TEST(DualQp, SolutionsSatisfyKkt) {
  std::mt19937 rng(11);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 3 + trial % 9, m = 2 + (trial * 7) % 25;
    Eigen::MatrixXd B(n, n), A(m, n);
    Eigen::VectorXd g(n), b(m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) B(i, j) = N(rng);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = N(rng);
    for (int i = 0; i < n; ++i) g[i] = 3.0 * N(rng);
    // A feasible point z: b = A z + slack (slack >= 0), so the QP is feasible.
    Eigen::VectorXd z(n);
    for (int i = 0; i < n; ++i) z[i] = N(rng);
    for (int i = 0; i < m; ++i) b[i] = A.row(i).dot(z) + std::abs(N(rng)) * (trial % 2);
    const Eigen::MatrixXd H = B * B.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const QpResult r = solveDualQp(H, g, A, b, 1e-12);
    ASSERT_TRUE(r.ok) << r.message << " trial " << trial;
    const Eigen::VectorXd stationarity = H * r.d + g + A.transpose() * r.u;
    EXPECT_LT(stationarity.norm(), 1e-8 * (1 + g.norm())) << "trial " << trial;
    for (int i = 0; i < m; ++i) {
      const double slack = b[i] - A.row(i).dot(r.d);
      EXPECT_GE(slack, -1e-9 * (1 + A.row(i).norm())) << "primal feasibility, trial " << trial;
      EXPECT_GE(r.u[i], 0.0) << "dual feasibility, trial " << trial;
      EXPECT_LT(std::abs(r.u[i] * slack), 1e-8) << "complementarity, trial " << trial;
    }
  }
  // Infeasible: d_0 <= -1 and d_0 >= 1.
  Eigen::MatrixXd A(2, 2);
  A << 1, 0, -1, 0;
  const QpResult r = solveDualQp(Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Zero(2), A,
                                 Eigen::Vector2d(-1.0, -1.0), 1e-12);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("infeasible"), std::string::npos) << r.message;
}

// The model Hessian with stride 1 is the Gauss-Newton Hessian; with a coarser stride its fairing
// part approximates the fine one (the targets' part is exact in both).
TEST(Deformation, ModelHessianIsGaussNewtonOnASubLattice) {
  const PlanarWebSurface W = planar::testing::fig5Web();
  const auto D = W.fullDomain();
  const Target t = dragNormal(W, 0.5, 0.5, 0.1);
  Options o;
  o.fairingSamples = {25, 25};
  o.hessianStride = 1;
  const Eigen::VectorXd x = W.poleVector();
  const Deformation exact(W, D, {t}, o);
  EXPECT_LT((exact.modelHessian(x) - exact.gaussNewtonHessian(x)).norm(),
            1e-12 * exact.gaussNewtonHessian(x).norm());
  // The fairing part alone (no auxiliary targets, a dragged target of tiny weight is exact).
  o.auxiliary = {0, 0};
  o.fairingWeight = 1.0;
  o.hessianStride = 1;
  const Deformation fine(W, D, {t}, o);
  const Eigen::MatrixXd Hf = fine.gaussNewtonHessian(x);
  for (int stride : {2, 3}) {
    o.hessianStride = stride;
    const Deformation coarse(W, D, {t}, o);
    const Eigen::MatrixXd Hc = coarse.modelHessian(x);
    EXPECT_LT((Hc - Hf).norm(), 0.5 * Hf.norm()) << "stride " << stride;
    EXPECT_GT((Hc - Hf).norm(), 0.0) << "stride " << stride << " must use fewer samples";
    EXPECT_LT((coarse.gaussNewtonHessian(x) - Hf).norm(), 1e-12 * Hf.norm());
  }
  o.hessianStride = 0;
  std::string why;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("hessianStride"), std::string::npos);
  o.hessianStride = 3;
  o.hessianRefresh = 0;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("hessianRefresh"), std::string::npos);
  o.hessianRefresh = 10;
  o.nullSpaceTolerance = -1;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("nullSpaceTolerance"), std::string::npos);
}

// The drag loop: moving the dragged point a little and solving from the previous result is a
// warm start that ends at least as low as a cold solve from the initial web, in fewer
// evaluations; a start without the Cor. 4 margin is not used.
TEST(Deformation, WarmStartFromThePreviousDragEndsAtLeastAsLow) {
  const PlanarWebSurface W = planar::testing::fig5Web();
  const auto D = W.fullDomain();
  const double size = webSize(W, D);
  Options o;
  o.fairingWeight = 1e-2;
  Deformation def(W, D, {dragNormal(W, 0.5, 0.5, 0.06 * size)}, o);
  Summary first;
  const PlanarWebSurface previous = def.solve(&first);
  ASSERT_TRUE(first.success) << first.message;
  EXPECT_FALSE(first.warmStart);
  def.setDraggedPoints({dragNormal(W, 0.5, 0.5, 0.08 * size).point});
  Summary warm, cold;
  const PlanarWebSurface a = def.solve(&warm, &previous);
  const PlanarWebSurface b = def.solve(&cold);
  EXPECT_TRUE(warm.warmStart);
  EXPECT_TRUE(warm.success) << warm.message;
  EXPECT_TRUE(cold.success) << cold.message;
  EXPECT_LT(warm.evaluations, cold.evaluations);
  // Eq. 12 has shallow valleys (pole directions the energy hardly sees), so the two solves may
  // end at different points of one; the warm one must be at least as good.
  EXPECT_LE(warm.finalEnergy, cold.finalEnergy * (1 + 1e-4));
  EXPECT_LE(warm.targetDistances[0], cold.targetDistances[0] + 1e-3 * size);
  EXPECT_TRUE(def.constraints().report(a.poleVector()).satisfied);
  EXPECT_TRUE(def.constraints().report(b.poleVector()).satisfied);
  // The moved target is the one the summary measures.
  EXPECT_NEAR((a.point(0.5, 0.5) - dragNormal(W, 0.5, 0.5, 0.08 * size).point).norm(),
              warm.targetDistances[0], 1e-12);
  std::cout << "warm: " << warm.message << "; cold: " << cold.message << "\n";
  // A start without the Cor. 4 margin ε (0.1 of the initial smallest sign·det) is ignored:
  // curve 1's poles shrunk to 5% about their centroid scale every determinant by 0.05.
  Eigen::VectorXd shrunk = W.poleVector();
  const int first1 = W.poleOffsets()[0], count1 = W.curve(0).numPoles();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i = 0; i < count1; ++i) centroid += shrunk.segment<3>(3 * (first1 + i)) / count1;
  for (int i = 0; i < count1; ++i)
    shrunk.segment<3>(3 * (first1 + i)) =
        centroid + 0.05 * (shrunk.segment<3>(3 * (first1 + i)) - centroid);
  const PlanarWebSurface tight = W.withPoleVector(shrunk);
  ASSERT_TRUE(def.constraints().report(shrunk).satisfied);
  ASSERT_LT(def.constraints().report(shrunk).minSignedDet, def.epsilon());
  Summary S;
  def.solve(&S, &tight);
  EXPECT_FALSE(S.warmStart);
  EXPECT_TRUE(S.success) << S.message;
  EXPECT_THROW(def.setDraggedPoints({}), std::invalid_argument);
  EXPECT_THROW(def.setDraggedPoints({Eigen::Vector3d(0, std::nan(""), 0)}), std::invalid_argument);
}

TEST(Deformation, BadInputIsRejected) {
  const PlanarWebSurface W = planar::testing::fig5Web();
  const auto D = W.fullDomain();
  Target t;
  t.uv = {0.9, 0.9};  // w = 1.5 − 1.8 < 0: outside the domain
  try {
    Deformation(W, D, {t}, Options{});
    ADD_FAILURE() << "target outside the domain accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("target 0: (u, v) = (0.9, 0.9) lies outside the domain"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(Deformation(W, D, {}, Options{}), std::invalid_argument);
  Options o;
  o.beta = 0.9;
  o.alpha = 0.5;
  std::string why;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("beta"), std::string::npos);
  EXPECT_THROW(Deformation(W, D, {dragNormal(W, 0.5, 0.5, 0.1)}, o), std::invalid_argument);
  // An initial web violating Cor. 4 is no feasible start.
  auto bsp = [](std::vector<Eigen::Vector3d> P) {
    return planar::NormalPlaneFamily::bspline(3, P, {0.0, 0.5, 1.0}, {4, 1, 4});
  };
  const PlanarWebSurface bad(
      {W.curve(0), W.curve(1),
       bsp({{0.2, 0.1, 0}, {0.3, -0.1, 0.5}, {0.0, 0.2, 1.0}, {-0.2, 0.1, 0.9}, {0.1, 0.0, 2.0}})},
      1.5);
  try {
    Deformation(bad, bad.fullDomain(), {dragNormal(W, 0.5, 0.5, 0.1)}, Options{});
    ADD_FAILURE() << "Cor. 4 violation accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("violates Cor. 4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hexweb::deform
