// The Fig. 4 triviality test (kernel/planar/triviality.h) on webs whose centre is known by
// construction (tests/kernel/planar/trivial_webs.h), on the Fig. 5 web, on noisy webs and where
// it does not apply.
#include "kernel/planar/triviality.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "kernel/planar/plane_web.h"
#include "test_curves.h"
#include "trivial_webs.h"

namespace hexweb::planar {
namespace {

using testing::centralProjection;
using testing::parallelProjection;
using testing::perturbPlanes;

const TrivialityOptions kDefaults;

void print(const char* what, const TrivialityReport& T) {
  std::cout << what << ": " << T.planes << " planes, " << (T.finite ? "finite" : "ideal")
            << ", spread of 90% " << T.quantileSpread << ", max " << T.maxSpread << ", rms "
            << T.rmsSpread << " -> " << (T.trivial ? "trivial" : "not trivial") << "\n";
}

// (a) Planes through a known point Z0 (lattice lines and Z0), vertices on a sphere.
TEST(Triviality, CentralProjectionFindsTheCentre) {
  const Eigen::Vector3d Z0(0.4, -0.3, 5.0);
  for (bool stored : {true, false}) {
    const lattice::Web web = centralProjection(Z0, stored);
    const auto T = trivialityTest(web);
    ASSERT_TRUE(T.has_value());
    const double diag = bboxDiagonal(web.V);
    EXPECT_EQ(T->planes, 3 * 13) << "13 lines of 7..13 vertices per family";
    EXPECT_TRUE(T->finite);
    EXPECT_TRUE(T->trivial);
    EXPECT_LE((T->Z - Z0).norm(), 1e-9 * diag) << T->Z.transpose() << (stored ? " stored" : "");
    EXPECT_LE(T->maxSpread, 1e-12);
    ASSERT_TRUE(T->maxDistance.has_value());
    EXPECT_LE(*T->maxDistance, 1e-9 * diag);
    EXPECT_NEAR(
        T->distanceInDiagonals,
        (Z0 - 0.5 * (web.V.colwise().minCoeff() + web.V.colwise().maxCoeff()).transpose()).norm() /
            diag,
        1e-9);
    // Fig. 4: the projections of Z onto the planes concentrate in Z.
    ASSERT_EQ(T->planeFigures.size(), static_cast<size_t>(T->planes));
    for (const auto& f : T->planeFigures) {
      EXPECT_LE((f.projection - Z0).norm(), 1e-9 * diag);
      EXPECT_NEAR(f.plane.n.dot(f.anchor), f.plane.d, 1e-12 * diag);
      EXPECT_GE(f.family, 1);
    }
    if (stored) print("central projection", *T);
  }
}

// (b) A flat lattice moved along t onto a height field: Z is the ideal point of t.
TEST(Triviality, ParallelProjectionGivesTheDirection) {
  const Eigen::Vector3d t = Eigen::Vector3d(0.2, -0.3, 1.0).normalized();
  for (bool stored : {true, false}) {
    const lattice::Web web = parallelProjection(t, stored);
    const auto T = trivialityTest(web);
    ASSERT_TRUE(T.has_value());
    EXPECT_FALSE(T->finite);
    EXPECT_TRUE(T->trivial);
    EXPECT_LE(std::min((T->direction - t).norm(), (T->direction + t).norm()), 1e-9);
    EXPECT_GT(T->direction.z(), 0.0) << "largest component positive";
    EXPECT_LE(T->maxSpread, 1e-12);
    EXPECT_FALSE(T->maxDistance.has_value());
    // The picture: one segment per plane, all along t.
    for (const auto& f : T->planeFigures) {
      const Eigen::Vector3d s = f.segment[1] - f.segment[0];
      EXPECT_GT(s.norm(), 0.0);
      EXPECT_LE(s.normalized().cross(t).norm(), 1e-9);
    }
    if (stored) print("parallel projection", *T);
  }
}

// A vertical projection: its planes are vertical, asked as such without a stored plane (the
// plane through the least-squares line of the xy projections) or planar.
TEST(Triviality, VerticalPlanesOfAVerticalProjection) {
  lattice::Web web = parallelProjection(Eigen::Vector3d::UnitZ(), false);
  for (auto& info : web.info[0]) info.properties = {"vertical"};
  for (auto& info : web.info[1]) info.properties = {"vertical", "geodesic"};
  const auto T = trivialityTest(web);
  ASSERT_TRUE(T.has_value());
  EXPECT_FALSE(T->finite);
  EXPECT_TRUE(T->trivial);
  EXPECT_LE((T->direction - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
}

// (c) The B-spline web of Fig. 5 is not trivial.
TEST(Triviality, Fig5WebIsNotTrivial) {
  const PlanarWebSurface W = testing::fig5Web();
  const lattice::Web sample = sampleWeb(PlaneWeb::fromSurface(W), W.fullDomain(), 0.05);
  const auto T = trivialityTest(sample);
  ASSERT_TRUE(T.has_value());
  print("Fig. 5 web", *T);
  EXPECT_FALSE(T->trivial);
  EXPECT_GT(T->maxSpread, 10 * kDefaults.tolerance);
  EXPECT_GT(T->rmsSpread, 2 * kDefaults.tolerance);
  EXPECT_GT(T->quantileSpread, 5 * kDefaults.tolerance);
  EXPECT_EQ(T->planeFigures.size(), static_cast<size_t>(T->planes));
}

// (d) Planes turned by small random rotations keep the verdict; large ones do not.
TEST(Triviality, NoisyNearTrivialWebs) {
  const Eigen::Vector3d Z0(0.4, -0.3, 5.0), t = Eigen::Vector3d(0.2, -0.3, 1.0).normalized();
  for (int ideal = 0; ideal < 2; ++ideal) {
    for (unsigned seed : {1u, 2u, 3u}) {
      lattice::Web small = ideal ? parallelProjection(t) : centralProjection(Z0);
      lattice::Web large = small;
      perturbPlanes(small, 1e-4, seed);
      perturbPlanes(large, 0.1, seed);
      const auto S = trivialityTest(small), L = trivialityTest(large);
      ASSERT_TRUE(S && L);
      EXPECT_TRUE(S->trivial) << S->quantileSpread;
      EXPECT_LT(S->maxSpread, 1e-3);
      // Z stays where it was: the centre, or the direction (a far finite Z along it).
      const Eigen::Vector3d c =
          0.5 * (small.V.colwise().minCoeff() + small.V.colwise().maxCoeff()).transpose();
      if (ideal)
        EXPECT_LE(std::min((S->direction - t).norm(), (S->direction + t).norm()), 1e-2);
      else
        EXPECT_LE((S->Z - Z0).norm(), 1e-2 * (Z0 - c).norm());
      EXPECT_FALSE(L->trivial) << L->quantileSpread;
      EXPECT_GT(L->quantileSpread, 5 * kDefaults.tolerance);
      EXPECT_GT(L->maxSpread, 10 * kDefaults.tolerance);
      if (seed == 1) {
        print(ideal ? "parallel, 1e-4 rad" : "central, 1e-4 rad", *S);
        print(ideal ? "parallel, 0.1 rad" : "central, 0.1 rad", *L);
      }
    }
  }
}

// A few turned planes (short border polylines after optimizing a trivial start) do not change
// the default verdict, which looks at 90% of the planes; quantile 1 judges by the largest.
TEST(Triviality, QuantileOneJudgesByTheLargestSpread) {
  lattice::Web one = parallelProjection(Eigen::Vector3d(0.2, -0.3, 1.0).normalized());
  lattice::Web turned = one;
  perturbPlanes(turned, 0.05, 11);
  one.info[0][0] = turned.info[0][0];  // one plane of 39 turned by 0.05 rad
  const auto T = trivialityTest(one);
  ASSERT_TRUE(T.has_value());
  EXPECT_TRUE(T->trivial);
  EXPECT_EQ(T->quantile, 0.9);
  EXPECT_LT(T->quantileSpread, 1e-3);
  EXPECT_GT(T->maxSpread, 1e-2);
  TrivialityOptions all;
  all.quantile = 1.0;
  const auto M = trivialityTest(one, all);
  ASSERT_TRUE(M.has_value());
  EXPECT_FALSE(M->trivial);
  EXPECT_EQ(M->quantileSpread, M->maxSpread);
}

// The figures are relative: the same web in other units and far from the origin.
TEST(Triviality, SpreadIsInvariantUnderTranslationAndScaling) {
  lattice::Web web = centralProjection(Eigen::Vector3d(0.4, -0.3, 5.0));
  perturbPlanes(web, 0.02, 7);
  const auto A = trivialityTest(web);
  const Eigen::Vector3d shift(3e5, -2e5, 1e4);
  const double scale = 1000.0;
  lattice::Web moved = web;
  moved.V = (scale * web.V).rowwise() + shift.transpose();
  for (auto& fam : moved.info)
    for (auto& info : fam)
      if (info.plane) info.plane->d = scale * info.plane->d + info.plane->n.dot(shift);
  const auto B = trivialityTest(moved);
  ASSERT_TRUE(A && B);
  EXPECT_NEAR(A->maxSpread, B->maxSpread, 1e-9 * A->maxSpread);
  EXPECT_NEAR(A->rmsSpread, B->rmsSpread, 1e-9 * A->rmsSpread);
  EXPECT_LE((scale * A->Z + shift - B->Z).norm(), 1e-9 * scale * bboxDiagonal(web.V));
  EXPECT_NEAR(scale * *A->maxDistance, *B->maxDistance, 1e-8 * *B->maxDistance);
}

// (e) Planes of one family only: every pencil has a common point, there is nothing to test.
TEST(Triviality, DoesNotApplyWithoutTwoFamiliesOfPlanes) {
  lattice::Web web = centralProjection(Eigen::Vector3d(0.4, -0.3, 5.0));
  for (int r = 2; r <= 3; ++r)
    for (auto& info : web.info[r - 1]) info = lattice::PolylineInfo{{"geodesic"}, {}, {}};
  EXPECT_FALSE(trivialityTest(web).has_value());
  for (auto& info : web.info[1]) info.properties = {"horizontal"};  // a second family
  EXPECT_TRUE(trivialityTest(web).has_value());

  // No properties at all: all polylines, if they are planar.
  lattice::Web bare = centralProjection(Eigen::Vector3d(0.4, -0.3, 5.0), false);
  bare.resetInfo();
  const auto T = trivialityTest(bare);
  ASSERT_TRUE(T.has_value());
  EXPECT_TRUE(T->trivial);
  lattice::Web bent = bare;
  for (int v = 0; v < bent.V.rows(); ++v) bent.V(v, 2) += 0.05 * std::sin(7.0 * bent.V(v, 0));
  EXPECT_FALSE(trivialityTest(bent).has_value()) << "not a planar web";
  // A flat web of straight lines spans no planes.
  lattice::Web flat = bare;
  for (int v = 0; v < flat.V.rows(); ++v)
    flat.V.row(v) = testing::flatPoint(flat.lattice.ij(v), 0.3).transpose();
  EXPECT_FALSE(trivialityTest(flat).has_value()) << "straight polylines span no plane";
}

TEST(Triviality, RejectsInvalidOptions) {
  const lattice::Web web = centralProjection(Eigen::Vector3d(0.4, -0.3, 5.0));
  TrivialityOptions o;
  o.tolerance = -1.0;
  std::string why;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("tolerance"), std::string::npos);
  EXPECT_THROW(trivialityTest(web, o), std::invalid_argument);
  o = {};
  o.idealDistance = 0.0;
  EXPECT_THROW(trivialityTest(web, o), std::invalid_argument);
  o = {};
  o.quantile = 0.0;
  EXPECT_THROW(trivialityTest(web, o), std::invalid_argument);
}

}  // namespace
}  // namespace hexweb::planar
