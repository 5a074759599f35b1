// Coarse lattices and restriction/prolongation for nested iteration (kernel/lattice/multilevel).
#include "kernel/lattice/multilevel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "kernel/analysis/quality.h"
#include "kernel/lattice/footprint.h"

using hexweb::lattice::IJ;
using hexweb::lattice::kRingSteps;
using hexweb::lattice::Lattice;
namespace lattice = hexweb::lattice;

namespace {

std::set<std::pair<int, int>> ijSet(const Lattice& L) {
  std::set<std::pair<int, int>> s;
  for (const IJ& q : L.ijs()) s.insert({q.i, q.j});
  return s;
}

// A footprint-like lattice: the points of the regular lattice inside a disc, plus a few
// stragglers whose even points belong to no coarse triangle.
Lattice discLattice() {
  std::vector<IJ> pts;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j)
      if (lattice::latticePoint({i, j}, 1.0).norm() <= 8.3) pts.push_back({i, j});
  // A spike of fine triangles along j = 0 whose even points (10,0), (12,0) span no coarse
  // triangle.
  for (int i = 8; i <= 12; ++i) pts.push_back({i, 0});
  for (int i = 8; i <= 11; ++i) pts.push_back({i, 1});
  return Lattice::fromPoints(pts);
}

// The even points of L as (i/2, j/2) that are a vertex of a coarse triangle, i.e. of one of
// the six coarse triangles around them whose other two vertices are even points of L too.
std::set<std::pair<int, int>> expectedCoarse(const Lattice& L) {
  std::set<std::pair<int, int>> even, out;
  for (const IJ& q : L.ijs())
    if (q.i % 2 == 0 && q.j % 2 == 0) even.insert({q.i / 2, q.j / 2});
  for (const auto& [a, b] : even)
    for (int k = 0; k < 6; ++k) {
      const IJ d1 = kRingSteps[k], d2 = kRingSteps[(k + 1) % 6];
      if (even.count({a + d1.i, b + d1.j}) && even.count({a + d2.i, b + d2.j})) {
        out.insert({a, b});
        break;
      }
    }
  return out;
}

// Vertices (as ij) of all parts of the polylines of `family` with index `index`, in order.
std::vector<std::pair<int, int>> lineIJ(const Lattice& L, int family, int index) {
  std::vector<std::pair<int, int>> out;
  for (const auto& pl : L.polylines(family))
    if (pl.index == index)
      for (int v : pl.vertices) out.push_back({L.ij(v).i, L.ij(v).j});
  return out;
}

void expectEvenPointsAndPolylines(const Lattice& fine) {
  const auto coarse = lattice::coarsen(fine);
  ASSERT_TRUE(coarse.has_value());
  const auto expected = expectedCoarse(fine);
  EXPECT_EQ(coarse->numVertices(), static_cast<int>(expected.size()));
  EXPECT_EQ(ijSet(*coarse), expected);
  EXPECT_GT(coarse->numInterior(), 0);
  for (int r = 1; r <= 3; ++r) {
    std::set<int> indices;
    for (const auto& pl : coarse->polylines(r)) indices.insert(pl.index);
    for (const auto& pl : fine.polylines(r))
      if (pl.index % 2 == 0) indices.insert(pl.index / 2);
    for (int c : indices) {
      // The fine line of index 2c restricted to even points that the coarse lattice kept.
      std::vector<std::pair<int, int>> want;
      for (const auto& [i, j] : lineIJ(fine, r, 2 * c))
        if (i % 2 == 0 && j % 2 == 0 && expected.count({i / 2, j / 2})) want.push_back({i, j});
      std::vector<std::pair<int, int>> got;
      for (const auto& [a, b] : lineIJ(*coarse, r, c)) got.push_back({2 * a, 2 * b});
      if (want.size() < 2) {
        // Polylines need two vertices; a lone point is no polyline.
        EXPECT_LE(got.size(), 1u) << "family " << r << " index " << c;
        continue;
      }
      EXPECT_EQ(got, want) << "family " << r << " coarse index " << c;
    }
  }
}

Eigen::MatrixX3d randomPositions(const Lattice& L, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixX3d V(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v) V.row(v) << u(rng), u(rng), u(rng);
  return V;
}

// An affine map of the lattice plane into space, in fine lattice coordinates.
Eigen::RowVector3d affine(double i, double j) {
  return Eigen::RowVector3d(0.7 * i + 0.3 * j + 1.5, -0.2 * i + 0.9 * j - 2.0,
                            0.4 * i - 0.25 * j + 0.125);
}

}  // namespace

TEST(Multilevel, CoarsenParallelogramKeepsEvenPoints) {
  const Lattice fine = Lattice::parallelogram(9, 7);
  const auto coarse = lattice::coarsen(fine);
  ASSERT_TRUE(coarse.has_value());
  EXPECT_EQ(coarse->numVertices(), 5 * 4);
  EXPECT_EQ(ijSet(*coarse), ijSet(Lattice::parallelogram(5, 4)));
  expectEvenPointsAndPolylines(fine);
  expectEvenPointsAndPolylines(Lattice::parallelogram(12, 10));
}

TEST(Multilevel, CoarsenHexagonKeepsEvenPoints) {
  const Lattice fine = Lattice::hexagon(7);  // |i|,|j|,|i+j| <= 6
  const auto coarse = lattice::coarsen(fine);
  ASSERT_TRUE(coarse.has_value());
  EXPECT_EQ(coarse->numVertices(), 37);  // hexagon(4)
  EXPECT_EQ(ijSet(*coarse), ijSet(Lattice::hexagon(4)));
  expectEvenPointsAndPolylines(fine);
  expectEvenPointsAndPolylines(Lattice::hexagon(8));
}

TEST(Multilevel, CoarsenFootprintKeepsEvenPointsOfCoarseTriangles) {
  const Lattice fine = discLattice();
  // The disc has even points on its rim that belong to no coarse triangle: they must go.
  int evenPoints = 0;
  for (const IJ& q : fine.ijs()) evenPoints += q.i % 2 == 0 && q.j % 2 == 0;
  EXPECT_GT(evenPoints, static_cast<int>(expectedCoarse(fine).size()));
  expectEvenPointsAndPolylines(fine);
  // A footprint with a gap (lines split into parts).
  std::vector<IJ> pts;
  for (int i = 0; i < 17; ++i)
    for (int j = 0; j < 13; ++j)
      if (!(i >= 6 && i <= 10 && j >= 4 && j <= 8)) pts.push_back({i, j});
  expectEvenPointsAndPolylines(Lattice::fromPoints(pts));
}

TEST(Multilevel, ProlongOfRestrictionKeepsEvenVertices) {
  for (const Lattice& fine : {Lattice::parallelogram(11, 8), Lattice::hexagon(8), discLattice(),
                              Lattice::cylinder(16, 9)}) {
    const auto coarse = lattice::coarsen(fine);
    ASSERT_TRUE(coarse.has_value());
    const Eigen::MatrixX3d V = randomPositions(fine, 7);
    const Eigen::MatrixX3d C = lattice::restrictPositions(fine, V, *coarse);
    ASSERT_EQ(C.rows(), coarse->numVertices());
    for (int c = 0; c < coarse->numVertices(); ++c) {
      const IJ q = coarse->ij(c);
      EXPECT_EQ(C.row(c), V.row(fine.vertex(2 * q.i, 2 * q.j))) << q.i << "," << q.j;
    }
    const Eigen::MatrixX3d P = lattice::prolongPositions(*coarse, C, fine);
    ASSERT_EQ(P.rows(), fine.numVertices());
    EXPECT_TRUE(P.allFinite());
    for (int c = 0; c < coarse->numVertices(); ++c) {
      const IJ q = coarse->ij(c);
      const int f = fine.vertex(2 * q.i, 2 * q.j);
      EXPECT_EQ(P.row(f), V.row(f)) << q.i << "," << q.j;
    }
  }
}

TEST(Multilevel, ProlongReproducesAffineMapsEverywhere) {
  std::vector<IJ> gap;
  for (int i = 0; i < 17; ++i)
    for (int j = 0; j < 13; ++j)
      if (!(i >= 6 && i <= 10 && j >= 4 && j <= 8)) gap.push_back({i, j});
  // Even sizes leave a last row/column to extrapolate; the hexagon of side 8 a rim.
  for (const Lattice& fine :
       {Lattice::parallelogram(9, 7), Lattice::parallelogram(10, 8), Lattice::hexagon(7),
        Lattice::hexagon(8), discLattice(), Lattice::fromPoints(gap)}) {
    const auto coarse = lattice::coarsen(fine);
    ASSERT_TRUE(coarse.has_value());
    Eigen::MatrixX3d C(coarse->numVertices(), 3);
    for (int c = 0; c < coarse->numVertices(); ++c)
      C.row(c) = affine(2.0 * coarse->ij(c).i, 2.0 * coarse->ij(c).j);
    const Eigen::MatrixX3d P = lattice::prolongPositions(*coarse, C, fine);
    ASSERT_EQ(P.rows(), fine.numVertices());
    for (int v = 0; v < fine.numVertices(); ++v) {
      const IJ q = fine.ij(v);
      EXPECT_LT((P.row(v) - affine(q.i, q.j)).norm(), 1e-12)
          << "fine vertex (" << q.i << "," << q.j << ") of " << fine.numVertices();
    }
  }
}

TEST(Multilevel, ProlongOfFlatLatticeIsGeodesic) {
  for (const Lattice& fine : {Lattice::hexagon(9), Lattice::parallelogram(12, 11), discLattice()}) {
    const auto coarse = lattice::coarsen(fine);
    ASSERT_TRUE(coarse.has_value());
    // A regular coarse lattice in a tilted plane.
    Eigen::MatrixX3d C(coarse->numVertices(), 3);
    for (int c = 0; c < coarse->numVertices(); ++c) {
      const Eigen::Vector2d p = lattice::latticePoint(coarse->ij(c), 2.0);
      C.row(c) << p.x(), 0.8 * p.y(), 0.6 * p.y();
    }
    const Eigen::MatrixX3d P = lattice::prolongPositions(*coarse, C, fine);
    int interior = 0;
    for (int v = 0; v < fine.numVertices(); ++v) {
      if (!fine.isInterior(v)) continue;
      ++interior;
      for (int r = 1; r <= 3; ++r)
        EXPECT_NEAR(hexweb::analysis::geodesicCurvature(fine, P, v, r), 0.0, 1e-9)
            << "vertex (" << fine.ij(v).i << "," << fine.ij(v).j << ") family " << r;
    }
    EXPECT_GT(interior, 0);
  }
}

TEST(Multilevel, CoarsenCylinder) {
  const auto coarse = lattice::coarsen(Lattice::cylinder(16, 9));
  ASSERT_TRUE(coarse.has_value());
  EXPECT_TRUE(coarse->periodic());
  EXPECT_EQ(coarse->period(), 8);
  const Lattice want = Lattice::cylinder(8, 5);
  EXPECT_EQ(coarse->numVertices(), want.numVertices());
  EXPECT_EQ(ijSet(*coarse), ijSet(want));
  EXPECT_EQ(coarse->triangles().size(), want.triangles().size());
  // Even rows count: the top row (odd i) has no coarse counterpart.
  const auto c2 = lattice::coarsen(Lattice::cylinder(16, 8));
  ASSERT_TRUE(c2.has_value());
  EXPECT_EQ(ijSet(*c2), ijSet(Lattice::cylinder(8, 4)));
  // Odd period: no coarse cylinder.
  EXPECT_FALSE(lattice::coarsen(Lattice::cylinder(15, 9)).has_value());
}

TEST(Multilevel, CoarsenWithoutInteriorVertexIsNothing) {
  EXPECT_FALSE(lattice::coarsen(Lattice::parallelogram(4, 4)).has_value());  // 2x2 coarse
  EXPECT_FALSE(lattice::coarsen(Lattice::hexagon(2)).has_value());           // a single point
  EXPECT_FALSE(lattice::coarsen(Lattice::cylinder(16, 3)).has_value());      // 2 coarse rows
  EXPECT_TRUE(lattice::coarsen(Lattice::parallelogram(5, 5)).has_value());   // 3x3 coarse
}

// A footprint with a one-point hole: the fine vertices near it are still on lattice lines
// through filled vertices (filled one pass later), so linear extrapolation reproduces an affine
// map there too; averaging the filled neighbours instead puts them off by about an edge.
TEST(Multilevel, ProlongNextToAOnePointHoleIsAffine) {
  std::vector<IJ> pts;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      if (!(i == 7 && j == 7)) pts.push_back({i, j});
  const Lattice fine = Lattice::fromPoints(pts);
  const auto coarse = lattice::coarsen(fine);
  ASSERT_TRUE(coarse.has_value());
  EXPECT_EQ(ijSet(*coarse), ijSet(Lattice::parallelogram(5, 5)));
  Eigen::MatrixX3d C(coarse->numVertices(), 3);
  for (int c = 0; c < coarse->numVertices(); ++c)
    C.row(c) = affine(2.0 * coarse->ij(c).i, 2.0 * coarse->ij(c).j);
  const Eigen::MatrixX3d P = lattice::prolongPositions(*coarse, C, fine);
  for (int v = 0; v < fine.numVertices(); ++v) {
    const IJ q = fine.ij(v);
    EXPECT_LT((P.row(v) - affine(q.i, q.j)).norm(), 1e-12)
        << "fine vertex (" << q.i << "," << q.j << ")";
  }
}
