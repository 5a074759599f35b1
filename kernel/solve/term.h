// A residual term of the paper's target functional (eq. 9): a list of residual blocks, each
// with a fixed number of residuals and a list of variable columns, and its analytic Jacobian.
// The energy contributed is weight · Σ ‖r_b‖² (weight = λ of eq. 9, see ARCHITECTURE.md).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace hexweb::solve {

class Term {
 public:
  virtual ~Term() = default;

  // Short name for reports ("planar L1", "fair III", ...).
  virtual std::string name() const = 0;
  // Residuals of block b at x and their Jacobian, row-major rows(b) × numCols(b); J may be
  // null when only residuals are wanted.
  virtual void evaluateBlock(int b, const double* x, double* r, double* J) const = 0;
  // Called before each Gauss-Newton iteration with the current variables: ICP-style terms
  // recompute their closest points here (and may change their blocks' columns, see dynamic()).
  virtual void update(const double* x) {}
  // After a step: maps auxiliary variables back onto their manifold (unit normals).
  virtual void project(double* x) const {}
  // Blocks whose columns change in update() must declare every column pair they may couple.
  virtual bool dynamic() const { return false; }
  virtual void potentialPairs(std::vector<std::pair<int, int>>& pairs) const {}

  int numBlocks() const { return static_cast<int>(blockRows_.size()); }
  int rows(int b) const { return blockRows_[b]; }
  int numCols(int b) const { return colStart_[b + 1] - colStart_[b]; }
  const int* cols(int b) const { return cols_.data() + colStart_[b]; }
  int numResiduals() const { return numResiduals_; }
  // Number of summands of the paper's normalized weight w: weight() = w / summands().
  virtual int summands() const { return numBlocks(); }

  double weight() const { return weight_; }
  void setWeight(double lambda) { weight_ = lambda; }
  // Sets λ = w / summands (paper Fig. 11 caption).
  void setNormalizedWeight(double w) { weight_ = summands() > 0 ? w / summands() : w; }

 protected:
  // Adds a block; returns its index.
  int addBlock(int rows, const std::vector<int>& cols) {
    blockRows_.push_back(rows);
    cols_.insert(cols_.end(), cols.begin(), cols.end());
    colStart_.push_back(static_cast<int>(cols_.size()));
    numResiduals_ += rows;
    return numBlocks() - 1;
  }
  // Replaces the columns of block b (same count); for dynamic terms in update().
  void setCols(int b, const int* cols) {
    for (int k = 0; k < numCols(b); ++k) cols_[colStart_[b] + k] = cols[k];
  }

 private:
  std::vector<int> blockRows_;
  std::vector<int> colStart_ = {0};
  std::vector<int> cols_;
  int numResiduals_ = 0;
  double weight_ = 1.0;
};

}  // namespace hexweb::solve
