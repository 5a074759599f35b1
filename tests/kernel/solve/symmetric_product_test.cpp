// The threaded symmetric product of kernel/solve/symmetric_product against a dense product of
// the full matrix (upper triangle mirrored): a banded part like the vertex couplings, wide
// columns like the planes' (coupling rows all over the matrix), empty columns and a missing
// diagonal; the same bits on one and two threads; new values after setMatrix.
#include "kernel/solve/symmetric_product.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <random>
#include <stdexcept>
#include <vector>

namespace {

using hexweb::solve::SymmetricProduct;

struct Case {
  Eigen::SparseMatrix<double> upper;
  Eigen::MatrixXd full;  // the oracle's matrix
};

// n columns: banded ones (up to `band` above the diagonal, a few entries per column) and
// `wide` ones with `perWide` rows anywhere above: the last `wide` columns, or (spread) every
// (n / wide)-th column, so that banded columns after a wide one have entries in its row and
// chunks hold wide columns between banded ones. Column `skip` is empty.
Case makeCase(int n, int wide, int band, int perWide, int skip, unsigned seed,
              bool spread = false) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < n; ++c) {
    if (c == skip) continue;
    if (c % 7 != 3) t.emplace_back(c, c, 4.0 + value(g));  // some diagonals missing
    const bool isWide = spread ? wide > 0 && c > 0 && c % (n / wide) == 0 : c >= n - wide;
    if (!isWide) {
      std::uniform_int_distribution<int> up(1, band);
      for (int k = 0; k < 5; ++k) {
        const int r = c - up(g);
        if (r >= 0 && r != skip) t.emplace_back(r, c, value(g));
      }
    } else {
      std::uniform_int_distribution<int> row(0, c - 1);
      for (int k = 0; k < perWide; ++k) {
        const int r = row(g);
        if (r != skip) t.emplace_back(r, c, value(g));
      }
    }
  }
  Case k;
  k.upper.resize(n, n);
  k.upper.setFromTriplets(t.begin(), t.end());  // duplicates summed
  k.upper.makeCompressed();
  k.full = Eigen::MatrixXd(k.upper);
  k.full.triangularView<Eigen::StrictlyLower>() = k.full.transpose();
  return k;
}

void expectProduct(const Case& k, SymmetricProduct& P, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  Eigen::VectorXd x(k.full.cols());
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = value(g);
  const Eigen::VectorXd want = k.full * x;
  Eigen::VectorXd y;
  P.setMatrix(k.upper);
  P.apply(x, y);
  ASSERT_EQ(y.size(), want.size());
  for (Eigen::Index i = 0; i < y.size(); ++i) EXPECT_NEAR(y[i], want[i], 1e-12) << "row " << i;
}

TEST(SymmetricProduct, SmallMatrixOnTheCallingThread) {
  const Case k = makeCase(300, 20, 12, 40, 17, 1);
  SymmetricProduct P(k.upper);
  EXPECT_EQ(P.numChunks(), 1);
  EXPECT_EQ(P.wideEntries(), 0);
  expectProduct(k, P, 2);
}

TEST(SymmetricProduct, ChunksAndWideColumns) {
  // Small chunks and a small wide span, so that a 2000-column matrix has many chunks, wide
  // columns and row blocks; the serial bound does not apply (it is for the defaults only).
  const int n = 2000;
  for (const bool spread : {false, true}) {
    const Case k = makeCase(n, 60, 30, 300, 555, 3, spread);
    SymmetricProduct P(k.upper, /*entriesPerChunk=*/500, /*wideSpan=*/100, /*serialEntries=*/0);
    EXPECT_GT(P.numChunks(), 10);
    EXPECT_GT(P.wideEntries(), 60 * 150) << spread;
    expectProduct(k, P, 4);
  }
}

TEST(SymmetricProduct, DefaultsOnALargeMatrix) {
  // Past the serial bound with the default chunks and span: 60k columns, 400 wide ones.
  const int n = 60000;
  std::mt19937 g(5);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  const int wide = 400, vertexColumns = n - wide;
  for (int c = 0; c < n; ++c) {
    t.emplace_back(c, c, 4.0);
    if (c < vertexColumns)
      for (int d : {1, 2, 3, 150, 301, 900})
        if (c - d >= 0) t.emplace_back(c - d, c, value(g));
    if (c >= vertexColumns)
      for (int r = (c * 7) % 50; r < vertexColumns; r += 50) t.emplace_back(r, c, value(g));
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  ASSERT_GT(A.nonZeros(), SymmetricProduct::kSerialEntries);
  SymmetricProduct P(A);
  EXPECT_GT(P.numChunks(), 1);
  EXPECT_GT(P.wideEntries(), 0);
  // Oracle: the product of the upper triangle plus its strict transpose, column by column.
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = value(g);
  Eigen::VectorXd want = Eigen::VectorXd::Zero(n);
  for (int c = 0; c < n; ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it) {
      want[it.row()] += it.value() * x[c];
      if (it.row() != c) want[c] += it.value() * x[it.row()];
    }
  Eigen::VectorXd y;
  P.setMatrix(A);
  P.apply(x, y);
  EXPECT_LT((y - want).cwiseAbs().maxCoeff(), 1e-12 * want.cwiseAbs().maxCoeff());
}

TEST(SymmetricProduct, SameBitsOnAnyNumberOfThreads) {
  const Case k = makeCase(3000, 80, 40, 500, -1, 6, /*spread=*/true);
  SymmetricProduct P(k.upper, 800, 200, 0);
  P.setMatrix(k.upper);
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(3000, -1.0, 2.0), y1, y2;
  tbb::task_arena(1).execute([&] { P.apply(x, y1); });
  tbb::task_arena(2).execute([&] { P.apply(x, y2); });
  ASSERT_EQ(y1.size(), y2.size());
  for (Eigen::Index i = 0; i < y1.size(); ++i) ASSERT_EQ(y1[i], y2[i]) << "row " << i;
}

TEST(SymmetricProduct, FollowsNewValues) {
  Case k = makeCase(1500, 40, 25, 200, -1, 7);
  SymmetricProduct P(k.upper, 400, 100, 0);
  expectProduct(k, P, 8);
  // Same pattern, other values: the wide columns' copies are refreshed by setMatrix.
  for (Eigen::Index q = 0; q < k.upper.nonZeros(); ++q) k.upper.valuePtr()[q] *= -0.5 + q % 3;
  k.full = Eigen::MatrixXd(k.upper);
  k.full.triangularView<Eigen::StrictlyLower>() = k.full.transpose();
  expectProduct(k, P, 9);
}

TEST(SymmetricProduct, RejectsMisuse) {
  const Case k = makeCase(100, 0, 5, 0, -1, 10);
  SymmetricProduct P(k.upper);
  Eigen::VectorXd y;
  EXPECT_THROW(P.apply(Eigen::VectorXd::Ones(100), y), std::logic_error);  // no setMatrix
  Eigen::SparseMatrix<double> other(50, 50);
  other.makeCompressed();
  EXPECT_THROW(P.setMatrix(other), std::invalid_argument);
  Eigen::SparseMatrix<double> fewer = k.upper;  // the same size, another pattern
  fewer.prune([](Eigen::Index r, Eigen::Index c, double) { return r == c; });
  EXPECT_THROW(P.setMatrix(fewer), std::invalid_argument);
  P.setMatrix(k.upper);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(100);
  EXPECT_THROW(P.apply(x, x), std::invalid_argument);
  Eigen::SparseMatrix<double> rect(10, 20);
  rect.makeCompressed();
  EXPECT_THROW(SymmetricProduct{rect}, std::invalid_argument);
}

}  // namespace
