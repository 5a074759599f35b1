// CHOLMOD wrapper (kernel/solve/sparse_cholesky): solves against closed forms, and the OpenMP
// setting of the calling thread survives its calls.
#include "kernel/solve/sparse_cholesky.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <vector>

extern "C" {
int omp_get_max_active_levels(void) __attribute__((weak));
void omp_set_max_active_levels(int) __attribute__((weak));
}

namespace {

using hexweb::solve::SparseCholesky;

// Upper triangle of the n×n second-difference matrix tridiag(-1, 2, -1) (+ shift on the
// diagonal), a 2D grid Laplacian's 1D cousin.
Eigen::SparseMatrix<double> secondDifference(int n, double shift) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.0 + shift);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1.0);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

// tridiag(-1, 2, -1) x = e_1 has x_i = (n + 1 - i) / (n + 1), i = 1..n.
TEST(SparseCholesky, SolvesTheSecondDifferenceSystem) {
  for (const bool supernodal : {true, false}) {
    const int n = 400;
    SparseCholesky chol(supernodal);
    const Eigen::SparseMatrix<double> A = secondDifference(n, 0.0);
    ASSERT_TRUE(chol.analyze(A));
    ASSERT_TRUE(chol.factorize(A));
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
    b[0] = 1.0;
    const Eigen::VectorXd x = chol.solve(b);
    ASSERT_EQ(x.size(), n);
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(x[i], double(n - i) / (n + 1), 1e-10) << i << (supernodal ? " supernodal" : "");
    EXPECT_GE(chol.factorNonZeros(), 2 * n - 1);
  }
}

TEST(SparseCholesky, RejectsAnIndefiniteMatrix) {
  SparseCholesky chol;
  const Eigen::SparseMatrix<double> A = secondDifference(50, -3.0);  // eigenvalues down to -3
  ASSERT_TRUE(chol.analyze(A));
  EXPECT_FALSE(chol.factorize(A));
}

// Within CHOLMOD's calls OpenMP regions are inactive; the caller's max-active-levels is back
// afterwards (a host application's OpenMP keeps its setting).
TEST(SparseCholesky, RestoresTheCallersOpenMpSetting) {
  if (!omp_get_max_active_levels || !omp_set_max_active_levels) {
    // The guard would do nothing: only right when no OpenMP runtime is in the process at all.
    ASSERT_EQ(dlopen("libgomp.so.1", RTLD_NOW | RTLD_NOLOAD), nullptr)
        << "libgomp is loaded, but the weak OpenMP references did not resolve";
    GTEST_SKIP() << "no OpenMP runtime in the process (CHOLMOD built without OpenMP)";
  }
  const int before = omp_get_max_active_levels();
  omp_set_max_active_levels(3);
  {
    SparseCholesky chol;
    const Eigen::SparseMatrix<double> A = secondDifference(2000, 0.5);
    ASSERT_TRUE(chol.analyze(A));
    EXPECT_EQ(omp_get_max_active_levels(), 3);
    ASSERT_TRUE(chol.factorize(A));
    EXPECT_EQ(omp_get_max_active_levels(), 3);
    EXPECT_EQ(chol.solve(Eigen::VectorXd::Ones(2000)).size(), 2000);
    EXPECT_EQ(omp_get_max_active_levels(), 3);
  }
  omp_set_max_active_levels(before);
}

}  // namespace
