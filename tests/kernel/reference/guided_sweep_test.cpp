// reference::GuidedSweep, the start of a web evolution (paper Fig. 15), against closed forms: a
// circle swept along vertical guides is a cylinder, along guides leaning in linearly a cone
// (rings of radius R + t(r − R)), along guides turning about the axis a twisted stack (rings
// rotated by tφ); one guide translates; three guides on a cone fit it exactly; the guide parts end
// at the height the lowest guide reaches; the rows give near-equilateral triangles; and each
// unusable input names the guide.
#include "kernel/reference/guided_sweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <random>

namespace hexweb::reference {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A circle of radius R in the plane z = z0, from angle 0, as a dense closed polyline.
BoundaryCurve circle(double R, double z0 = 0.0, int n = 2000) {
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * kPi * k / n;
    p.emplace_back(R * std::cos(a), R * std::sin(a), z0);
  }
  return BoundaryCurve(p, true);
}

// A straight segment from a to b in n steps.
BoundaryCurve segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int n = 50) {
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k <= n; ++k) p.push_back(a + (b - a) * (static_cast<double>(k) / n));
  return BoundaryCurve(p, false);
}

// A guide from angle a0 at radius R0 rising to height H, radius going linearly to R1 and the
// angle to a0 + phi (a helix-like curve, n steps).
BoundaryCurve spiral(double a0, double R0, double R1, double H, double phi, int n = 400) {
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    const double r = R0 + t * (R1 - R0), a = a0 + t * phi;
    p.emplace_back(r * std::cos(a), r * std::sin(a), t * H);
  }
  return BoundaryCurve(p, false);
}

std::vector<const BoundaryCurve*> ptrs(const std::vector<BoundaryCurve>& v) {
  std::vector<const BoundaryCurve*> p;
  for (const auto& c : v) p.push_back(&c);
  return p;
}

// The polygon of n = 2000 points is within R(1 − cos(π/n)) ≈ 1.2e-6 R of the circle.
constexpr double kTol = 1e-4;

TEST(GuidedSweep, VerticalGuidesSweepACylinder) {
  const BoundaryCurve base = circle(10.0);
  const std::vector<BoundaryCurve> g = {segment({10, 0, 0}, {10, 0, 8}),
                                        segment({-10, 0, 0}, {-10, 0, 8})};
  const GuidedSweep s(base, ptrs(g));
  EXPECT_NEAR(s.height(), 8.0, 1e-12);
  EXPECT_NEAR(s.axis().z(), 1.0, 1e-12);
  for (double t : {0.0, 0.3, 1.0})
    for (double u : {0.0, 0.125, 0.5, 0.9}) {
      const Eigen::Vector3d p = s.point(u, t);
      const Eigen::Vector3d want(10 * std::cos(2 * kPi * u), 10 * std::sin(2 * kPi * u), 8 * t);
      EXPECT_LT((p - want).norm(), kTol) << "u " << u << " t " << t;
    }
}

TEST(GuidedSweep, GuidesLeaningInLinearlySweepACone) {
  const BoundaryCurve base = circle(10.0);
  const std::vector<BoundaryCurve> g = {spiral(0.0, 10, 6, 12, 0.0),
                                        spiral(kPi / 2, 10, 6, 12, 0.0)};
  const GuidedSweep s(base, ptrs(g));
  for (double t : {0.25, 0.5, 1.0})
    for (double u : {0.0, 0.3, 0.6}) {
      const double r = 10 + t * (6 - 10);
      const Eigen::Vector3d want(r * std::cos(2 * kPi * u), r * std::sin(2 * kPi * u), 12 * t);
      EXPECT_LT((s.point(u, t) - want).norm(), kTol) << "u " << u << " t " << t;
    }
}

TEST(GuidedSweep, TurningGuidesTwistTheRings) {
  const double phi = 0.4;  // radians over the height
  const BoundaryCurve base = circle(9.0);
  const std::vector<BoundaryCurve> g = {spiral(0.0, 9, 9, 10, phi), spiral(kPi, 9, 9, 10, phi)};
  const GuidedSweep s(base, ptrs(g));
  for (double t : {0.5, 1.0}) {
    // The base point at angle 0 is carried to angle t·φ.
    const Eigen::Vector3d want(9 * std::cos(t * phi), 9 * std::sin(t * phi), 10 * t);
    EXPECT_LT((s.point(0.0, t) - want).norm(), 1e-3) << "t " << t;
  }
}

TEST(GuidedSweep, OneGuideTranslates) {
  const BoundaryCurve base = circle(5.0, 2.0);
  const std::vector<BoundaryCurve> g = {segment({5, 0, 2}, {8, 1, 8})};
  const GuidedSweep s(base, ptrs(g));
  EXPECT_NEAR(s.height(), 6.0, 1e-12);
  const Eigen::Vector3d want = Eigen::Vector3d(0, 5, 2) + 0.5 * Eigen::Vector3d(3, 1, 6);
  EXPECT_LT((s.point(0.25, 0.5) - want).norm(), kTol);
}

TEST(GuidedSweep, ThreeGuidesOnAConeFitItExactly) {
  const BoundaryCurve base = circle(10.0);
  const std::vector<BoundaryCurve> g = {spiral(0.0, 10, 7, 9, 0.0), spiral(2.0, 10, 7, 9, 0.0),
                                        spiral(4.0, 10, 7, 9, 0.0)};
  const GuidedSweep s(base, ptrs(g));
  const double r = 10 + 0.5 * (7 - 10);
  EXPECT_LT((s.point(0.5, 0.5) - Eigen::Vector3d(-r, 0, 4.5)).norm(), kTol);
}

TEST(GuidedSweep, GuidesPointingDownTurnTheAxis) {
  const BoundaryCurve base = circle(10.0);
  const std::vector<BoundaryCurve> g = {segment({10, 0, 0}, {10, 0, -5}),
                                        segment({-10, 0, -5}, {-10, 0, 0})};  // foot at its end
  const GuidedSweep s(base, ptrs(g));
  EXPECT_NEAR(s.axis().z(), -1.0, 1e-12);
  EXPECT_LT((s.point(0.0, 1.0) - Eigen::Vector3d(10, 0, -5)).norm(), kTol);
}

TEST(GuidedSweep, GuidePartsEndAtTheHeightEveryGuideReaches) {
  const BoundaryCurve base = circle(10.0);
  const std::vector<BoundaryCurve> g = {segment({10, 0, 0}, {10, 0, 8}),
                                        segment({-10, 0, 0}, {-10, 0, 11})};
  const GuidedSweep s(base, ptrs(g));
  EXPECT_NEAR(s.height(), 8.0, 1e-12);
  EXPECT_NEAR(s.guidePart(0).back().z(), 8.0, 1e-12);
  EXPECT_NEAR(s.guidePart(1).back().z(), 8.0, 1e-12);
  EXPECT_NEAR(s.guidePart(1).front().z(), 0.0, 1e-12);
}

TEST(GuidedSweep, RowsGiveNearEquilateralTriangles) {
  // Cylinder of radius 10, 60 around: edge 2π·10/60 = 1.0472, row spacing √3/2 of it = 0.9069;
  // 9 m high: 9.92 spacings, so 10 + 1 rows.
  const BoundaryCurve base = circle(10.0);
  const std::vector<BoundaryCurve> g = {segment({10, 0, 0}, {10, 0, 9}),
                                        segment({-10, 0, 0}, {-10, 0, 9})};
  EXPECT_EQ(GuidedSweep(base, ptrs(g)).rowsFor(60), 11);
}

int guideOf(const BoundaryCurve& base, const std::vector<BoundaryCurve>& g) {
  try {
    GuidedSweep s(base, ptrs(g));
  } catch (const GuideError& e) {
    return e.guide;
  }
  return -99;
}

TEST(GuidedSweep, UnusableInputsNameTheGuide) {
  const BoundaryCurve base = circle(10.0);
  const BoundaryCurve up = segment({10, 0, 0}, {10, 0, 5});
  // An open base curve.
  EXPECT_EQ(guideOf(segment({0, 0, 0}, {1, 1, 0}), {up}), -1);
  // No guide.
  EXPECT_EQ(guideOf(base, {}), -1);
  // A guide starting 3 m from the base curve (20 m across: 2% is 0.57 m).
  EXPECT_EQ(guideOf(base, {up, segment({0, 0, 0}, {0, 0, 5})}), 1);
  // A guide lying in the base plane.
  EXPECT_EQ(guideOf(base, {up, segment({-10, 0, 0}, {-12, 0, 0})}), 1);
  // Two guides from one point.
  EXPECT_EQ(guideOf(base, {up, segment({10, 0, 0}, {11, 0, 6})}), 1);
  // A straight "base curve" (closed, but it spans no plane).
  EXPECT_EQ(guideOf(BoundaryCurve({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, true), {up}), -1);
}

}  // namespace
}  // namespace hexweb::reference

namespace hexweb::reference {
namespace {

// Random closed base curves (star-shaped polygons, tilted, 3-60 points) and 1-4 random guides
// (polylines from near a random base point, wandering and rising or not): the sweep either
// refuses with a GuideError or gives finite points everywhere, ring points at the base equal to
// the base curve's, and guide parts that end at height() (never NaN, never another exception).
TEST(GuidedSweep, RandomCurvesAreRefusedOrGiveFinitePoints) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int built = 0, refused = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 3 + static_cast<int>(rng() % 58);
    // One draw per statement: the order of draws is the same with every compiler.
    const double tx = 0.3 * u(rng), ty = 0.3 * u(rng);
    const Eigen::Vector3d tilt(tx, ty, 1.0);
    const Eigen::Vector3d e1 = tilt.unitOrthogonal(), e2 = tilt.normalized().cross(e1);
    std::vector<Eigen::Vector3d> bp;
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * kPi * k / n, r = 10.0 * (1.0 + 0.5 * u(rng));
      const double off = 0.2 * u(rng);
      bp.push_back(r * std::cos(a) * e1 + r * std::sin(a) * e2 + off * tilt);
    }
    std::unique_ptr<BoundaryCurve> base;
    try {
      base = std::make_unique<BoundaryCurve>(bp, true);
    } catch (const std::invalid_argument&) {
      continue;
    }
    std::vector<BoundaryCurve> guides;
    const int g = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < g; ++k) {
      const size_t at = rng() % bp.size();
      const double fx = 0.05 * u(rng), fy = 0.05 * u(rng);
      std::vector<Eigen::Vector3d> gp{bp[at] + Eigen::Vector3d(fx, fy, 0.0)};
      const int m = 2 + static_cast<int>(rng() % 30);
      const double rise = u(rng) > -0.8 ? 1.0 : 0.0;  // now and then a guide that stays flat
      for (int s = 1; s < m; ++s) {
        const double dx = u(rng), dy = u(rng), dz = rise * (0.2 + u(rng));
        gp.push_back(gp.back() + Eigen::Vector3d(dx, dy, dz));
      }
      try {
        guides.emplace_back(gp, false);
      } catch (const std::invalid_argument&) {
      }
    }
    try {
      const GuidedSweep s(*base, ptrs(guides));
      ++built;
      ASSERT_TRUE(std::isfinite(s.height()) && s.height() > 0.0) << "trial " << trial;
      for (double t : {0.0, 0.37, 1.0})
        for (double v : {0.0, 0.21, 0.5, 0.99})
          ASSERT_TRUE(s.point(v, t).allFinite()) << "trial " << trial;
      EXPECT_LT((s.point(0.0, 0.0) - base->points().front()).norm(), 1e-9) << "trial " << trial;
      EXPECT_GE(s.rowsFor(24), 3);
      for (size_t k = 0; k < guides.size(); ++k) {
        const auto& part = s.guidePart(static_cast<int>(k));
        ASSERT_GE(part.size(), 2u) << "trial " << trial;
        EXPECT_NEAR((part.back() - part.front()).dot(s.axis()), s.height(),
                    1e-9 * s.height() + 1e-9)
            << "trial " << trial << " guide " << k;
      }
    } catch (const GuideError& e) {
      ++refused;
      EXPECT_GE(e.guide, -1);
      EXPECT_LT(e.guide, static_cast<int>(guides.size()));
    }
  }
  // Both outcomes occur (355 built, 45 refused with this seed, the same with gcc and clang now
  // that every draw is its own statement): the test sees both paths.
  std::cout << "built " << built << ", refused " << refused << "\n";
  EXPECT_GT(built, 40);
  EXPECT_GT(refused, 40);
}

}  // namespace
}  // namespace hexweb::reference
