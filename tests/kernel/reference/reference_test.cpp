// kernel/reference: closest points and line hits against brute force, sampling, boundary loops,
// boundary curves.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <BRepPrimAPI_MakeBox.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <BVH_Tools.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <algorithm>
#include <cmath>
#include <random>

#include "kernel/reference/bvh_detail.h"
#include "kernel/reference/surface.h"

namespace hexweb::reference {
namespace {

using Eigen::MatrixX3d;
using Eigen::MatrixX3i;
using Eigen::Vector3d;

// Random triangle soup in the unit cube with triangles of mixed sizes.
void randomSoup(int n, unsigned seed, MatrixX3d& V, MatrixX3i& F) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  V.resize(3 * n, 3);
  F.resize(n, 3);
  for (int t = 0; t < n; ++t) {
    const Vector3d c(u(rng), u(rng), u(rng));
    const double size = t % 10 == 0 ? 0.3 : 0.05;
    for (int k = 0; k < 3; ++k) {
      V.row(3 * t + k) =
          (c + size * Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5)).transpose();
      F(t, k) = 3 * t + k;
    }
  }
}

// (n+1) x (m+1) grid over [0, n h] x [0, m h] with height z(x, y), counter-clockwise from above.
void gridMesh(int n, int m, double h, double (*z)(double, double), MatrixX3d& V, MatrixX3i& F) {
  V.resize((n + 1) * (m + 1), 3);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= m; ++j) V.row(i * (m + 1) + j) << i * h, j * h, z(i * h, j * h);
  F.resize(2 * n * m, 3);
  int t = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const int a = i * (m + 1) + j, b = (i + 1) * (m + 1) + j;
      F.row(t++) << a, b, b + 1;
      F.row(t++) << a, b + 1, a + 1;
    }
}

double bumpy(double x, double y) { return 0.2 * std::sin(3 * x) * std::cos(2 * y); }
double flat(double, double) { return 0.0; }

TEST(TriangleMeshIndex, ClosestMatchesBruteForce) {
  for (unsigned seed : {1u, 2u, 3u}) {
    MatrixX3d V;
    MatrixX3i F;
    randomSoup(seed == 1 ? 50 : 800, seed, V, F);
    TriangleMeshIndex index;
    index.build(V, F);
    std::mt19937 rng(100 + seed);
    std::uniform_real_distribution<double> u(-0.5, 1.5);
    for (int q = 0; q < 1000; ++q) {
      const Vector3d p(u(rng), u(rng), u(rng));
      double best = std::numeric_limits<double>::infinity();
      for (int t = 0; t < F.rows(); ++t) {
        // OCCT's own point-triangle distance as the independent reference.
        const BVH_Vec3d P(p.x(), p.y(), p.z());
        auto v = [&](int k) { return BVH_Vec3d(V(F(t, k), 0), V(F(t, k), 1), V(F(t, k), 2)); };
        best =
            std::min(best, BVH_Tools<double, 3>::PointTriangleSquareDistance(P, v(0), v(1), v(2)));
      }
      const ClosestPoint c = index.closest(p);
      ASSERT_NEAR(c.distance, std::sqrt(best), 1e-12) << "seed " << seed << " query " << q;
      ASSERT_NEAR((c.point - p).norm(), c.distance, 1e-12);
      const Vector3d onTri = c.bary[0] * V.row(F(c.triangle, 0)).transpose() +
                             c.bary[1] * V.row(F(c.triangle, 1)).transpose() +
                             c.bary[2] * V.row(F(c.triangle, 2)).transpose();
      ASSERT_LT((onTri - c.point).norm(), 1e-12);
      ASSERT_GE(c.bary.minCoeff(), -1e-12);
      ASSERT_NEAR(c.bary.sum(), 1.0, 1e-12);
      ASSERT_NEAR(c.normal.norm(), 1.0, 1e-12);
    }
  }
}

TEST(TriangleMeshIndex, ClosestOnGridEqualsBruteForceExactly) {
  MatrixX3d V;
  MatrixX3i F;
  gridMesh(40, 30, 0.1, bumpy, V, F);
  TriangleMeshIndex index;
  index.build(V, F);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 5.0);
  for (int q = 0; q < 500; ++q) {
    const Vector3d p(u(rng), u(rng), 0.5 * u(rng) - 1.0);
    double best = std::numeric_limits<double>::infinity();
    for (int t = 0; t < F.rows(); ++t)
      best = std::min(
          best, detail::closestPointOnTriangle(p, V.row(F(t, 0)), V.row(F(t, 1)), V.row(F(t, 2)))
                    .squaredDistance);
    EXPECT_NEAR(index.closest(p).distance, std::sqrt(best), 1e-12);
  }
}

TEST(TriangleMeshIndex, RefitAfterMotionStaysExact) {
  MatrixX3d V;
  MatrixX3i F;
  gridMesh(30, 30, 0.1, bumpy, V, F);
  TriangleMeshIndex index;
  index.build(V, F);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double amplitude : {0.01, 0.3}) {
    MatrixX3d W = V;
    for (Eigen::Index i = 0; i < W.rows(); ++i)
      W.row(i) += amplitude * Eigen::RowVector3d(u(rng), u(rng), u(rng));
    index.refit(W);
    for (int q = 0; q < 300; ++q) {
      const Vector3d p(1.5 + 2 * u(rng), 1.5 + 2 * u(rng), u(rng));
      double best = std::numeric_limits<double>::infinity();
      for (int t = 0; t < F.rows(); ++t)
        best = std::min(
            best, detail::closestPointOnTriangle(p, W.row(F(t, 0)), W.row(F(t, 1)), W.row(F(t, 2)))
                      .squaredDistance);
      ASSERT_NEAR(index.closest(p).distance, std::sqrt(best), 1e-12) << amplitude;
    }
  }
  EXPECT_THROW(index.refit(MatrixX3d::Zero(3, 3)), std::invalid_argument);
  EXPECT_THROW(TriangleMeshIndex().refit(V), std::invalid_argument);
}

TEST(TriangleMeshIndex, ConcurrentQueriesAgreeWithSerial) {
  MatrixX3d V;
  MatrixX3i F;
  randomSoup(2000, 4, V, F);
  TriangleMeshIndex index;
  index.build(V, F);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  std::vector<Vector3d> q(20000);
  for (auto& p : q) p = Vector3d(u(rng), u(rng), u(rng));
  std::vector<ClosestPoint> par(q.size());
  tbb::parallel_for(std::size_t(0), q.size(), [&](std::size_t i) { par[i] = index.closest(q[i]); });
  for (std::size_t i = 0; i < q.size(); ++i) {
    const ClosestPoint c = index.closest(q[i]);
    ASSERT_EQ(par[i].distance, c.distance);
    ASSERT_EQ(par[i].triangle, c.triangle);
  }
}

TEST(TriangleMeshIndex, RebuildAndErrors) {
  MatrixX3d V;
  MatrixX3i F;
  gridMesh(3, 3, 1.0, flat, V, F);
  TriangleMeshIndex index;
  EXPECT_THROW(index.closest(Vector3d::Zero()), std::invalid_argument);
  index.build(V, F);
  EXPECT_NEAR(index.closest(Vector3d(1.5, 1.5, 2.0)).distance, 2.0, 1e-15);
  V.col(2).array() += 1.0;  // moved web: rebuild
  index.build(V, F);
  EXPECT_NEAR(index.closest(Vector3d(1.5, 1.5, 2.0)).distance, 1.0, 1e-15);
  MatrixX3i bad = F;
  bad(2, 1) = 99;
  EXPECT_THROW(index.build(V, bad), std::invalid_argument);
  V(0, 0) = std::nan("");
  EXPECT_THROW(index.build(V, F), std::invalid_argument);
}

TEST(TriangleMeshIndex, LineHitsMatchBruteForce) {
  MatrixX3d V;
  MatrixX3i F;
  gridMesh(20, 20, 0.2, bumpy, V, F);
  TriangleMeshIndex index;
  index.build(V, F);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int hits = 0;
  for (int q = 0; q < 400; ++q) {
    const Vector3d p(u(rng) * 5 - 0.5, u(rng) * 5 - 0.5, u(rng) * 4 - 2);
    const Vector3d d = Vector3d(u(rng) - 0.5, u(rng) - 0.5, q % 2 ? 1.0 : -1.0).normalized();
    double best = std::numeric_limits<double>::infinity();
    for (int t = 0; t < F.rows(); ++t) {
      const auto h =
          detail::intersectLineTriangle(p, d, V.row(F(t, 0)), V.row(F(t, 1)), V.row(F(t, 2)));
      if (h) best = std::min(best, std::abs(h->t));
    }
    const auto hit = index.lineHit(p, d);
    ASSERT_EQ(hit.has_value(), std::isfinite(best)) << q;
    if (!hit) continue;
    ++hits;
    EXPECT_NEAR((hit->point - p).norm(), best, 1e-12);
    // The hit lies on the line and on the mesh: at the height of the grid's piecewise-linear
    // interpolant, computed here from the grid layout (cell (i, j) split along its diagonal from
    // (i, j) to (i+1, j+1)); hence on z = bumpy(x, y) up to the interpolation error, at most
    // M·h² for linear interpolation on triangles of diameter √2·h, M >= |Hessian of bumpy|
    // (Frobenius bound sqrt(1.8² + 0.8² + 2·1.2²) = 2.6).
    EXPECT_LT((hit->point - p).cross(d).norm(), 1e-12);
    const double h = 0.2, x = hit->point.x(), y = hit->point.y();
    const int i = std::clamp(static_cast<int>(std::floor(x / h)), 0, 19),
              j = std::clamp(static_cast<int>(std::floor(y / h)), 0, 19);
    const double s = x / h - i, t = y / h - j;
    const double z00 = bumpy(i * h, j * h), z10 = bumpy((i + 1) * h, j * h),
                 z01 = bumpy(i * h, (j + 1) * h), z11 = bumpy((i + 1) * h, (j + 1) * h);
    const double zLin =
        s >= t ? z00 + s * (z10 - z00) + t * (z11 - z10) : z00 + t * (z01 - z00) + s * (z11 - z01);
    EXPECT_NEAR(hit->point.z(), zLin, 1e-12) << q;
    EXPECT_LE(std::abs(hit->point.z() - bumpy(x, y)), 2.6 * h * h) << q;
  }
  EXPECT_GT(hits, 200);
  // A vertical line through a vertex shared by six triangles still hits.
  const auto h = index.lineHit(Vector3d(2.0, 2.0, 10.0), Vector3d(0, 0, 1));
  ASSERT_TRUE(h.has_value());
  EXPECT_NEAR(h->point.z(), bumpy(2.0, 2.0), 1e-12);
  EXPECT_FALSE(index.lineHit(Vector3d(10, 10, 0), Vector3d(0, 0, 1)).has_value());
  EXPECT_THROW(index.lineHit(Vector3d::Zero(), Vector3d::Zero()), std::invalid_argument);
}

TEST(Surface, AreaAndUniformSampling) {
  // [0, 2] x [0, 1], fine triangles on the left half, two big ones on the right.
  MatrixX3d V(4 + 2, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 2, 1, 0;
  const int n = 10;  // left half: an n x n grid
  MatrixX3d VL;
  MatrixX3i FL;
  gridMesh(n, n, 1.0 / n, flat, VL, FL);
  MatrixX3d VA(V.rows() + VL.rows(), 3);
  VA << V, VL;
  MatrixX3i FA(2 + FL.rows(), 3);
  FA.row(0) << 1, 4, 5;
  FA.row(1) << 1, 5, 2;
  FA.bottomRows(FL.rows()) = FL.array() + static_cast<int>(V.rows());
  const Surface s = Surface::fromMesh(VA, FA);
  EXPECT_NEAR(s.area(), 2.0, 1e-12);
  EXPECT_NEAR(s.bboxDiagonal(), std::sqrt(5.0), 1e-12);
  EXPECT_FALSE(s.isExact());
  const int N = 20000;
  const auto pts = s.sampleUniform(N, 42);
  ASSERT_EQ(pts.size(), static_cast<std::size_t>(N));
  int left = 0, bottom = 0;
  for (const Vector3d& p : pts) {
    ASSERT_GE(p.x(), -1e-12);
    ASSERT_LE(p.x(), 2 + 1e-12);
    ASSERT_GE(p.y(), -1e-12);
    ASSERT_LE(p.y(), 1 + 1e-12);
    left += p.x() < 1.0;
    bottom += p.y() < 0.5;
  }
  const double sigma = std::sqrt(N * 0.25);  // binomial, p = 1/2
  EXPECT_LT(std::abs(left - N / 2), 4 * sigma);
  EXPECT_LT(std::abs(bottom - N / 2), 4 * sigma);
  // Deterministic for a seed, different for another.
  const auto again = s.sampleUniform(N, 42);
  EXPECT_EQ(again, pts);
  EXPECT_NE(s.sampleUniform(N, 43), pts);
}

TEST(Surface, NormalsAreUnitAndInterpolated) {
  MatrixX3d V;
  MatrixX3i F;
  gridMesh(20, 20, 0.1, bumpy, V, F);
  const Surface s = Surface::fromMesh(V, F);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.1, 1.9);
  for (int q = 0; q < 200; ++q) {
    const Vector3d p(u(rng), u(rng), 1.0);
    const ClosestPoint c = s.closest(p);
    EXPECT_NEAR(c.normal.norm(), 1.0, 1e-12);
    EXPECT_GT(c.normal.z(), 0.5);  // the grid is counter-clockwise from above
    // Close to the analytic normal of the height field.
    const Vector3d exact =
        Vector3d(-0.6 * std::cos(3 * c.point.x()) * std::cos(2 * c.point.y()),
                 0.4 * std::sin(3 * c.point.x()) * std::sin(2 * c.point.y()), 1.0)
            .normalized();
    EXPECT_GT(c.normal.dot(exact), 0.995);
  }
}

TEST(Surface, FromMeshRejectsBadInput) {
  MatrixX3d V;
  MatrixX3i F;
  gridMesh(2, 2, 1.0, flat, V, F);
  auto message = [](const MatrixX3d& v, const MatrixX3i& f) {
    try {
      Surface::fromMesh(v, f);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  MatrixX3d nanV = V;
  nanV(3, 1) = std::nan("");
  EXPECT_NE(message(nanV, F).find("vertex 3"), std::string::npos) << message(nanV, F);
  MatrixX3d infV = V;
  infV(0, 2) = INFINITY;
  EXPECT_NE(message(infV, F).find("non-finite"), std::string::npos);
  MatrixX3i badF = F;
  badF(1, 2) = 9;
  EXPECT_NE(message(V, badF).find("out of range (9 vertices)"), std::string::npos)
      << message(V, badF);
  MatrixX3i degenerate(2, 3);
  degenerate << 0, 1, 2, 4, 4, 5;  // collinear, repeated id
  EXPECT_NE(message(V, degenerate).find("non-degenerate"), std::string::npos);
  EXPECT_NE(message(MatrixX3d(0, 3), MatrixX3i(0, 3)), "no error");
  // A degenerate triangle among good ones is dropped.
  MatrixX3i withDegenerate(F.rows() + 1, 3);
  withDegenerate << F, Eigen::RowVector3i(0, 1, 2);
  EXPECT_EQ(Surface::fromMesh(V, withDegenerate).triangles().rows(), F.rows());
}

TEST(Surface, BoundaryLoopsOfGrid) {
  const int n = 6, m = 4;
  const double h = 0.5;
  MatrixX3d V;
  MatrixX3i F;
  gridMesh(n, m, h, flat, V, F);
  auto loops = Surface::fromMesh(V, F).boundaryLoops();
  ASSERT_EQ(loops.size(), 1u);
  const auto& loop = loops[0];
  ASSERT_EQ(loop.size(), static_cast<std::size_t>(2 * (n + m)));
  double signedArea = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vector3d& a = loop[i];
    const Vector3d& b = loop[(i + 1) % loop.size()];
    EXPECT_NEAR((b - a).norm(), h, 1e-12) << "consecutive loop points are neighbours";
    const bool onBorder =
        a.x() < 1e-12 || a.y() < 1e-12 || a.x() > n * h - 1e-12 || a.y() > m * h - 1e-12;
    EXPECT_TRUE(onBorder);
    signedArea += 0.5 * (a.x() * b.y() - b.x() * a.y());
  }
  EXPECT_NEAR(signedArea, n * m * h * h, 1e-12);  // counter-clockwise, like the triangles

  // Cut a hole: remove the two triangles of cell (2, 1) and of cell (3, 1).
  std::vector<int> keep;
  for (int t = 0; t < F.rows(); ++t) {
    const int cell = t / 2, i = cell / m, j = cell % m;
    if (!(j == 1 && (i == 2 || i == 3))) keep.push_back(t);
  }
  MatrixX3i G(static_cast<int>(keep.size()), 3);
  for (std::size_t k = 0; k < keep.size(); ++k) G.row(static_cast<int>(k)) = F.row(keep[k]);
  loops = Surface::fromMesh(V, G).boundaryLoops();
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0].size(), static_cast<std::size_t>(2 * (n + m)));  // outer first
  EXPECT_EQ(loops[1].size(), 6u);                                     // a 2 x 1 hole
}

// The border and its tangent at closest points: on the [0, 3] x [0, 2] grid along its sides, at
// a vertex between collinear border edges, none at a corner or inside; at a vertex where the
// border turns by 20 degrees the bisector, by 40 degrees none (a corner).
TEST(Surface, ClosestPointsKnowTheBorderAndItsTangent) {
  MatrixX3d V;
  MatrixX3i F;
  gridMesh(6, 4, 0.5, flat, V, F);
  const Surface grid = Surface::fromMesh(V, F);
  struct Case {
    Vector3d p, foot, tangent;
    bool border;
  };
  const Case cases[] = {
      {{1.25, -0.5, 0.2}, {1.25, 0, 0}, Vector3d::UnitX(), true},  // an edge of the side y = 0
      {{1.0, -0.5, 0.2}, {1.0, 0, 0}, Vector3d::UnitX(), true},    // a vertex of it
      {{3.5, 1.0, -0.3}, {3, 1, 0}, Vector3d::UnitY(), true},      // side x = 3, from below
      {{-0.5, -0.5, 0.1}, {0, 0, 0}, Vector3d::Zero(), true},      // the corner
      {{1.2, 0.7, 0.5}, {1.2, 0.7, 0}, Vector3d::Zero(), false},   // inside
  };
  for (const Case& c : cases) {
    const ClosestPoint q = grid.closest(c.p);
    EXPECT_NEAR((q.point - c.foot).norm(), 0.0, 1e-12) << c.p.transpose();
    EXPECT_EQ(q.onBorder, c.border) << c.p.transpose();
    EXPECT_NEAR(std::abs(q.borderTangent.dot(c.tangent)), c.tangent.norm(), 1e-12)
        << c.p.transpose();
    EXPECT_NEAR(q.borderTangent.norm(), c.tangent.norm(), 1e-12) << c.p.transpose();
  }
  for (const double turn : {20.0, 40.0}) {
    // Two triangles (a, d, b), (b, d, c) sharing d-b; the border runs a -> b -> c, turning at b
    // towards d (b is convex).
    const double t = turn * M_PI / 180;
    MatrixX3d W(4, 3);
    W << -1, 0, 0, 0, 0, 0, std::cos(t), -std::sin(t), 0, 0, -1, 0;
    MatrixX3i G(2, 3);
    G << 0, 3, 1, 1, 3, 2;
    const Surface bent = Surface::fromMesh(W, G);
    // Out from b between the two edges' outward normals (0, 1) and (sin t, cos t).
    const Vector3d p = Vector3d(std::sin(t / 2), std::cos(t / 2), 0.0) * 0.5 + Vector3d(0, 0, 0.1);
    const ClosestPoint q = bent.closest(p);
    EXPECT_NEAR(q.point.norm(), 0.0, 1e-12) << turn;
    EXPECT_TRUE(q.onBorder) << turn;
    if (turn < 30) {
      EXPECT_NEAR(std::abs(q.borderTangent.dot(Vector3d(std::cos(t / 2), -std::sin(t / 2), 0))),
                  1.0, 1e-12);
    } else {
      EXPECT_EQ(q.borderTangent.norm(), 0.0);
    }
  }
}

TEST(Surface, SewnFacesShareEdgesAndNormalsPointOut) {
  // A 4 x 3 x 2 box without its top: five sewn faces, one boundary loop (the rim).
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(4.0, 3.0, 2.0).Shape();
  TopoDS_Compound open;
  BRep_Builder builder;
  builder.MakeCompound(open);
  int faces = 0;
  for (TopExp_Explorer e(box, TopAbs_FACE); e.More(); e.Next()) {
    double zmin = 1e9;
    for (TopExp_Explorer v(e.Current(), TopAbs_VERTEX); v.More(); v.Next())
      zmin = std::min(zmin, BRep_Tool::Pnt(TopoDS::Vertex(v.Current())).Z());
    if (zmin > 1.0) continue;  // the top face
    builder.Add(open, e.Current());
    ++faces;
  }
  ASSERT_EQ(faces, 5);
  for (bool exact : {false, true}) {
    const Surface s = Surface::fromShape(open, 0.01, exact);
    EXPECT_EQ(s.isExact(), exact);
    EXPECT_NEAR(s.area(), 4 * 3 + 2 * (4 * 2 + 3 * 2), 1e-9);
    const auto loops = s.boundaryLoops();
    ASSERT_EQ(loops.size(), 1u);
    double len = 0;
    for (std::size_t i = 0; i < loops[0].size(); ++i) {
      EXPECT_NEAR(loops[0][i].z(), 2.0, 1e-9);
      len += (loops[0][(i + 1) % loops[0].size()] - loops[0][i]).norm();
    }
    EXPECT_NEAR(len, 14.0, 1e-9);
    // Outward normals on every face (reversed faces are flipped).
    for (const Vector3d& p : {Vector3d(2, 1.5, -1), Vector3d(-1, 1.5, 1), Vector3d(5, 1.5, 1),
                              Vector3d(2, -1, 1), Vector3d(2, 4, 1)}) {
      const ClosestPoint c = s.closest(p);
      EXPECT_NEAR(c.distance, 1.0, 1e-9);
      EXPECT_NEAR(c.normal.dot(p - c.point), 1.0, 1e-9) << p.transpose();
      EXPECT_FALSE(c.onBorder) << p.transpose();
    }
    // On the border only at the open rim (z = 2): past its edge y = 0 and at its corner
    // (0, 0, 2); not at the sewn edge x = y = 0 between two faces.
    const ClosestPoint rim = s.closest(Vector3d(2, -0.5, 2.5));
    EXPECT_NEAR((rim.point - Vector3d(2, 0, 2)).norm(), 0.0, 1e-9);
    EXPECT_TRUE(rim.onBorder);
    EXPECT_TRUE(s.closest(Vector3d(-0.5, -0.5, 2.5)).onBorder);
    const ClosestPoint sewn = s.closest(Vector3d(-1, -1, 1));
    EXPECT_NEAR((sewn.point - Vector3d(0, 0, 1)).norm(), 0.0, 1e-9);
    EXPECT_FALSE(sewn.onBorder);
  }
}

TEST(BoundaryCurve, ClosestMatchesBruteForce) {
  // A closed 2000-point space curve.
  std::vector<Vector3d> pts;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    pts.emplace_back(10 * std::cos(a) + std::cos(7 * a), 6 * std::sin(a), std::sin(3 * a));
  }
  const BoundaryCurve c(pts, true);
  EXPECT_TRUE(c.closed());
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-12, 12);
  for (int q = 0; q < 300; ++q) {
    const Vector3d p(u(rng), u(rng), 0.2 * u(rng));
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const Vector3d& a = pts[i];
      const Vector3d& b = pts[(i + 1) % n];
      const double t = detail::closestOnSegment(p, a, b);
      best = std::min(best, (a + t * (b - a) - p).norm());
    }
    const CurvePoint cp = c.closest(p);
    ASSERT_NEAR((cp.point - p).norm(), best, 1e-12);
    ASSERT_NEAR(cp.tangent.norm(), 1.0, 1e-12);
    ASSERT_LT((c.at(cp.s).point - cp.point).norm(), 1e-9);
  }
}

TEST(BoundaryCurve, LengthAndUniformSamples) {
  // Unit square, closed: length 4; 8 samples every 0.5 starting at the first point.
  const BoundaryCurve sq({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 0}}, true);
  EXPECT_EQ(sq.points().size(), 4u);  // repeated first point dropped
  EXPECT_NEAR(sq.length(), 4.0, 1e-15);
  const auto s = sq.sampleUniform(8);
  ASSERT_EQ(s.size(), 8u);
  for (int k = 0; k < 8; ++k) EXPECT_NEAR((s[k] - s[(k + 1) % 8]).norm(), 0.5, 1e-12);
  EXPECT_LT((s[0] - Vector3d::Zero()).norm(), 1e-15);
  EXPECT_NEAR(sq.closest(Vector3d(0.5, -2, 0)).s, 0.5, 1e-12);
  EXPECT_NEAR(sq.closest(Vector3d(-1, 0.25, 0)).s, 3.75, 1e-12);  // on the closing segment

  const BoundaryCurve open({{0, 0, 0}, {3, 0, 0}, {3, 4, 0}}, false);
  EXPECT_NEAR(open.length(), 7.0, 1e-15);
  const auto o = open.sampleUniform(8);
  ASSERT_EQ(o.size(), 8u);
  EXPECT_LT((o.front() - Vector3d(0, 0, 0)).norm(), 1e-15);
  EXPECT_LT((o.back() - Vector3d(3, 4, 0)).norm(), 1e-15);
  EXPECT_LT((o[3] - Vector3d(3, 0, 0)).norm(), 1e-12);
  EXPECT_THROW(open.sampleUniform(1), std::invalid_argument);

  EXPECT_THROW(BoundaryCurve({{1, 2, 3}}, false), std::invalid_argument);
  EXPECT_THROW(BoundaryCurve({{1, 2, 3}, {1, 2, 3}}, false), std::invalid_argument);
  EXPECT_THROW(BoundaryCurve({{0, 0, 0}, {1, 0, 0}}, true), std::invalid_argument);
  EXPECT_THROW(BoundaryCurve({{0, 0, 0}, {std::nan(""), 0, 0}}, false), std::invalid_argument);
  // Copies share the index and answer alike.
  const BoundaryCurve copy = sq;
  EXPECT_NEAR(copy.closest(Vector3d(2, 0.5, 0)).s, 1.5, 1e-12);
}

}  // namespace
}  // namespace hexweb::reference
