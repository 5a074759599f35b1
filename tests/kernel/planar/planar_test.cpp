#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "kernel/planar/cor4_constraints.h"
#include "kernel/planar/planar_web_surface.h"
#include "kernel/planar/plane_web.h"
#include "kernel/planar/triviality.h"
#include "test_curves.h"

namespace hexweb::planar {
namespace {

using testing::fig5Web;
using testing::randomCurve;

TEST(NormalPlaneFamily, BasisAndDifferencesReproduceOcct) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const NormalPlaneFamily C =
        randomCurve(rng, Eigen::Vector3d(1, 0.3, 0.1), 5 + trial % 4, 0.3, trial % 5 == 0);
    std::vector<double> flat;
    for (const auto& p : C.poles()) flat.insert(flat.end(), {p.x(), p.y(), p.z()});
    for (double t : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      const CurvePoint occ = C.evaluate(t);
      const CurvePoint mine = NormalPlaneFamily::evaluate(C.basis(t), flat.data());
      EXPECT_LT((occ.c - mine.c).norm(), 1e-12);
      EXPECT_LT((occ.dc - mine.dc).norm(), 1e-11);
      // Eq. 5 and 6: ċ = Σ B̃_j σ_j Δp_j, B̃_j >= 0, Σ B̃_j = 1.
      const Eigen::VectorXd B = C.differenceBasis(t);
      EXPECT_NEAR(B.sum(), 1.0, 1e-12);
      EXPECT_GE(B.minCoeff(), -1e-15);
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      for (int j = 0; j < C.numDifferences(); ++j) {
        d += B[j] * C.sigma(j) * C.difference(j);
        const auto s = C.differenceSupport(j);
        if (t < s[0] || t > s[1]) {
          EXPECT_EQ(B[j], 0.0);
        }
      }
      EXPECT_LT((d - occ.dc).norm(), 1e-11 * (1 + occ.dc.norm()));
    }
  }
}

TEST(PlanarWebSurface, PointLiesOnTheThreeNormalPlanes) {
  const PlanarWebSurface W = fig5Web();
  for (double u : {0.1, 0.4, 0.7})
    for (double v : {0.2, 0.5}) {
      const Eigen::Vector3d x = W.point(u, v);
      const double t[3] = {u, v, W.c() - u - v};
      for (int r = 0; r < 3; ++r) {
        const lattice::Plane P = W.curve(r).plane(t[r]);
        EXPECT_LT(std::abs(P.n.dot(x) - P.d), 1e-12);
      }
    }
}

TEST(PlanarWebSurface, DerivativesMatchCentralDifferences) {
  std::mt19937 rng(7);
  int tested = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const PlanarWebSurface W({randomCurve(rng, Eigen::Vector3d::UnitX(), 5 + trial % 3, 0.3, false),
                              randomCurve(rng, Eigen::Vector3d::UnitY(), 6, 0.3, trial % 2 == 0),
                              randomCurve(rng, Eigen::Vector3d::UnitZ(), 5, 0.3, false)},
                             1.4);
    const double u = 0.3 + 0.03 * trial, v = 0.45;
    if (std::abs(W.denominator(u, v)) < 1e-3) continue;
    ++tested;
    const SurfacePoint S = W.evaluate(u, v);
    const double h = 1e-6;
    const Eigen::Vector3d fu = (W.point(u + h, v) - W.point(u - h, v)) / (2 * h);
    const Eigen::Vector3d fv = (W.point(u, v + h) - W.point(u, v - h)) / (2 * h);
    const double scale = 1 + S.xu.norm() + S.xv.norm();
    EXPECT_LT((fu - S.xu).norm(), 1e-6 * scale);
    EXPECT_LT((fv - S.xv).norm(), 1e-6 * scale);
    const Eigen::MatrixXd J = W.poleJacobian(u, v);
    const Eigen::VectorXd x = W.poleVector();
    for (int k = 0; k < W.numVariables(); ++k) {
      Eigen::VectorXd xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      const Eigen::Vector3d fd =
          (W.withPoleVector(xp).point(u, v) - W.withPoleVector(xm).point(u, v)) / (2 * h);
      EXPECT_LT((fd - J.col(k)).norm(), 1e-6 * (1 + J.col(k).norm())) << "variable " << k;
    }
  }
  EXPECT_GE(tested, 5);
}

// Issue 4, item 1: whenever Cor. 4 holds, the sampled denominator keeps its sign; violating
// sets are reported with their first offending triple.
TEST(Cor4Constraints, PropertyOverRandomCurveSets) {
  std::mt19937 rng(2024);
  int holds = 0, violated = 0, holdsButSampledChange = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double noise = 0.1 + 0.9 * (trial % 10) / 9.0;
    std::array<NormalPlaneFamily, 3> curves = {
        randomCurve(rng, Eigen::Vector3d(1, 0.2, 0), 5 + trial % 3, noise, trial % 7 == 0),
        randomCurve(rng, Eigen::Vector3d(0.1, 1, 0.2), 5 + (trial / 3) % 3, noise, false),
        randomCurve(rng, Eigen::Vector3d(0, 0.3, 1), 6, noise, trial % 5 == 0)};
    const PlanarWebSurface W(curves, 1.2 + 0.3 * (trial % 4) / 3.0);
    const ParameterDomain D = W.fullDomain();
    const Cor4Constraints C(W, D);
    const Cor4Report R = C.report(W.poleVector());
    ASSERT_EQ(R.numTriples, C.size());
    if (R.satisfied) {
      ++holds;
      EXPECT_FALSE(R.firstOffending.has_value());
      const DenominatorSample S = sampleDenominator(W, D, 41);
      ASSERT_GT(S.samples, 0);
      if (S.signChange) ++holdsButSampledChange;
      EXPECT_GT(R.sign * S.min, 0.0);
      EXPECT_GT(R.sign * S.max, 0.0);
      // The denominator is a convex combination of σσσ·det (Prop. 3 proof): bounded below.
      const double sigmaMin = [&] {
        double m = 1e300;
        for (const auto& t : C.triples())
          m = std::min(m, W.curve(0).sigma(t.j) * W.curve(1).sigma(t.k) * W.curve(2).sigma(t.l));
        return m;
      }();
      EXPECT_GE(S.minAbs, sigmaMin * R.minSignedDet * (1 - 1e-9));
    } else {
      ++violated;
      ASSERT_TRUE(R.firstOffending.has_value());
      const auto d = C.determinants(W.poleVector());
      int first = -1;
      for (int m = 0; m < C.size(); ++m)
        if (R.sign * d[m] <= 0) {
          first = m;
          break;
        }
      ASSERT_GE(first, 0);
      EXPECT_EQ(C.triples()[first].j, R.firstOffending->j);
      EXPECT_EQ(C.triples()[first].k, R.firstOffending->k);
      EXPECT_EQ(C.triples()[first].l, R.firstOffending->l);
      EXPECT_EQ(d[first], R.offendingDet);
    }
  }
  EXPECT_EQ(holdsButSampledChange, 0);
  EXPECT_GT(holds, 30);
  EXPECT_GT(violated, 30);
}

TEST(Cor4Constraints, TriplesMeetThePlaneAndSmallerDomainsReduceThem) {
  const PlanarWebSurface W = fig5Web();
  const ParameterDomain full = W.fullDomain();
  const Cor4Constraints all(W, full);
  const int n1 = W.curve(0).numDifferences(), n2 = W.curve(1).numDifferences(),
            n3 = W.curve(2).numDifferences();
  EXPECT_LE(all.size(), n1 * n2 * n3);
  // Brute force over all triples with the box test of the brief.
  int expected = 0;
  for (int j = 0; j < n1; ++j)
    for (int k = 0; k < n2; ++k)
      for (int l = 0; l < n3; ++l) {
        const auto a = W.curve(0).differenceSupport(j), b = W.curve(1).differenceSupport(k),
                   c = W.curve(2).differenceSupport(l);
        if (a[0] + b[0] + c[0] <= W.c() && W.c() <= a[1] + b[1] + c[1]) ++expected;
      }
  EXPECT_EQ(all.size(), expected);
  const ParameterDomain small = W.domain({0.0, 0.3}, {0.0, 0.3});
  const Cor4Constraints few(W, small);
  EXPECT_LT(few.size(), all.size());
  for (const auto& t : few.triples()) {
    bool found = false;
    for (const auto& s : all.triples()) found |= s.j == t.j && s.k == t.k && s.l == t.l;
    EXPECT_TRUE(found);
    const auto box = few.clippedBox(t);
    EXPECT_LE(box[0][0] + box[1][0] + box[2][0], W.c());
    EXPECT_GE(box[0][1] + box[1][1] + box[2][1], W.c());
  }
}

TEST(Cor4Constraints, JacobianMatchesCentralDifferences) {
  const PlanarWebSurface W = fig5Web();
  const Cor4Constraints C(W, W.fullDomain());
  const Eigen::VectorXd x = W.poleVector();
  const int m = C.size(), n = static_cast<int>(x.size());
  std::vector<double> det(m), J(m * n);
  C.evaluate(x.data(), det.data(), J.data());
  const double h = 1e-6;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    const Eigen::VectorXd fd = (C.determinants(xp) - C.determinants(xm)) / (2 * h);
    for (int r = 0; r < m; ++r) EXPECT_NEAR(fd[r], J[r * n + k], 1e-7) << r << "," << k;
  }
}

// Issue 4, item 2: every polyline of every sampled web is planar to 1e-9 relative.
TEST(SampleWeb, PolylinesArePlanarToRounding) {
  std::mt19937 rng(99);
  int sampled = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const PlanarWebSurface W({randomCurve(rng, Eigen::Vector3d::UnitX(), 5, 0.1, false),
                              randomCurve(rng, Eigen::Vector3d::UnitY(), 6, 0.1, false),
                              randomCurve(rng, Eigen::Vector3d::UnitZ(), 5, 0.1, true)},
                             1.5);
    const ParameterDomain D = W.fullDomain();
    if (!Cor4Constraints(W, D).report(W.poleVector()).satisfied) continue;
    const lattice::Web web = sampleWeb(PlaneWeb::fromSurface(W), D, 0.05);
    ++sampled;
    const PlanarityReport P = webPlanarity(web);
    for (int r = 0; r < 3; ++r) {
      EXPECT_GT(P.family[r].polylines, 5);
      EXPECT_LT(P.family[r].relToExactPlane, 1e-9);
      EXPECT_LT(P.family[r].relToFitPlane, 1e-9);
    }
    // Every vertex is the point x(u,v) of the surface at its lattice parameters.
    for (int v = 0; v < web.lattice.numVertices(); v += 17) {
      const auto ij = web.lattice.ij(v);
      const Eigen::Vector3d x = W.point(D.u[0] + 0.05 * ij.i, D.v[0] + 0.05 * ij.j);
      EXPECT_LT((x - web.V.row(v).transpose()).norm(), 1e-9 * P.bboxDiagonal);
    }
  }
  EXPECT_GE(sampled, 10);
}

TEST(SampleWeb, PencilsOfPlanesGiveTheDiscreteWebOfFig3) {
  const PlaneWeb web{{PlaneFamily::pencil({0, 0, 0}, {0, 1, 0.2}, 0.2, 0.08),
                      PlaneFamily::pencil({3, 0, 0}, {0.1, 0.2, 1}, 1.4, 0.07),
                      PlaneFamily::pencil({0, 4, 1}, {1, 0, 0.3}, -0.6, 0.06)},
                     10.0};
  ParameterDomain D;
  D.c = 10;
  D.u = {0, 10};
  D.v = {0, 10};
  D.w = {-5, 10};
  const lattice::Web W = sampleWeb(web, D, 1.0);
  EXPECT_GT(W.lattice.numVertices(), 40);
  for (int v = 0; v < W.lattice.numVertices(); ++v) {
    const auto ij = W.lattice.ij(v);
    const double t[3] = {double(ij.i), double(ij.j), 10.0 - ij.i - ij.j};
    for (int r = 0; r < 3; ++r) {
      const lattice::Plane P = web.families[r](t[r]);
      EXPECT_LT(std::abs(P.n.dot(W.V.row(v).transpose()) - P.d), 1e-9);
    }
  }
  const PlanarityReport P = webPlanarity(W);
  for (int r = 0; r < 3; ++r) EXPECT_LT(P.family[r].relToFitPlane, 1e-9);
}

// Fig. 4: a web of lines (u, v, u+v = const in the plane z = 0, under a projective map)
// projected from a centre Z onto a sphere is trivial; the B-spline web of Fig. 5 is not. The
// first carries no properties (all its planar polylines count), the second its exact planes.
// More cases in triviality_test.cpp.
TEST(Triviality, ProjectedLineWebIsTrivialAndFig5IsNot) {
  const Eigen::Vector3d Z(0.3, 0.2, 3.0), centre(0, 0, -2);
  const double R = 3.5;
  const int n = 12;
  lattice::Web web;
  web.lattice = lattice::Lattice::parallelogram(n, n);
  web.V.resize(web.lattice.numVertices(), 3);
  Eigen::Matrix3d H;
  H << 1.0, 0.1, 0.05, -0.05, 0.9, 0.02, 0.03, -0.04, 1.0;  // projective map of the plane
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    const auto ij = web.lattice.ij(v);
    const Eigen::Vector3d q = H * Eigen::Vector3d(-1.0 + 0.15 * ij.i, -1.0 + 0.15 * ij.j, 1.0);
    const Eigen::Vector3d p(q.x() / q.z(), q.y() / q.z(), 0.0);
    // First intersection of the ray Z + s (p − Z) with the sphere.
    const Eigen::Vector3d d = (p - Z).normalized(), o = Z - centre;
    const double b = o.dot(d), c = o.squaredNorm() - R * R;
    const double s = -b - std::sqrt(b * b - c);
    web.V.row(v) = (Z + s * d).transpose();
  }
  web.resetInfo();
  const auto T = trivialityTest(web);
  ASSERT_TRUE(T.has_value());
  EXPECT_TRUE(T->trivial) << T->maxSpread;
  EXPECT_TRUE(T->finite);
  EXPECT_LT((T->Z - Z).norm(), 1e-6);

  const PlanarWebSurface W = fig5Web();
  const lattice::Web sample = sampleWeb(PlaneWeb::fromSurface(W), W.fullDomain(), 0.05);
  const auto N = trivialityTest(sample);
  ASSERT_TRUE(N.has_value());
  EXPECT_FALSE(N->trivial);
  EXPECT_GT(N->maxSpread, 1e-2);
  EXPECT_EQ(N->planeFigures.size(), static_cast<size_t>(N->planes));
}

// Issue 4, item 4: degenerate input gets a clear error.
TEST(Degenerate, ClearErrors) {
  auto expectError = [](auto f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no error, expected: " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError(
      [] {
        NormalPlaneFamily::bezier({{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {2, 1, 0}});
      },
      "coincident consecutive control points p1 and p2");
  expectError(
      [] {
        NormalPlaneFamily::bezier({{0, 0, 0}, {1, 0, 0}, {0, 0, 0}});
      },
      "derivative vanishes at t = 0.5");
  expectError(
      [] {
        NormalPlaneFamily::bspline(3, {{0, 0, 0}, {1, 0, 0}, {2, 1, 0}, {3, 0, 0}}, {0, 0.5, 1},
                                   {4, 1, 4});
      },
      "expected 5 poles");
  expectError(
      [] {
        NormalPlaneFamily::bspline(2, {{0, 0, 0}, {1, 0, 0}, {2, 1, 0}, {3, 0, 0}}, {0, 0.5, 1},
                                   {3, 1, 3});
      },
      "degree >= 3");
  const PlanarWebSurface W = fig5Web();
  const PlanarWebSurface far({W.curve(0), W.curve(1), W.curve(2)}, 5.0);
  expectError([&] { far.fullDomain(); }, "misses");
  expectError([&] { W.domain({0.2, 1.3}, {0, 1}); }, "leaves the curve's parameter range");
  ParameterDomain D = W.fullDomain();
  D.c = 3.5;
  expectError([&] { Cor4Constraints(W, D); }, "misses every support box");
}

}  // namespace
}  // namespace hexweb::planar
