// Closed-form cases of the quality figures (issue 17, "independent oracles"): values worked out
// by hand for a circle polyline in the plane (κg and circularity), a helix (planarity), a
// sphere (proximity) and geodesics on a cylinder (κg = 0), checked through the production
// quality API; and the test oracles of tests/oracles.h checked against the same closed forms,
// so that the app tests that use them compare production with something known to be right.
#include <gtest/gtest.h>

#include <BRepPrimAPI_MakeSphere.hxx>
#include <cmath>
#include <random>

#include "kernel/analysis/quality.h"
#include "kernel/lattice/lattice.h"
#include "kernel/reference/surface.h"
#include "tests/oracles.h"

using namespace hexweb;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The cylinder lattice (`around` vertices per closed L1 polyline, `rows` rows) laid in the plane
// as an annulus: vertex (i, j) at radius R0 + i·dr and angle 2π(j + i/2)/around. Every L1(i)
// is a regular `around`-gon inscribed in the circle of radius R0 + i·dr.
lattice::Web annulusWeb(int around, int rows, double R0, double dr) {
  lattice::Web web;
  web.lattice = lattice::Lattice::cylinder(around, rows);
  web.V.resize(web.lattice.numVertices(), 3);
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    const auto p = web.lattice.ij(v);
    const double a = 2 * kPi * (p.j + 0.5 * p.i) / around, R = R0 + dr * p.i;
    web.V.row(v) << R * std::cos(a), R * std::sin(a), 0.0;
  }
  web.resetInfo();
  return web;
}

// Points of the helix (R cos t, R sin t, c t) at t = (k − (n−1)/2)·dt, k = 0..n−1.
std::vector<Vector3d> helix(double R, double c, int n, double dt) {
  std::vector<Vector3d> P;
  for (int k = 0; k < n; ++k) {
    const double t = (k - 0.5 * (n - 1)) * dt;
    P.emplace_back(R * std::cos(t), R * std::sin(t), c * t);
  }
  return P;
}

// The helix's planarity in closed form. The samples are symmetric under t → −t, i.e. under the
// half turn (x, y, z) → (x, −y, −z), so the scatter matrix has no xy and xz entries: its
// eigenvectors are x and the two of the 2x2 yz block, whose smaller eigenvalue is
// (Syy + Szz)/2 − sqrt(((Syy − Szz)/2)² + Syz²) with eigenvector (0, Syz, λ − Syy). The normal
// of the least-squares plane is the eigenvector of the smaller of Sxx and that value.
double helixPlanarity(double R, double c, int n, double dt) {
  const std::vector<Vector3d> P = helix(R, c, n, dt);
  double mx = 0;
  for (const auto& p : P) mx += p.x() / n;  // mean y = mean z = 0 by the symmetry
  double Sxx = 0, Syy = 0, Szz = 0, Syz = 0;
  for (const auto& p : P) {
    Sxx += (p.x() - mx) * (p.x() - mx);
    Syy += p.y() * p.y(), Szz += p.z() * p.z(), Syz += p.y() * p.z();
  }
  const double lam = 0.5 * (Syy + Szz) - std::sqrt(0.25 * (Syy - Szz) * (Syy - Szz) + Syz * Syz);
  Vector3d nrm = Sxx < lam ? Vector3d(1, 0, 0) : Vector3d(0, Syz, lam - Syy).normalized();
  double m = 0;
  for (const auto& p : P) m = std::max(m, std::abs(nrm.dot(p - Vector3d(mx, 0, 0))));
  return m;
}

}  // namespace

// A regular N-gon inscribed in a circle of radius R, in the plane: at each vertex θ₊ is the
// outer angle π + 2π/N and θ₋ the inner π − 2π/N (a planar ring's angles sum to 2π), the two
// edges have length 2R sin(π/N), so κg = (4π/N) / (4R sin(π/N)) = (π/N) / (R sin(π/N)) → 1/R.
TEST(ClosedForm, CirclePolylineKappaGInThePlane) {
  const int N = 24, rows = 5;
  const double R0 = 3.0, dr = 0.8;
  lattice::Web web = annulusWeb(N, rows, R0, dr);
  for (auto& info : web.info[0]) info.properties = {"geodesic", "circular"};
  int checked = 0;
  double worst = 0;
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    if (!web.lattice.isInterior(v)) continue;
    const double R = R0 + dr * web.lattice.ij(v).i;
    const double want = (kPi / N) / (R * std::sin(kPi / N));
    EXPECT_NEAR(analysis::geodesicCurvature(web.lattice, web.V, v, 1), want, 1e-13) << v;
    // The oracle's κg from the ring edges agrees.
    std::array<Vector3d, 6> e;
    const auto ring = web.lattice.ring(v);
    for (int k = 0; k < 6; ++k) e[k] = (web.V.row(ring[k]) - web.V.row(v)).transpose();
    EXPECT_NEAR(oracle::kappaG(e, 1), want, 1e-13) << v;
    worst = std::max(worst, want);
    ++checked;
  }
  EXPECT_EQ(checked, N * (rows - 2));  // rows 1..rows-2 are interior
  analysis::QualityRequest req;
  req.measureTriviality = false;
  const analysis::QualityReport q = analysis::measureQuality(web, req);
  ASSERT_TRUE(q.kappaG.family[0].has_value());
  EXPECT_FALSE(q.kappaG.family[1].has_value());
  // The innermost interior circle (radius R0 + dr) has the largest κg.
  EXPECT_NEAR(*q.kappaG.overall, (kPi / N) / ((R0 + dr) * std::sin(kPi / N)), 1e-13);
  EXPECT_NEAR(*q.kappaG.overall, worst, 1e-15);
  // Every L1 polyline lies on its circle: circularity 0.
  ASSERT_TRUE(q.circularity.applies());
  EXPECT_LT(*q.circularity.overall, 1e-12);
  for (const auto& pl : web.lattice.polylines(1)) {
    std::vector<Vector3d> P;
    for (int v : pl.vertices) P.push_back(web.V.row(v).transpose());
    EXPECT_LT(oracle::circularity(P), 1e-12);
  }
}

// N points on a circle of radius R0 alternately R0 + d and R0 − d from the centre: by the
// symmetry the Pratt circle is concentric, and minimizing Σ(ρ² − R²)²/(4R²) over R gives
// R⁴ = mean ρ⁴; the circularity is max |ρ − R|, the points being in one plane.
TEST(ClosedForm, CircularityOfAlternatingRadii) {
  for (double d : {1e-3, 0.05, 0.4}) {
    const int N = 16;
    const double R0 = 2.5;
    const Vector3d centre(1, -2, 0.5), e1 = Vector3d(1, 2, 2) / 3.0,
                                       e2 = Vector3d(2, 1, -2) / 3.0;  // orthonormal
    std::vector<Vector3d> P;
    for (int k = 0; k < N; ++k) {
      const double a = 2 * kPi * k / N, rho = R0 + (k % 2 ? d : -d);
      P.push_back(centre + rho * (std::cos(a) * e1 + std::sin(a) * e2));
    }
    const double R = std::pow(0.5 * (std::pow(R0 + d, 4) + std::pow(R0 - d, 4)), 0.25);
    const double want = std::max(R0 + d - R, R - (R0 - d));
    EXPECT_NEAR(analysis::circularityOf(P), want, 1e-12) << d;
    EXPECT_NEAR(oracle::circularity(P), want, 1e-12) << d;
    // The oracle's circle itself: centre and radius.
    std::vector<Vector2d> q;
    for (const auto& p : P) q.emplace_back(e1.dot(p - centre), e2.dot(p - centre));
    const oracle::Circle2 c = oracle::prattCircle(q);
    ASSERT_TRUE(c.ok);
    EXPECT_LT(c.centre.norm(), 1e-12);
    EXPECT_NEAR(c.radius, R, 1e-12);
  }
}

TEST(ClosedForm, HelixPlanarity) {
  struct Case {
    double R, c;
    int n;
    double dt;
  };
  // A quarter turn, a half turn and a nearly full turn; steep and flat pitches, so that the
  // normal is the x axis in some cases and lies in the yz plane in others.
  for (const Case& k : {Case{2.0, 0.3, 9, kPi / 16}, Case{1.0, 0.05, 17, kPi / 16},
                        Case{3.0, 2.0, 12, 0.5}, Case{1.5, 0.2, 40, 0.15}}) {
    const std::vector<Vector3d> P = helix(k.R, k.c, k.n, k.dt);
    const double want = helixPlanarity(k.R, k.c, k.n, k.dt);
    EXPECT_GT(want, 1e-3);
    EXPECT_NEAR(analysis::planarityOf(P), want, 1e-12 * k.R) << k.R << " " << k.c;
    EXPECT_NEAR(oracle::planarity(P), want, 1e-12 * k.R) << k.R << " " << k.c;
  }
  // A helix of pitch 0 is a circle arc: planar.
  EXPECT_LT(analysis::planarityOf(helix(2.0, 0.0, 9, 0.3)), 1e-14);
}

// The distance to a sphere of radius R is |r − R|: vertices at radii R + δ against the exact
// OCCT sphere (closest points refined on the face).
TEST(ClosedForm, SphereProximity) {
  const double R = 4.0;
  const Vector3d centre(1.0, 2.0, -0.5);
  const TopoDS_Shape sphere = BRepPrimAPI_MakeSphere(gp_Pnt(1.0, 2.0, -0.5), R).Shape();
  const reference::Surface S = reference::Surface::fromShape(sphere, 0.05);
  lattice::Web web;
  web.lattice = lattice::Lattice::parallelogram(6, 6);
  web.V.resize(web.lattice.numVertices(), 3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double want = 0;
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    Vector3d d;
    do d = Vector3d(u(rng), u(rng), 0.9 * u(rng));
    while (d.norm() < 0.2);
    const double delta = 0.3 * u(rng);
    web.V.row(v) = (centre + (R + delta) * d.normalized()).transpose();
    want = std::max(want, std::abs(delta));
  }
  web.resetInfo();
  analysis::QualityRequest req;
  req.surface = &S;
  req.measureTriviality = false;
  const analysis::QualityReport q = analysis::measureQuality(web, req);
  ASSERT_TRUE(q.proximity.applies());
  EXPECT_NEAR(*q.proximity.overall, want, 1e-7);
  EXPECT_GT(want, 0.25);
}

// A planar lattice rolled onto a cylinder (an isometry): every lattice line is a geodesic of
// the cylinder (helices, circles, rulings), and the discrete κg vanishes exactly.
TEST(ClosedForm, GeodesicsOnACylinderHaveNoGeodesicCurvature) {
  lattice::Web web;
  web.lattice = lattice::Lattice::hexagon(6);
  web.V.resize(web.lattice.numVertices(), 3);
  const double Rc = 3.0, tilt = 0.4;
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    const auto p = web.lattice.ij(v);
    const Vector2d flat(p.i + 0.5 * p.j, std::sqrt(3.0) / 2 * p.j);
    const Vector2d q(std::cos(tilt) * flat.x() - std::sin(tilt) * flat.y(),
                     std::sin(tilt) * flat.x() + std::cos(tilt) * flat.y());
    web.V.row(v) << Rc * std::sin(q.x() / Rc), q.y(), Rc * std::cos(q.x() / Rc);
  }
  web.resetInfo();
  for (int r = 0; r < 3; ++r)
    for (auto& info : web.info[r]) info.properties = {"geodesic"};
  analysis::QualityRequest req;
  req.measureTriviality = false;
  const analysis::QualityReport q = analysis::measureQuality(web, req);
  for (int r = 0; r < 3; ++r) {
    ASSERT_TRUE(q.kappaG.family[r].has_value()) << r;
    EXPECT_LT(*q.kappaG.family[r], 1e-12) << r;
  }
  EXPECT_LT(oracle::maxKappaG([&] {
              oracle::Web w;
              for (int v = 0; v < web.lattice.numVertices(); ++v) {
                w.V.push_back(web.V.row(v).transpose());
                w.ij[{web.lattice.ij(v).i, web.lattice.ij(v).j}] = v;
              }
              for (int r = 1; r <= 3; ++r)
                for (const auto& pl : web.lattice.polylines(r))
                  w.polylines.push_back({r, pl.vertices, pl.closed, {"geodesic"}});
              return w;
            }())
                .overall(),
            1e-12);
  // Control: the rolled L1 lines are helices (tilt ≠ 0), not planar (1.2e-3 here).
  double helixPlanarity = 0;
  for (const auto& pl : web.lattice.polylines(1)) {
    std::vector<Vector3d> P;
    for (int v : pl.vertices) P.push_back(web.V.row(v).transpose());
    helixPlanarity = std::max(helixPlanarity, analysis::planarityOf(P));
  }
  EXPECT_GT(helixPlanarity, 1e-3);
}

// The oracles' remaining pieces against closed forms.
TEST(Oracle, AnglesEigenvaluesFairnessDistances) {
  EXPECT_NEAR(oracle::angle({1, 0, 0}, {0, 3, 0}), kPi / 2, 1e-15);
  EXPECT_NEAR(oracle::angle({1, 0, 0}, {1, std::sqrt(3.0), 0}), kPi / 3, 1e-15);
  EXPECT_NEAR(oracle::angle({1, 0, 0}, {1, 1e-9, 0}), 1e-9, 1e-22);
  EXPECT_NEAR(oracle::angle({1, 0, 0}, {-1, 1e-9, 0}), kPi - 1e-9, 1e-15);
  // Q diag(0.5, 2, 7) Qᵀ for a rotation Q.
  const Eigen::Matrix3d Q =
      Eigen::AngleAxisd(0.7, Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  const Eigen::Matrix3d A = Q * Vector3d(2, 7, 0.5).asDiagonal() * Q.transpose();
  const oracle::Eigen3 e = oracle::jacobiEigen(A);
  EXPECT_NEAR(e.values[0], 0.5, 1e-14);
  EXPECT_NEAR(e.values[1], 2.0, 1e-14);
  EXPECT_NEAR(e.values[2], 7.0, 1e-14);
  EXPECT_NEAR(std::abs(e.vectors.col(0).dot(Q.col(2))), 1.0, 1e-14);
  // Differences of t ↦ (t², t³, 0) at t = 0, h, 2h, ...: Δ² t² = 2h², Δ³ t³ = 6h³.
  const double h = 0.3;
  std::vector<Vector3d> P;
  for (int k = 0; k < 8; ++k) P.emplace_back(std::pow(k * h, 2), 0, 0);
  EXPECT_NEAR(oracle::fairness(P, false, 2), 2 * h * h, 1e-14);
  P.clear();
  for (int k = 0; k < 8; ++k) P.emplace_back(0, std::pow(k * h, 3), 0);
  EXPECT_NEAR(oracle::fairness(P, false, 3), 6 * h * h * h, 1e-13);
  // Closed: the unit square's second difference at every corner, e.g. (0,0) − 2(1,0) + (1,1),
  // is (−1, 1): √2; open, only the two inner corners count, the same value. Its third
  // differences wrap around too: (0,0) − 3(1,0) + 3(1,1) − (0,1) = (0, 2).
  const std::vector<Vector3d> square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  EXPECT_NEAR(oracle::fairness(square, true, 2), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(oracle::fairness(square, true, 3), 2.0, 1e-15);
  EXPECT_NEAR(oracle::fairness(square, false, 3), 2.0, 1e-15);
  EXPECT_EQ(oracle::fairness({{0, 0, 0}, {1, 0, 0}, {5, 0, 0}}, true, 3), 0.0);
  // Point-triangle distance: above the face, beyond an edge, beyond a corner.
  const Vector3d a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  EXPECT_NEAR(oracle::pointTriangleDistance({0.5, 0.5, 0.7}, a, b, c), 0.7, 1e-15);
  EXPECT_NEAR(oracle::pointTriangleDistance({1, -1, 1}, a, b, c), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(oracle::pointTriangleDistance({3, -1, 0}, a, b, c), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(oracle::pointTriangleDistance({2, 2, 0}, a, b, c), std::sqrt(2.0), 1e-15);
  // Verticality: points ±d off the line y = x/2 in xy (any z), in a zigzag whose signs are
  // orthogonal to 1 and to the station, so that the least-squares line is that line.
  const Vector2d dir = Vector2d(2, 1).normalized(), nrm(-dir.y(), dir.x());
  const int sign[8] = {1, -1, -1, 1, 1, -1, -1, 1};
  std::vector<Vector3d> V;
  for (int k = 0; k < 8; ++k) {
    const Vector2d p = (k - 3.5) * dir + 0.01 * sign[k] * nrm;
    V.emplace_back(p.x() + 3, p.y() - 1, 0.5 * k);
  }
  EXPECT_NEAR(oracle::verticality(V), 0.01, 1e-13);
  EXPECT_NEAR(analysis::verticalityOf(V), 0.01, 1e-13);
}

// Production and oracle agree on random polylines, where no closed form exists: two
// independent computations of the same definition.
TEST(Oracle, AgreesWithProductionOnRandomPolylines) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 4 + trial % 9;
    std::vector<Vector3d> P;
    for (int k = 0; k < n; ++k) {
      const double a = 0.4 * k;  // an arc with noise, so that the circle is well defined
      P.emplace_back(3 * std::cos(a) + 0.1 * u(rng), 3 * std::sin(a) + 0.1 * u(rng),
                     0.2 * k + 0.1 * u(rng));
    }
    EXPECT_NEAR(oracle::planarity(P), analysis::planarityOf(P), 1e-12) << trial;
    EXPECT_NEAR(oracle::circularity(P), analysis::circularityOf(P), 1e-10) << trial;
    EXPECT_NEAR(oracle::horizontality(P), analysis::horizontalityOf(P), 1e-14) << trial;
    EXPECT_NEAR(oracle::verticality(P), analysis::verticalityOf(P), 1e-12) << trial;
  }
}

// The upper bound of a surface's distance to a mesh: exact for parallel planes, and above every
// dense sample where the nearest points change triangles (a roof over a fold).
TEST(Oracle, DistanceUpperBound) {
  oracle::Mesh ground{{{-1, -1, 0}, {2, -1, 0}, {2, 2, 0}, {-1, 2, 0}}, {{0, 1, 2}, {0, 2, 3}}};
  oracle::Mesh lid{{{0, 0, 0.3}, {1, 0, 0.3}, {1, 1, 0.3}, {0, 1, 0.3}}, {{0, 1, 2}, {0, 2, 3}}};
  EXPECT_NEAR(oracle::maxDistanceUpperBound(lid, ground, 1), 0.3, 1e-15);
  EXPECT_NEAR(oracle::maxDistanceUpperBound(lid, ground, 3), 0.3, 1e-15);
  // A fold: two half-planes meeting at x = 0 with slopes ±0.5, and a flat triangle above it.
  oracle::Mesh fold{{{-2, -2, 1}, {0, -2, 0}, {0, 2, 0}, {-2, 2, 1}, {2, -2, 1}, {2, 2, 1}},
                    {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}}};
  oracle::Mesh flat{{{-1, -1, 0.8}, {1, -1, 0.8}, {0, 1, 0.8}}, {{0, 1, 2}}};
  double dense = 0;
  const Vector3d a = flat.V[0], b = flat.V[1], c = flat.V[2];
  std::vector<Vector3d> probes;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; i + j <= 40; ++j)
      probes.push_back(a + (b - a) * (i / 40.0) + (c - a) * (j / 40.0));
  dense = oracle::maxDistanceToMesh(probes, fold);
  for (int split : {1, 2, 4})
    EXPECT_GE(oracle::maxDistanceUpperBound(flat, fold, split), dense) << split;
  EXPECT_LE(oracle::maxDistanceUpperBound(flat, fold, 4),
            oracle::maxDistanceUpperBound(flat, fold, 1));
}

// Arc-length samples of the unit square: closed, 8 samples are its corners and edge midpoints
// (a closing repeat of the first point is dropped); open, 5 from the first point to the last.
TEST(Oracle, ArcLengthSamples) {
  const std::vector<Vector3d> sq = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 0}};
  const auto c = oracle::arcLengthSamples(sq, true, 8);
  const std::vector<Vector3d> want = {{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}, {1, 0.5, 0},
                                      {1, 1, 0}, {0.5, 1, 0}, {0, 1, 0}, {0, 0.5, 0}};
  ASSERT_EQ(c.size(), 8u);
  for (int k = 0; k < 8; ++k) EXPECT_LT((c[k] - want[k]).norm(), 1e-15) << k;
  const auto o = oracle::arcLengthSamples({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, false, 5);
  ASSERT_EQ(o.size(), 5u);
  EXPECT_LT((o[2] - Vector3d(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((o[3] - Vector3d(1, 0.5, 0)).norm(), 1e-15);
  EXPECT_LT((o[4] - Vector3d(1, 1, 0)).norm(), 1e-15);
}
