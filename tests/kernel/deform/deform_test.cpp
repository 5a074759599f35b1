#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "kernel/deform/deformation.h"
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
  for (WeightMode mode : {WeightMode::kEuclidean, WeightMode::kParametric}) {
    Options o;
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
    std::cout << toString(mode) << ": " << S.message << ", " << S.timeS * 1e3 << " ms, target "
              << S.targetDistances[0] / size << " of bbox, far " << S.maxFarDisplacement / size
              << "\n";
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
  Options o;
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
