// The paper's f_bdry on the web (CurveOnWebTerm): point-to-plane distance of curve samples to
// their closest point on the web, with in-plane rows where that point is on the web's border.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "kernel/lattice/lattice.h"
#include "kernel/lattice/web.h"
#include "kernel/reference/guided_sweep.h"
#include "kernel/reference/surface.h"
#include "kernel/terms/proximity.h"
#include "tests/kernel/jacobian_check.h"

using namespace hexweb;

namespace {

// Regular lattice positions (edge 1) in the plane z = 0, optionally bent and perturbed.
Eigen::MatrixX3d webPositions(const lattice::Lattice& L, double bend, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-noise, noise);
  Eigen::MatrixX3d V(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v) {
    const double x = L.ij(v).i + 0.5 * L.ij(v).j, y = 0.8660254037844386 * L.ij(v).j;
    V.row(v) << x + u(rng), y + u(rng), bend * (x * x - 0.5 * y * y) + u(rng);
  }
  return V;
}

std::vector<double> flat(const Eigen::MatrixX3d& V) {
  std::vector<double> x(3 * V.rows());
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    for (int c = 0; c < 3; ++c) x[3 * v + c] = V(v, c);
  return x;
}

// The samples of the tests on a 7x7 parallelogram (x in [0, 9], y in [0, 5.2] when flat).
std::vector<Eigen::Vector3d> testSamples() {
  return {
      {4.1, 2.3, 0.4},                 // 0: interior, above a triangle
      {-1.0, 2.0, 0.3},                // 1: past the i = 0 border: closest point on a border edge
      {-1.0, -1.0, 0.2},               // 2: past the corner (0,0): closest point a border vertex
      {4.5, 2.598076211353316, -0.7},  // 3: above the interior vertex (3,3)
      {4.75, -0.8, 0.1},               // 4: past the j = 0 border
      {6.0, 3.0, 0.05},                // 5: interior
  };
}

void expectPairsCover(const solve::Term& t) {
  std::vector<std::pair<int, int>> pairs;
  t.potentialPairs(pairs);
  std::set<std::pair<int, int>> have;
  for (const auto& [a, b] : pairs) have.insert(std::minmax(a, b));
  for (int b = 0; b < t.numBlocks(); ++b)
    for (int k = 0; k < t.numCols(b); ++k)
      for (int k2 = 0; k2 < t.numCols(b); ++k2) {
        const int c1 = t.cols(b)[k], c2 = t.cols(b)[k2];
        if (c1 < c2) {
          EXPECT_TRUE(have.count({c1, c2}))
              << t.name() << " block " << b << ": pair (" << c1 << "," << c2 << ") missing";
        }
      }
}

}  // namespace

TEST(CurveOnWeb, BlocksAndName) {
  const auto L = lattice::Lattice::parallelogram(7, 7);
  terms::CurveOnWebTerm t(lattice::triangleMatrix(L), testSamples());
  EXPECT_EQ(t.name(), "boundary");
  EXPECT_TRUE(t.dynamic());
  ASSERT_EQ(t.numBlocks(), 6);
  for (int b = 0; b < t.numBlocks(); ++b) {
    EXPECT_EQ(t.rows(b), 3);
    EXPECT_EQ(t.numCols(b), 9);
  }
  EXPECT_EQ(t.numResiduals(), 18);
  terms::CurveOnWebTerm named(lattice::triangleMatrix(L), testSamples(), "proximity");
  EXPECT_EQ(named.name(), "proximity");
  EXPECT_THROW(terms::CurveOnWebTerm(Eigen::MatrixX3i(0, 3), testSamples()), std::invalid_argument);
}

TEST(CurveOnWeb, FlatWebResidualsAreSignedDistances) {
  const auto L = lattice::Lattice::parallelogram(7, 7);
  const Eigen::MatrixX3d V = webPositions(L, 0.0, 0.0, 1);
  const std::vector<double> x = flat(V);
  const auto samples = testSamples();
  terms::CurveOnWebTerm t(lattice::triangleMatrix(L), samples);
  t.update(x.data());
  reference::TriangleMeshIndex index;
  index.build(V, lattice::triangleMatrix(L));
  std::vector<double> r(3);
  for (int b = 0; b < t.numBlocks(); ++b) {
    t.evaluateBlock(b, x.data(), r.data(), nullptr);
    const Eigen::Vector3d rv(r[0], r[1], r[2]);
    const auto cp = index.closest(samples[b]);
    // The triangles run counter-clockwise in the xy plane: normal +z.
    EXPECT_NEAR(cp.normal.z(), 1.0, 1e-12);
    const bool interior = b == 0 || b == 3 || b == 5;
    if (interior) {
      // n·(p − x) with p the foot straight below/above x.
      EXPECT_NEAR(r[0], -samples[b].z(), 1e-12) << "sample " << b;
      EXPECT_EQ(r[1], 0.0) << "sample " << b << ": in-plane row of an interior point";
      EXPECT_EQ(r[2], 0.0) << "sample " << b << ": in-plane row of an interior point";
    } else {
      // On the border: the normal row is the height, and the three rows (orthonormal
      // directions) have the full distance to the closest point.
      EXPECT_NEAR(r[0], -samples[b].z(), 1e-12) << "sample " << b;
      EXPECT_NEAR(rv.norm(), cp.distance, 1e-12) << "sample " << b;
      EXPECT_GT(std::hypot(r[1], r[2]), 0.5) << "sample " << b << ": in-plane rows inactive";
    }
  }
}

TEST(CurveOnWeb, ResidualIsTangentPlaneDistanceOnCurvedWeb) {
  const auto L = lattice::Lattice::parallelogram(7, 7);
  const Eigen::MatrixX3d V = webPositions(L, 0.04, 0.1, 3);
  const std::vector<double> x = flat(V);
  const auto samples = testSamples();
  terms::CurveOnWebTerm t(lattice::triangleMatrix(L), samples);
  t.update(x.data());
  reference::TriangleMeshIndex index;
  index.build(V, lattice::triangleMatrix(L));
  std::vector<double> r(3);
  for (int b : {0, 5}) {
    const auto cp = index.closest(samples[b]);
    t.evaluateBlock(b, x.data(), r.data(), nullptr);
    EXPECT_NEAR(r[0], cp.normal.dot(cp.point - samples[b]), 1e-12) << "sample " << b;
    EXPECT_NEAR(std::abs(r[0]), cp.distance, 1e-12) << "sample " << b;
    EXPECT_EQ(r[1], 0.0);
    EXPECT_EQ(r[2], 0.0);
  }
  // The columns are the closest triangle's vertices.
  for (int b = 0; b < t.numBlocks(); ++b) {
    const auto cp = index.closest(samples[b]);
    std::set<int> want, got;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) want.insert(3 * L.triangles()[cp.triangle][k] + c);
    for (int k = 0; k < 9; ++k) got.insert(t.cols(b)[k]);
    EXPECT_EQ(got, want) << "sample " << b;
  }
}

TEST(CurveOnWeb, JacobianMatchesFiniteDifferences) {
  const auto L = lattice::Lattice::parallelogram(7, 7);
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    const Eigen::MatrixX3d V = webPositions(L, 0.03 * seed, 0.15, seed);
    const std::vector<double> x = flat(V);
    terms::CurveOnWebTerm t(lattice::triangleMatrix(L), testSamples());
    // Closest points and their directions fixed at the configuration, as the solver does.
    t.update(x.data());
    EXPECT_TRUE(test::jacobianMatches(t, x, 1e-7)) << "seed " << seed;
    // The in-plane rows are active exactly for the samples off the web.
    std::vector<double> r(3), J(27, std::nan(""));
    int border = 0, interior = 0;
    for (int b = 0; b < t.numBlocks(); ++b) {
      t.evaluateBlock(b, x.data(), r.data(), J.data());
      double inPlane = 0.0;
      for (int k = 9; k < 27; ++k) inPlane += std::abs(J[k]);
      if (b == 1 || b == 2 || b == 4) {
        EXPECT_GT(inPlane, 0.1) << "seed " << seed << " sample " << b;
        ++border;
      } else if (b == 0 || b == 5) {
        EXPECT_EQ(inPlane, 0.0) << "seed " << seed << " sample " << b;
        ++interior;
      }
    }
    EXPECT_EQ(border, 3);
    EXPECT_EQ(interior, 2);
  }
}

TEST(CurveOnWeb, PotentialPairsCoverEveryBlock) {
  const auto L = lattice::Lattice::hexagon(5);
  Eigen::MatrixX3d V(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v)
    V.row(v) << L.ij(v).i + 0.5 * L.ij(v).j, 0.866 * L.ij(v).j, 0.1 * L.ij(v).i;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  std::vector<Eigen::Vector3d> samples;
  for (int k = 0; k < 200; ++k) samples.emplace_back(u(rng), u(rng), 0.2 * u(rng));
  terms::CurveOnWebTerm t(lattice::triangleMatrix(L), samples);
  expectPairsCover(t);  // before the first update (blocks on triangle 0)
  const std::vector<double> x = flat(V);
  t.update(x.data());
  std::set<int> columns;
  for (int b = 0; b < t.numBlocks(); ++b)
    for (int k = 0; k < 9; ++k) columns.insert(t.cols(b)[k]);
  EXPECT_GT(columns.size(), 30u);  // the samples went to many triangles
  expectPairsCover(t);
}

// The guide term of a web evolution (paper Fig. 15: CurveOnWebTerm with the samples of the guide
// curves, the on-web boundary idea applied inside): on a cylinder lattice swept from a circle
// along two guides leaning in, perturbed so that the guides are off the web, the Jacobian of
// the whole term matches finite differences, and the guides' top ends (at the web's last rim)
// get the in-plane rows of the border while their middles do not.
TEST(CurveOnWeb, GuideTermOnAnEvolutionMatchesFiniteDifferences) {
  std::vector<Eigen::Vector3d> circle, ga, gb;
  for (int k = 0; k < 400; ++k) {
    const double a = 2.0 * M_PI * k / 400;
    circle.emplace_back(10.0 * std::cos(a), 10.0 * std::sin(a), 0.0);
  }
  for (int k = 0; k <= 40; ++k) {
    const double t = k / 40.0, r = 10.0 - 2.0 * std::sin(M_PI * t);
    ga.emplace_back(r, 0.3 * t * t, 8.0 * t);
    gb.emplace_back(-r, -0.3 * t * t, 8.0 * t);
  }
  const reference::BoundaryCurve base(circle, true), guideA(ga, false), guideB(gb, false);
  const reference::GuidedSweep sweep(base, {&guideA, &guideB});
  const int around = 24, rows = 9;
  const auto L = lattice::Lattice::cylinder(around, rows);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  Eigen::MatrixX3d V(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v) {
    const auto p = L.ij(v);
    V.row(v) = (sweep.point((p.j + 0.5 * p.i) / around, static_cast<double>(p.i) / (rows - 1)) +
                Eigen::Vector3d(u(rng), u(rng), u(rng)))
                   .transpose();
  }
  std::vector<Eigen::Vector3d> samples;
  for (int g = 0; g < 2; ++g) {
    const reference::BoundaryCurve part(sweep.guidePart(g), false);
    for (const auto& s : part.sampleUniform(30)) samples.push_back(s);
  }
  terms::CurveOnWebTerm t(lattice::triangleMatrix(L), samples, "guides");
  const std::vector<double> x = flat(V);
  t.update(x.data());
  EXPECT_TRUE(test::jacobianMatches(t, x, 1e-7));
  expectPairsCover(t);
  // Sample 29 of each guide is its top end, on the last rim; sample 15 is half way up.
  std::vector<double> r(3), J(27);
  auto inPlane = [&](int b) {
    t.evaluateBlock(b, x.data(), r.data(), J.data());
    double m = 0.0;
    for (int k = 9; k < 27; ++k) m += std::abs(J[k]);
    return m;
  };
  for (int g = 0; g < 2; ++g) {
    EXPECT_GT(inPlane(30 * g + 29), 0.1) << "guide " << g << " top";
    EXPECT_EQ(inPlane(30 * g + 15), 0.0) << "guide " << g << " middle";
  }
}
