// A least-squares problem: variables and weighted terms (paper eq. 9). Variables 0..3#V-1 are
// the vertex coordinates (x,y,z per vertex); terms append auxiliary variables behind them.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "kernel/solve/term.h"

namespace hexweb::solve {

class Problem {
 public:
  // V: #V by 3 initial vertex positions.
  explicit Problem(const Eigen::MatrixX3d& V);

  // Reserves auxiliary variables with initial values; returns the first index. The variables
  // of one call form a block (a plane, a circle): the block-Jacobi preconditioner inverts it
  // whole.
  int addVariables(const std::vector<double>& initial);
  // The auxiliary blocks (first, size), one per addVariables call.
  const std::vector<std::pair<int, int>>& auxBlocks() const { return auxBlocks_; }
  Term& addTerm(std::unique_ptr<Term> term);

  int numVertices() const { return numVertices_; }
  int numVariables() const { return static_cast<int>(x_.size()); }
  Eigen::VectorXd& x() { return x_; }
  const Eigen::VectorXd& x() const { return x_; }
  const std::vector<std::unique_ptr<Term>>& terms() const { return terms_; }
  // #V by 3 positions from the current variables.
  Eigen::MatrixX3d positions() const;
  // Σ weight·‖r‖² per term at x (no update()).
  std::vector<double> termEnergies(const Eigen::VectorXd& x) const;

 private:
  int numVertices_ = 0;
  Eigen::VectorXd x_;
  std::vector<std::pair<int, int>> auxBlocks_;
  std::vector<std::unique_ptr<Term>> terms_;
};

}  // namespace hexweb::solve
