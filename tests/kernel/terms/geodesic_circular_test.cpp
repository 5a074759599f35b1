// Geodesic (paper Sec. 3.2, eq. 10) and circular (Sec. 3.3) terms: Jacobians against finite
// differences, exact zeros on known geodesic webs and circles, and optimization behaviour.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>

#include "kernel/analysis/quality.h"
#include "kernel/lattice/lattice.h"
#include "kernel/solve/levenberg_marquardt.h"
#include "kernel/terms/circular.h"
#include "kernel/terms/geodesic.h"
#include "tests/kernel/jacobian_check.h"
#include "tests/oracles.h"

using namespace hexweb;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Planar coordinates of the regular lattice (edge length 1).
Eigen::Vector2d flatPoint(const lattice::IJ& p) {
  return {p.i + 0.5 * p.j, 0.8660254037844386 * p.j};
}

// A perturbed, curved lattice.
Eigen::MatrixX3d randomPositions(const lattice::Lattice& L, unsigned seed, double amp) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amp, amp);
  Eigen::MatrixX3d V(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v) {
    const Eigen::Vector2d q = flatPoint(L.ij(v));
    V.row(v) << q.x() + u(rng), q.y() + u(rng),
        0.08 * (q.x() * q.x() - 0.5 * q.y() * q.y()) + u(rng);
  }
  return V;
}

std::vector<const lattice::Polyline*> all(const lattice::Lattice& L, int r) {
  std::vector<const lattice::Polyline*> p;
  for (const auto& pl : L.polylines(r)) p.push_back(&pl);
  return p;
}

std::vector<const lattice::Polyline*> every(const lattice::Lattice& L, int r, int k, int offset) {
  std::vector<const lattice::Polyline*> p;
  for (const auto& pl : L.polylines(r))
    if (lattice::selectsIndex(pl.index, k, offset)) p.push_back(&pl);
  return p;
}

std::vector<double> toStd(const Eigen::VectorXd& x) { return {x.data(), x.data() + x.size()}; }

std::vector<double> randomized(const Eigen::VectorXd& x, unsigned seed, double amp) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amp, amp);
  std::vector<double> y = toStd(x);
  for (double& v : y) v += u(rng);
  return y;
}

double maxAbsResidual(const solve::Term& t, const double* x) {
  double m = 0.0;
  std::vector<double> r;
  for (int b = 0; b < t.numBlocks(); ++b) {
    r.resize(t.rows(b));
    t.evaluateBlock(b, x, r.data(), nullptr);
    for (double v : r) m = std::max(m, std::abs(v));
  }
  return m;
}

// Weak pull of every vertex coordinate towards its position x0: r = x − x0.
class AnchorTerm : public solve::Term {
 public:
  explicit AnchorTerm(const Eigen::VectorXd& x0, int numVertices) : x0_(x0) {
    for (int c = 0; c < 3 * numVertices; ++c) addBlock(1, {c});
  }
  std::string name() const override { return "anchor"; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override {
    const int c = cols(b)[0];
    r[0] = x[c] - x0_[c];
    if (J) J[0] = 1.0;
  }

 private:
  Eigen::VectorXd x0_;
};

// The regular lattice rolled onto a cylinder of radius R around the y axis: an isometry of a
// planar lattice, so all lattice lines are geodesics (helices, circles, rulings).
Eigen::MatrixX3d rolledCylinder(const lattice::Lattice& L, double R, double tilt) {
  Eigen::MatrixX3d V(L.numVertices(), 3);
  const Eigen::Rotation2Dd rot(tilt);
  for (int v = 0; v < L.numVertices(); ++v) {
    const Eigen::Vector2d q = rot * flatPoint(L.ij(v));
    V.row(v) << R * std::sin(q.x() / R), q.y(), R * std::cos(q.x() / R);
  }
  return V;
}

// Orthonormal frame with third column `axis`.
Eigen::Matrix3d frameOf(const Eigen::Vector3d& axis) {
  Eigen::Matrix3d F;
  F.col(2) = axis.normalized();
  F.col(0) = F.col(2).unitOrthogonal();
  F.col(1) = F.col(2).cross(F.col(0));
  return F;
}

// A single polyline 0..n-1 of the given points as its own little problem.
struct Chain {
  lattice::Polyline pl;
  solve::Problem problem;
  explicit Chain(const std::vector<Eigen::Vector3d>& pts) : problem(toMatrix(pts)) {
    pl.family = 1;
    for (int k = 0; k < static_cast<int>(pts.size()); ++k) pl.vertices.push_back(k);
  }
  static Eigen::MatrixX3d toMatrix(const std::vector<Eigen::Vector3d>& pts) {
    Eigen::MatrixX3d V(pts.size(), 3);
    for (size_t k = 0; k < pts.size(); ++k) V.row(k) = pts[k].transpose();
    return V;
  }
};

std::vector<Eigen::Vector3d> circlePoints(const Eigen::Vector3d& c, const Eigen::Vector3d& axis,
                                          double r, const std::vector<double>& angles) {
  const Eigen::Matrix3d F = frameOf(axis);
  std::vector<Eigen::Vector3d> p;
  for (double a : angles) p.push_back(c + r * (std::cos(a) * F.col(0) + std::sin(a) * F.col(1)));
  return p;
}

std::vector<Eigen::Vector3d> pointsOf(const lattice::Polyline& pl, const Eigen::VectorXd& x) {
  std::vector<Eigen::Vector3d> p;
  for (int v : pl.vertices) p.push_back(x.segment<3>(3 * v));
  return p;
}

}  // namespace

TEST(GeodesicTerm, JacobianEachFamily) {
  const auto L = lattice::Lattice::hexagon(5);
  solve::Problem pb(randomPositions(L, 11, 0.2));
  for (int r = 1; r <= 3; ++r) {
    terms::GeodesicTerm t(L, r, all(L, r), 1.3);
    // hexagon(5)'s interior vertices form hexagon(4): 3·4² − 3·4 + 1 = 37, each on one polyline
    // of family r: one block of one residual (eq. 10) per interior vertex, and one summand of
    // the normalized weight per residual (paper Fig. 11 caption).
    ASSERT_EQ(t.numBlocks(), 37);
    EXPECT_EQ(t.numResiduals(), 37);
    EXPECT_EQ(t.summands(), 37);
    for (unsigned seed : {1u, 2u, 3u})
      EXPECT_TRUE(test::jacobianMatches(t, randomized(pb.x(), seed, 0.15), 1e-6)) << "family " << r;
  }
  terms::GeodesicAllTerm all3(L, 1.3);
  EXPECT_EQ(all3.numBlocks(), 37);
  EXPECT_EQ(all3.numResiduals(), 3 * 37);
  EXPECT_EQ(all3.summands(), 3 * 37);
  for (unsigned seed : {4u, 5u})
    EXPECT_TRUE(test::jacobianMatches(all3, randomized(pb.x(), seed, 0.15), 1e-6));
}

TEST(GeodesicTerm, JacobianNearCollinearStaysFinite) {
  // A ring where e1 and e2 almost coincide: atan2 keeps ω accurate; the gradient stays finite.
  const auto L = lattice::Lattice::hexagon(2);
  solve::Problem pb(randomPositions(L, 3, 0.0));
  const int v = L.vertex(0, 0);
  const auto ring = L.ring(v);
  Eigen::VectorXd x = pb.x();
  x.segment<3>(3 * ring[1]) = x.segment<3>(3 * v) +
                              0.7 * (x.segment<3>(3 * ring[0]) - x.segment<3>(3 * v)) +
                              Eigen::Vector3d(1e-5, -1e-5, 1e-5);
  terms::GeodesicTerm t(L, 1, all(L, 1), 1.0);
  ASSERT_EQ(t.numBlocks(), 1);
  std::vector<double> r(1), J(21);
  t.evaluateBlock(0, x.data(), r.data(), J.data());
  for (double j : J) EXPECT_TRUE(std::isfinite(j));
  EXPECT_TRUE(test::jacobianMatches(t, toStd(x), 1e-4, 1e-8));
}

// A collapsed edge (a ring neighbour on top of the vertex, as a projection onto a surface's
// border can make): residual and Jacobian stay finite, so the solver never sees NaN.
TEST(GeodesicTerm, CollapsedEdgeStaysFinite) {
  const auto L = lattice::Lattice::hexagon(2);
  solve::Problem pb(randomPositions(L, 5, 0.0));
  const int v = L.vertex(0, 0);
  const auto ring = L.ring(v);
  for (int collapsed : {1, 2}) {
    Eigen::VectorXd x = pb.x();
    for (int k = 0; k < collapsed; ++k) x.segment<3>(3 * ring[k]) = x.segment<3>(3 * v);
    for (int family = 1; family <= 3; ++family) {
      terms::GeodesicTerm t(L, family, all(L, family), 1.0);
      std::vector<double> r(1), J(21);
      t.evaluateBlock(0, x.data(), r.data(), J.data());
      EXPECT_TRUE(std::isfinite(r[0]));
      for (double j : J) EXPECT_TRUE(std::isfinite(j)) << collapsed << " collapsed, L" << family;
    }
    terms::GeodesicAllTerm all3(L, 1.0);
    std::vector<double> r(3), J(63);
    all3.evaluateBlock(0, x.data(), r.data(), J.data());
    for (double j : J) EXPECT_TRUE(std::isfinite(j));
  }
}

TEST(GeodesicTerm, SelectionAndErrors) {
  const auto L = lattice::Lattice::hexagon(6);
  const auto sel = every(L, 2, 3, 1);
  int interior = 0;
  for (const auto* pl : sel)
    for (int v : pl->vertices) interior += L.isInterior(v) ? 1 : 0;
  terms::GeodesicTerm t(L, 2, sel, 1.0);
  EXPECT_EQ(t.numBlocks(), interior);
  EXPECT_LT(t.numBlocks(), terms::GeodesicTerm(L, 2, all(L, 2), 1.0).numBlocks());
  EXPECT_EQ(t.name(), "geodesic L2");
  for (int b = 0; b < t.numBlocks(); ++b) EXPECT_TRUE(L.isInterior(t.vertex(b)));
  EXPECT_THROW(terms::GeodesicTerm(L, 1, all(L, 2), 1.0), std::invalid_argument);
  EXPECT_THROW(terms::GeodesicTerm(L, 4, {}, 1.0), std::invalid_argument);
  EXPECT_THROW(terms::GeodesicTerm(L, 1, all(L, 1), 0.0), std::invalid_argument);
  EXPECT_THROW(terms::GeodesicAllTerm(L, -1.0), std::invalid_argument);
}

TEST(GeodesicTerm, PlanarLatticeOfFlatRegionIsGeodesic) {
  // An affine image of the regular lattice in a tilted plane: all polylines are straight.
  const auto L = lattice::Lattice::hexagon(6);
  Eigen::Matrix<double, 3, 2> A;
  A << 1.2, 0.3, -0.4, 0.9, 0.5, 0.7;
  Eigen::MatrixX3d V(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v)
    V.row(v) = (A * flatPoint(L.ij(v)) + Eigen::Vector3d(3.0, -1.0, 2.0)).transpose();
  solve::Problem pb(V);
  for (int r = 1; r <= 3; ++r)
    EXPECT_LT(maxAbsResidual(terms::GeodesicTerm(L, r, all(L, r), 1.0), pb.x().data()), 1e-12);
  EXPECT_LT(maxAbsResidual(terms::GeodesicAllTerm(L, 1.0), pb.x().data()), 1e-12);
  // Control: a curved, perturbed lattice is not geodesic.
  solve::Problem bent(randomPositions(L, 7, 0.1));
  EXPECT_GT(maxAbsResidual(terms::GeodesicTerm(L, 1, all(L, 1), 1.0), bent.x().data()), 1e-2);
}

TEST(GeodesicTerm, ResidualMatchesGeodesicCurvatureAndAllForm) {
  const auto L = lattice::Lattice::hexagon(5);
  const Eigen::MatrixX3d V = randomPositions(L, 21, 0.2);
  solve::Problem pb(V);
  const double e = 0.9;
  std::array<std::vector<double>, 3> res;  // per family, indexed by vertex
  for (int r = 1; r <= 3; ++r) {
    terms::GeodesicTerm t(L, r, all(L, r), e);
    res[r - 1].assign(L.numVertices(), std::nan(""));
    for (int b = 0; b < t.numBlocks(); ++b) {
      const int v = t.vertex(b);
      double g;
      t.evaluateBlock(b, pb.x().data(), &g, nullptr);
      res[r - 1][v] = g;
      // Eq. 10 with the ring angles of the test oracle (tests/oracles.h, Kahan's formula):
      // g·e = θ₊ − θ₋ with θ₊ = ω_r + ω_{r+1} + ω_{r+2}; and the reported κg is
      // |θ₊ − θ₋| / (|e_r| + |e_{r+3}|).
      const auto ring = L.ring(v);
      std::array<Eigen::Vector3d, 6> ed;
      for (int k = 0; k < 6; ++k) ed[k] = (V.row(ring[k]) - V.row(v)).transpose();
      double plus = 0.0, minus = 0.0;
      for (int k = 0; k < 3; ++k)
        plus += oracle::angle(ed[(r - 1 + k) % 6], ed[(r + k) % 6]),
            minus += oracle::angle(ed[(r + 2 + k) % 6], ed[(r + 3 + k) % 6]);
      EXPECT_NEAR(g * e, plus - minus, 1e-12);
      EXPECT_NEAR(analysis::geodesicCurvature(L, V, v, r), oracle::kappaG(ed, r), 1e-12);
    }
  }
  // (10) for family r is a signed sum of the three ω_i − ω_{i+3}: a1+a2+a3, a2+a3−a1, a3−a1−a2.
  terms::GeodesicAllTerm all3(L, e);
  for (int b = 0; b < all3.numBlocks(); ++b) {
    const int v = all3.vertex(b);
    double a[3];
    all3.evaluateBlock(b, pb.x().data(), a, nullptr);
    EXPECT_NEAR(res[0][v], a[0] + a[1] + a[2], 1e-12);
    EXPECT_NEAR(res[1][v], a[1] + a[2] - a[0], 1e-12);
    EXPECT_NEAR(res[2][v], a[2] - a[0] - a[1], 1e-12);
  }
}

TEST(GeodesicTerm, RolledCylinderIsGeodesicAndStaysPut) {
  const auto L = lattice::Lattice::hexagon(7);
  const Eigen::MatrixX3d V0 = rolledCylinder(L, 4.0, 0.3);
  solve::Problem pb(V0);
  const Eigen::VectorXd x0 = pb.x();
  const double e = 1.0;
  for (int r = 1; r <= 3; ++r) {
    pb.addTerm(std::make_unique<terms::GeodesicTerm>(L, r, all(L, r), e)).setNormalizedWeight(1.0);
    EXPECT_LT(maxAbsResidual(*pb.terms().back(), x0.data()), 1e-12) << "family " << r;
  }
  double kmax = 0.0;
  for (int v = 0; v < L.numVertices(); ++v)
    if (L.isInterior(v))
      for (int r = 1; r <= 3; ++r) kmax = std::max(kmax, analysis::geodesicCurvature(L, V0, v, r));
  EXPECT_LT(kmax, 1e-12);
  pb.addTerm(std::make_unique<AnchorTerm>(x0, L.numVertices())).setNormalizedWeight(1e-6);

  solve::Options opt;
  // From the geodesic web itself: nothing moves.
  solve::Summary s = solve::solveLevenbergMarquardt(pb, opt);
  ASSERT_TRUE(s.usable()) << s.message;
  EXPECT_LT((pb.x() - x0).lpNorm<Eigen::Infinity>(), 1e-10);

  // From a perturbed start the optimizer returns to it (the unique zero of the energy).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  for (int k = 0; k < pb.x().size(); ++k) pb.x()[k] += u(rng);
  const double before = (pb.x() - x0).lpNorm<Eigen::Infinity>();
  s = solve::solveLevenbergMarquardt(pb, opt);
  ASSERT_TRUE(s.usable()) << s.message;
  const double after = (pb.x() - x0).lpNorm<Eigen::Infinity>();
  EXPECT_LT(after, 1e-2 * before);
  std::cout << "[ geodesic ] rolled cylinder, " << L.numVertices() << " vertices: max |x - x0| "
            << before << " -> " << after << " in " << s.iterations << " iterations\n";
  for (int r = 0; r < 3; ++r) EXPECT_LT(maxAbsResidual(*pb.terms()[r], pb.x().data()), 1e-6);
}

TEST(CircularTerm, Jacobian) {
  const auto L = lattice::Lattice::hexagon(5);
  solve::Problem pb(randomPositions(L, 31, 0.1));
  terms::CircularTerm t(pb, every(L, 3, 2, 0), 0.8, "circular L3");
  ASSERT_GT(t.numCircles(), 1);
  EXPECT_EQ(t.numBlocks(), t.summands() + t.numCircles());
  // Random aux variables too: q off the unit sphere, b off the Pratt constraint.
  for (unsigned seed : {1u, 2u, 3u})
    EXPECT_TRUE(test::jacobianMatches(t, randomized(pb.x(), seed, 0.2), 1e-6));
  // The normalization blocks alone (quaternion and Pratt rows).
  std::vector<double> x = randomized(pb.x(), 9, 0.5);
  for (int b = t.summands(); b < t.numBlocks(); ++b) EXPECT_EQ(t.rows(b), 2);
  EXPECT_TRUE(test::jacobianMatches(t, x, 1e-6));
}

TEST(CircularTerm, ProjectKeepsTheCircle) {
  Chain ch(circlePoints({1, 2, 3}, {0.2, -0.3, 1.0}, 2.5, {0.1, 0.5, 0.9, 1.4, 2.0}));
  terms::CircularTerm t(ch.problem, {&ch.pl}, 1.0, "c");
  Eigen::VectorXd x = ch.problem.x();
  const lattice::Circle c0 = t.circle(0, x.data());
  const int f = t.firstVariable(0);
  x.segment<4>(f) *= 1.7;      // b scaled: same circle, Pratt violated
  x.segment<4>(f + 4) *= 0.6;  // q scaled: same rotation
  t.project(x.data());
  EXPECT_NEAR(x.segment<4>(f + 4).norm(), 1.0, 1e-14);
  const Eigen::Vector4d b = x.segment<4>(f);
  EXPECT_NEAR(b[1] * b[1] + b[2] * b[2] - 4 * b[0] * b[3], 1.0, 1e-13);
  const lattice::Circle c1 = t.circle(0, x.data());
  EXPECT_LT((c1.center - c0.center).norm(), 1e-12);
  EXPECT_NEAR(c1.radius, c0.radius, 1e-12);
  EXPECT_LT(maxAbsResidual(t, x.data()), 1e-12);
}

TEST(CircularTerm, InitializationReproducesCirclesAndLines) {
  const Eigen::Vector3d centre(10.0, -5.0, 7.0),
      axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const double radius = 3.0;
  // Uneven spacing on an arc of ~100°.
  Chain ch(circlePoints(centre, axis, radius, {0.2, 0.45, 0.6, 1.1, 1.3, 1.9}));
  terms::CircularTerm t(ch.problem, {&ch.pl}, 1.0, "circle");
  const lattice::Circle c = t.circle(0, ch.problem.x().data());
  EXPECT_LT((c.center - centre).norm(), 1e-9);
  EXPECT_NEAR(c.radius, radius, 1e-9);
  EXPECT_NEAR(std::abs(c.axis.dot(axis)), 1.0, 1e-12);
  EXPECT_LT(maxAbsResidual(t, ch.problem.x().data()), 1e-10);
  EXPECT_LT(analysis::circularityOf(pointsOf(ch.pl, ch.problem.x())), 1e-12);

  // A straight line is a circle with b0 = 0.
  const Eigen::Vector3d p0(4.0, 1.0, -2.0), dir = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  std::vector<Eigen::Vector3d> line;
  for (double s : {0.0, 0.7, 1.5, 2.0, 3.1}) line.push_back(p0 + s * dir);
  Chain straight(line);
  terms::CircularTerm ts(straight.problem, {&straight.pl}, 1.0, "line");
  const terms::CircleFit fit = ts.fit(0, straight.problem.x().data());
  EXPECT_LT(std::abs(fit.b[0]), 1e-12);
  const lattice::Circle cl = ts.circle(0, straight.problem.x().data());
  EXPECT_EQ(cl.radius, 0.0);
  EXPECT_NEAR(std::abs(cl.axis.dot(dir)), 1.0, 1e-12);
  EXPECT_LT((cl.center - p0 - (cl.center - p0).dot(dir) * dir).norm(), 1e-12);
  EXPECT_LT(maxAbsResidual(ts, straight.problem.x().data()), 1e-12);
  EXPECT_LT(analysis::circularityOf(line), 1e-12);

  // Fewer than 4 vertices: rejected.
  Chain three(circlePoints(centre, axis, radius, {0.0, 0.5, 1.0}));
  EXPECT_THROW(terms::CircularTerm(three.problem, {&three.pl}, 1.0, "c"), std::invalid_argument);
}

TEST(CircularTerm, CircularityOfKnownDeviations) {
  const Eigen::Vector3d centre(1.0, 2.0, 3.0), axis(0.0, 0.6, 0.8);
  const Eigen::Matrix3d F = frameOf(axis);
  const double r = 2.0, d = 1e-3;
  // Alternating ±d along the axis on a full circle: the LS plane is the circle's plane.
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 12; ++k) {
    const double a = 2.0 * kPi * k / 12;
    pts.push_back(centre + r * (std::cos(a) * F.col(0) + std::sin(a) * F.col(1)) +
                  (k % 2 ? d : -d) * F.col(2));
  }
  EXPECT_NEAR(analysis::circularityOf(pts), d, 1e-12);
  // Alternating ±d radially: deviation d up to O(d²/r).
  pts.clear();
  for (int k = 0; k < 12; ++k) {
    const double a = 2.0 * kPi * k / 12, rk = r + (k % 2 ? d : -d);
    pts.push_back(centre + rk * (std::cos(a) * F.col(0) + std::sin(a) * F.col(1)));
  }
  EXPECT_NEAR(analysis::circularityOf(pts), d, 10 * d * d / r);
  // A straight line with a symmetric zigzag of ±d (LS line = the centre line): at most d.
  pts.clear();
  const int s[8] = {1, -1, -1, 1, 1, -1, -1, 1};
  for (int k = 0; k < 8; ++k) pts.push_back(centre + (k - 3.5) * F.col(0) + s[k] * d * F.col(1));
  EXPECT_NEAR(analysis::circularityOf(pts), d, 1e-12);
  EXPECT_EQ(analysis::circularityOf({}), 0.0);
}

TEST(CircularTerm, OptimizationMakesNoisyPolylinesCircular) {
  // Closed L1 polylines of a noisy cylinder lattice and every 3rd L3 polyline of a noisy disk.
  for (int scenario = 0; scenario < 2; ++scenario) {
    const auto L = scenario == 0 ? lattice::Lattice::cylinder(16, 6) : lattice::Lattice::hexagon(6);
    Eigen::MatrixX3d V(L.numVertices(), 3);
    std::mt19937 rng(17 + scenario);
    std::uniform_real_distribution<double> u(-0.02, 0.02);
    for (int v = 0; v < L.numVertices(); ++v) {
      const auto ij = L.ij(v);
      if (scenario == 0) {
        const double a = 2.0 * kPi * (ij.j + 0.5 * ij.i) / 16;
        V.row(v) << 2.5 * std::cos(a) + u(rng), 2.5 * std::sin(a) + u(rng), 0.8 * ij.i + u(rng);
      } else {
        const Eigen::Vector2d q = flatPoint(ij);
        V.row(v) << q.x() + u(rng), q.y() + u(rng), 0.05 * q.squaredNorm() + u(rng);
      }
    }
    solve::Problem pb(V);
    const auto sel = scenario == 0 ? all(L, 1) : every(L, 3, 3, 0);
    auto& t = static_cast<terms::CircularTerm&>(
        pb.addTerm(std::make_unique<terms::CircularTerm>(pb, sel, 1.0, "circular")));
    t.setNormalizedWeight(1.0);
    const Eigen::VectorXd x0 = pb.x().head(3 * L.numVertices());
    pb.addTerm(std::make_unique<AnchorTerm>(x0, L.numVertices())).setNormalizedWeight(1e-6);
    double before = 0.0;
    for (const auto* pl : sel)
      before = std::max(before, analysis::circularityOf(pointsOf(*pl, pb.x())));
    ASSERT_GT(before, 5e-3);
    solve::Options opt;
    const solve::Summary s = solve::solveLevenbergMarquardt(pb, opt);
    ASSERT_TRUE(s.usable()) << s.message;
    double after = 0.0;
    for (const auto* pl : sel)
      after = std::max(after, analysis::circularityOf(pointsOf(*pl, pb.x())));
    EXPECT_LT(after, 1e-5 * before) << "scenario " << scenario << " before " << before;
    std::cout << "[ circular ] scenario " << scenario << ": " << t.numCircles()
              << " polylines, circularity " << before << " -> " << after << " in " << s.iterations
              << " iterations\n";
    // The fitted circles agree with the points.
    for (int k = 0; k < t.numCircles(); ++k) {
      const lattice::Circle c = t.circle(k, pb.x().data());
      ASSERT_GT(c.radius, 0.0);
      for (const auto& p : pointsOf(*sel[k], pb.x())) {
        EXPECT_NEAR(c.axis.dot(p - c.center), 0.0, 1e-5);
        EXPECT_NEAR((p - c.center).norm(), c.radius, 1e-5);
      }
    }
  }
}
