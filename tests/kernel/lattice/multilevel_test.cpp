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

// The coarse web of a map given in fine lattice coordinates: coarse vertex (i, j) at f(2i, 2j).
template <class F>
Eigen::MatrixX3d sampledOnCoarse(const Lattice& coarse, F f) {
  Eigen::MatrixX3d C(coarse.numVertices(), 3);
  for (int c = 0; c < coarse.numVertices(); ++c)
    C.row(c) = f(2.0 * coarse.ij(c).i, 2.0 * coarse.ij(c).j);
  return C;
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
    const Eigen::MatrixX3d C = sampledOnCoarse(*coarse, affine);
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
  const Eigen::MatrixX3d C = sampledOnCoarse(*coarse, affine);
  const Eigen::MatrixX3d P = lattice::prolongPositions(*coarse, C, fine);
  for (int v = 0; v < fine.numVertices(); ++v) {
    const IJ q = fine.ij(v);
    EXPECT_LT((P.row(v) - affine(q.i, q.j)).norm(), 1e-12)
        << "fine vertex (" << q.i << "," << q.j << ")";
  }
}

namespace {

// A cubic map of the lattice plane into space, in fine lattice coordinates.
Eigen::RowVector3d cubic(double i, double j) {
  return {0.3 * i - 0.1 * j + 0.02 * i * i * j - 0.01 * j * j * j,
          0.2 * j + 0.04 * i * j - 0.003 * i * i * i, 1.0 + 0.05 * i * i - 0.03 * j * j};
}
Eigen::RowVector3d quadratic(double i, double j) {
  return {0.3 * i - 0.1 * j + 0.02 * i * j, 0.2 * j + 0.04 * i * i - 0.01 * j * j,
          1.0 + 0.05 * i * i - 0.03 * j * j + 0.02 * i * j};
}

// Lattice steps from v to the nearest vertex missing from L (a border vertex has 1).
int stepsToOutside(const Lattice& L, int v) {
  std::vector<IJ> front{L.ij(v)};
  std::set<std::pair<int, int>> seen{{L.ij(v).i, L.ij(v).j}};
  for (int k = 1;; ++k) {
    std::vector<IJ> next;
    for (const IJ& p : front)
      for (const IJ& d : kRingSteps) {
        const IJ q{p.i + d.i, p.j + d.j};
        if (!seen.insert({q.i, q.j}).second) continue;
        if (L.vertex(q.i, q.j) < 0) return k;
        next.push_back(q);
      }
    front = std::move(next);
  }
}

}  // namespace

// The butterfly rule reproduces cubic polynomials on the regular lattice (Dyn, Levin, Gregory
// 1990): where its stencil (two coarse rings around the edge) lies in the coarse lattice, the
// prolongation of a sampled cubic map is that map at the fine vertices.
TEST(Multilevel, ProlongReproducesCubicMapsInside) {
  for (const Lattice& fine : {Lattice::hexagon(15), Lattice::parallelogram(21, 19)}) {
    const auto coarse = lattice::coarsen(fine);
    ASSERT_TRUE(coarse.has_value());
    const Eigen::MatrixX3d C = sampledOnCoarse(*coarse, cubic);
    const Eigen::MatrixX3d P = lattice::prolongPositions(*coarse, C, fine);
    int checked = 0;
    for (int v = 0; v < fine.numVertices(); ++v) {
      if (stepsToOutside(fine, v) <= 5) continue;  // the stencil reaches 5 fine steps out
      ++checked;
      const IJ q = fine.ij(v);
      EXPECT_LT((P.row(v) - cubic(q.i, q.j)).norm(), 1e-11) << q.i << "," << q.j;
    }
    EXPECT_GT(checked, 50);
  }
}

// Up to the border, where the stencil takes points extrapolated quadratically, a sampled
// quadratic map is reproduced at every fine vertex of the coarse lattice's triangles (the rest
// are extrapolated linearly, as before).
TEST(Multilevel, ProlongReproducesQuadraticMapsUpToTheBorder) {
  for (const Lattice& fine : {Lattice::hexagon(9), Lattice::parallelogram(13, 11), discLattice(),
                              Lattice::parallelogram(12, 10)}) {
    const auto coarse = lattice::coarsen(fine);
    ASSERT_TRUE(coarse.has_value());
    const Eigen::MatrixX3d C = sampledOnCoarse(*coarse, quadratic);
    const Eigen::MatrixX3d P = lattice::prolongPositions(*coarse, C, fine);
    std::set<std::pair<int, int>> onCoarse;
    for (const auto& t : coarse->triangles())
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          const IJ p = coarse->ij(t[a]), r = coarse->ij(t[b]);
          onCoarse.insert({p.i + r.i, p.j + r.j});  // vertices and edge midpoints, fine ij
        }
    int checked = 0;
    for (int v = 0; v < fine.numVertices(); ++v) {
      const IJ q = fine.ij(v);
      if (!onCoarse.count({q.i, q.j})) continue;
      ++checked;
      EXPECT_LT((P.row(v) - quadratic(q.i, q.j)).norm(), 1e-11) << q.i << "," << q.j;
    }
    EXPECT_GT(checked, 30);
  }
}

// On a curved surface the polylines of new vertices must not bend where two coarse triangles
// meet. The oracle is the closed-form surface sampled at the fine vertices: away from the border
// (4 fine steps) the prolonged web is within 1e-3 edge lengths of it and its geodesic curvature
// within a quarter of the surface's largest (measured: 0.15; the midpoint rule is off by 0.04 edge
// lengths, its κg by up to the largest: its polylines of midpoints bend at every coarse edge).
TEST(Multilevel, ProlongOfACurvedSurfaceKeepsItsGeodesicCurvature) {
  auto surface = [](double i, double j) {
    const double x = i + 0.5 * j, y = 0.8660254037844386 * j, R = 12.0;  // edge length 1
    return Eigen::RowVector3d(R * std::sin(x / R), y, R * std::cos(x / R) + 0.01 * y * y);
  };
  for (const Lattice& fine : {discLattice(), Lattice::hexagon(9), Lattice::parallelogram(13, 12)}) {
    const auto coarse = lattice::coarsen(fine);
    ASSERT_TRUE(coarse.has_value());
    const Eigen::MatrixX3d C = sampledOnCoarse(*coarse, surface);
    Eigen::MatrixX3d S(fine.numVertices(), 3);
    for (int v = 0; v < fine.numVertices(); ++v) S.row(v) = surface(fine.ij(v).i, fine.ij(v).j);
    const Eigen::MatrixX3d P = lattice::prolongPositions(*coarse, C, fine);
    ASSERT_TRUE(P.allFinite());
    double largest = 0.0;
    for (int v = 0; v < fine.numVertices(); ++v)
      if (fine.isInterior(v))
        for (int r = 1; r <= 3; ++r)
          largest = std::max(largest, hexweb::analysis::geodesicCurvature(fine, S, v, r));
    ASSERT_GT(largest, 1e-3);
    int checked = 0;
    for (int v = 0; v < fine.numVertices(); ++v) {
      if (stepsToOutside(fine, v) < 4) continue;
      ++checked;
      const IJ q = fine.ij(v);
      EXPECT_LT((P.row(v) - S.row(v)).norm(), 1e-3) << q.i << "," << q.j;
      for (int r = 1; r <= 3; ++r)
        EXPECT_LT(std::abs(hexweb::analysis::geodesicCurvature(fine, P, v, r) -
                           hexweb::analysis::geodesicCurvature(fine, S, v, r)),
                  0.25 * largest)
            << q.i << "," << q.j << " family " << r;
    }
    EXPECT_GT(checked, 20);
  }
}

// On a cylinder lattice the butterfly stencil wraps around the seam (j periodic): prolongation
// of a sampled round cylinder matches the sampled surface at the seam as everywhere else.
TEST(Multilevel, ProlongOnACylinderLatticeWrapsTheStencil) {
  const int around = 24;
  const Lattice fine = Lattice::cylinder(around, 13);
  const auto coarse = lattice::coarsen(fine);
  ASSERT_TRUE(coarse.has_value());
  const double R = around / (2.0 * M_PI);  // edge length about 1
  auto surface = [&](double i, double j) {
    const double a = 2.0 * M_PI * (j + 0.5 * i) / around;
    return Eigen::RowVector3d(R * std::cos(a), R * std::sin(a), 0.8660254037844386 * i);
  };
  const Eigen::MatrixX3d C = sampledOnCoarse(*coarse, surface);
  const Eigen::MatrixX3d P = lattice::prolongPositions(*coarse, C, fine);
  // 15 degrees per fine edge: the midpoint rule would be off by the sagitta, 0.13.
  double atSeam = 0.0, elsewhere = 0.0;
  int seam = 0;
  for (int v = 0; v < fine.numVertices(); ++v) {
    const IJ q = fine.ij(v);
    if (q.i < 3 || q.i > 9) continue;  // the stencil stays on the coarse rows
    const double e = (P.row(v) - surface(q.i, q.j)).norm();
    EXPECT_LT(e, 0.01) << q.i << "," << q.j;
    if (q.j <= 1 || q.j >= around - 2) {
      ++seam;
      atSeam = std::max(atSeam, e);
    } else {
      elsewhere = std::max(elsewhere, e);
    }
  }
  EXPECT_GT(seam, 10);
  EXPECT_LT(atSeam, elsewhere + 1e-12);
}
