// y = A x for a sparse symmetric A given by its upper triangle (compressed columns, sorted rows),
// on the available threads, for the conjugate gradients of the LM step.
//
// A column's entries add to the rows they are in (a scatter) and to the row of the column's
// own index (a gather). The columns are split into contiguous chunks, each with a buffer for the
// rows it scatters to; the buffers are added up row by row. A column that reaches far up (an
// auxiliary variable such as a plane couples every vertex of its polyline, anywhere in the
// vertex order) would make its chunk's buffer as long as the matrix: such wide columns' entries
// are copied into rows instead (setMatrix): each block of rows gathers them for its rows and
// adds their transposes into a short buffer of the wide columns' own rows.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace hexweb::solve {

class SymmetricProduct {
 public:
  // The pattern is fixed here. The split depends on the pattern only and every sum is taken in
  // a fixed order: the product is the same, bit for bit, on any number of threads.
  explicit SymmetricProduct(const Eigen::SparseMatrix<double>& upper,
                            long entriesPerChunk = kEntriesPerChunk, int wideSpan = kWideSpan,
                            long serialEntries = kSerialEntries);

  // The matrix (the constructor's pattern) whose products apply() takes, until the next call;
  // it is read, not copied, except for the wide columns' entries.
  void setMatrix(const Eigen::SparseMatrix<double>& upper);
  // y = A x with the matrix of the last setMatrix(); y is not x.
  void apply(const Eigen::VectorXd& x, Eigen::VectorXd& y);

  int numChunks() const { return static_cast<int>(chunks_.size()); }
  long wideEntries() const { return static_cast<long>(wideValues_.size()); }

  // About 1 ms of one core's work per chunk on the 2-core machine.
  static constexpr long kEntriesPerChunk = 250000;
  // Fewer entries: one chunk, on the calling thread (threads cost more than they gain).
  static constexpr long kSerialEntries = 500000;
  // A column whose first row is more than this above its diagonal is wide.
  static constexpr int kWideSpan = 16384;

 private:
  // Narrow columns in [first, last) scatter to rows [low, last): the chunk's buffer.
  struct Chunk {
    int first, last, low;
    std::vector<double> sums;
  };
  const Eigen::SparseMatrix<double>* A_ = nullptr;
  Eigen::Index nonZeros_ = 0;  // of the pattern
  bool serial_ = false;
  std::vector<int> wideIndex_;  // per column: its place among the wide columns, or -1
  std::vector<int> wideColumns_;
  std::vector<long> wideDiagonal_;  // per wide column: its diagonal entry in A's values, or -1
  std::vector<Chunk> chunks_;
  // Rows [rowStart[b], rowStart[b+1]) of the result and the chunks whose buffers reach into them.
  std::vector<int> rowStart_;
  std::vector<std::vector<int>> covering_;
  // The wide columns' strictly upper entries by row: row r's are [wideStart[r], wideStart[r+1]),
  // in column order; their columns, their places in A's values and their values.
  std::vector<long> wideStart_;
  std::vector<int> wideCol_;
  std::vector<long> widePos_;
  std::vector<double> wideValues_;
  std::vector<std::vector<double>> wideSums_;  // per row block, per wide column
  std::vector<double> wideX_;                  // x at the wide columns
};

}  // namespace hexweb::solve
