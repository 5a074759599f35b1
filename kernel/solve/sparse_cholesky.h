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
  // How the fill-reducing ordering is chosen.
  enum class Ordering {
    Auto,       // CHOLMOD's default (AMD, METIS if AMD fills much; the best is kept)
    Constrained // CAMD with constraint sets: variables of set 0 first, then set 1, ...
  };
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // upper: n×n, upper triangle stored, compressed. `sets`: per variable its constraint set
  // (Constrained only). Returns false when CHOLMOD fails.
  bool analyze(const Eigen::SparseMatrix<double>& upper, Ordering ordering = Ordering::Auto,
               const std::vector<int>& sets = {});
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
