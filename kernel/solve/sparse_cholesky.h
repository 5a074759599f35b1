// Sparse Cholesky of a symmetric positive definite matrix given by its upper triangle, on
// CHOLMOD (supernodal): analyze once for a fixed pattern, factorize many times.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

namespace hexweb::solve {

class SparseCholesky {
 public:
  // supernodal: always CHOLMOD's supernodal factorization (dense fronts through BLAS, for
  // factors with much fill); otherwise CHOLMOD chooses (simplicial for nearly block-diagonal
  // matrices such as the PCG preconditioner, whose tiny fronts the supernodal code handles
  // badly in its triangular solves).
  explicit SparseCholesky(bool supernodal = true);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // upper: n×n, upper triangle stored, compressed. The fill-reducing ordering is CHOLMOD's
  // choice (AMD, or METIS where AMD fills much). Returns false when CHOLMOD fails.
  bool analyze(const Eigen::SparseMatrix<double>& upper);
  // Numeric factorization with the analyzed pattern. False if not positive definite.
  bool factorize(const Eigen::SparseMatrix<double>& upper);
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  double factorNonZeros() const;  // nnz(L) of the analysis
  double flops() const;           // flop count of one factorization

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexweb::solve
