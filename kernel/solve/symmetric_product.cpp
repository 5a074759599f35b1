#include "kernel/solve/symmetric_product.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>

namespace hexweb::solve {

SymmetricProduct::SymmetricProduct(const Eigen::SparseMatrix<double>& upper, long entriesPerChunk,
                                   int wideSpan, long serialEntries) {
  if (upper.rows() != upper.cols() || !upper.isCompressed())
    throw std::invalid_argument("SymmetricProduct: expected a square compressed matrix");
  const int n = static_cast<int>(upper.cols());
  const int* outer = upper.outerIndexPtr();
  const int* inner = upper.innerIndexPtr();
  nonZeros_ = upper.nonZeros();
  wideIndex_.assign(n, -1);
  serial_ = upper.nonZeros() < serialEntries;
  for (int c = 0; c < n && !serial_; ++c)
    if (outer[c] < outer[c + 1] && c - inner[outer[c]] > wideSpan) {
      wideIndex_[c] = static_cast<int>(wideColumns_.size());
      wideColumns_.push_back(c);
      const int last = outer[c + 1] - 1;
      wideDiagonal_.push_back(inner[last] == c ? last : -1);
    }
  auto wide = [&](int c) { return wideIndex_[c] >= 0; };

  // Chunks of narrow columns, by their entries.
  const long per = serial_ ? upper.nonZeros() : std::max(1L, entriesPerChunk);
  for (int c = 0; c < n;) {
    Chunk ch;
    ch.first = c;
    long entries = 0;
    while (c < n && (c == ch.first || entries <= per)) {
      if (!wide(c)) entries += outer[c + 1] - outer[c];
      ++c;
    }
    ch.last = c;
    ch.low = ch.first;
    for (int j = ch.first; j < ch.last; ++j)
      if (!wide(j) && outer[j] < outer[j + 1]) ch.low = std::min(ch.low, inner[outer[j]]);
    ch.sums.resize(ch.last - ch.low);
    chunks_.push_back(std::move(ch));
  }
  // The result's rows in blocks, each with the chunks whose buffers reach into it.
  std::vector<int> cuts{0, n};
  for (const auto& ch : chunks_) cuts.insert(cuts.end(), {ch.low, ch.first, ch.last});
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  const int rowsPerBlock = 8192;  // so that the additions spread over the threads too
  for (size_t k = 0; k + 1 < cuts.size(); ++k)
    for (int r = cuts[k]; r < cuts[k + 1]; r += rowsPerBlock) rowStart_.push_back(r);
  rowStart_.push_back(n);
  covering_.resize(rowStart_.size() - 1);
  wideSums_.assign(rowStart_.size() - 1, std::vector<double>(wideColumns_.size()));
  wideX_.resize(wideColumns_.size());
  for (size_t b = 0; b + 1 < rowStart_.size(); ++b)
    for (size_t k = 0; k < chunks_.size(); ++k)
      if (chunks_[k].low < rowStart_[b + 1] && rowStart_[b] < chunks_[k].last)
        covering_[b].push_back(static_cast<int>(k));

  // The wide columns' strictly upper entries, transposed into rows (a counting sort: within a
  // row, in column order).
  wideStart_.assign(n + 1, 0);
  for (int c : wideColumns_)
    for (int q = outer[c]; q < outer[c + 1] && inner[q] < c; ++q) ++wideStart_[inner[q] + 1];
  for (int r = 0; r < n; ++r) wideStart_[r + 1] += wideStart_[r];
  wideCol_.resize(wideStart_[n]);
  widePos_.resize(wideStart_[n]);
  wideValues_.resize(wideStart_[n]);
  std::vector<long> fill(wideStart_.begin(), wideStart_.end() - 1);
  for (int c : wideColumns_)
    for (int q = outer[c]; q < outer[c + 1] && inner[q] < c; ++q) {
      const long k = fill[inner[q]]++;
      wideCol_[k] = wideIndex_[c];
      widePos_[k] = q;
    }
}

void SymmetricProduct::setMatrix(const Eigen::SparseMatrix<double>& upper) {
  if (upper.cols() != static_cast<Eigen::Index>(wideIndex_.size()) ||
      upper.nonZeros() != nonZeros_ || !upper.isCompressed())
    throw std::invalid_argument("SymmetricProduct: a matrix of another pattern");
  A_ = &upper;
  const double* val = upper.valuePtr();
  const long m = static_cast<long>(wideValues_.size());
  tbb::parallel_for(tbb::blocked_range<long>(0, m, 16384), [&](const tbb::blocked_range<long>& rg) {
    for (long k = rg.begin(); k < rg.end(); ++k) wideValues_[k] = val[widePos_[k]];
  });
}

void SymmetricProduct::apply(const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  if (!A_) throw std::logic_error("SymmetricProduct: apply() before setMatrix()");
  if (&x == &y) throw std::invalid_argument("SymmetricProduct: y is x");
  const int* outer = A_->outerIndexPtr();
  const int* inner = A_->innerIndexPtr();
  const double* val = A_->valuePtr();
  const double* xv = x.data();
  y.resize(A_->rows());
  double* yv = y.data();
  // One chunk's columns: their products scattered to s (s[row]).
  auto columns = [&](int first, int last, double* s) {
    for (int c = first; c < last; ++c) {
      if (wideIndex_[c] >= 0) continue;
      const double xc = xv[c];
      double acc = 0.0;  // y[c]'s part from the lower triangle: Σ A(c, r) x[r], r < c
      int q = outer[c];
      const int end = outer[c + 1];
      for (; q < end && inner[q] < c; ++q) {
        const int r = inner[q];
        s[r] += val[q] * xc;
        acc += val[q] * xv[r];
      }
      if (q < end) s[c] += val[q] * xc;  // the diagonal (rows are sorted, none below)
      s[c] += acc;
    }
  };
  if (serial_) {  // a small matrix: on this thread, straight into y
    y.setZero();
    columns(0, static_cast<int>(y.size()), yv);
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<int>(0, numChunks(), 1),
      [&](const tbb::blocked_range<int>& rg) {
        for (int k = rg.begin(); k < rg.end(); ++k) {
          Chunk& ch = chunks_[k];
          std::fill(ch.sums.begin(), ch.sums.end(), 0.0);
          columns(ch.first, ch.last, ch.sums.data() - ch.low);
        }
      },
      tbb::simple_partitioner());
  for (size_t w = 0; w < wideColumns_.size(); ++w) wideX_[w] = xv[wideColumns_[w]];
  const double* xw = wideX_.data();
  tbb::parallel_for(
      tbb::blocked_range<int>(0, static_cast<int>(covering_.size()), 1),
      [&](const tbb::blocked_range<int>& rg) {
        for (int b = rg.begin(); b < rg.end(); ++b) {
          const int r0 = rowStart_[b], r1 = rowStart_[b + 1];
          std::fill(yv + r0, yv + r1, 0.0);
          for (int k : covering_[b]) {
            const Chunk& ch = chunks_[k];
            const double* s = ch.sums.data() - ch.low;
            const int a = std::max(r0, ch.low), e = std::min(r1, ch.last);
            for (int r = a; r < e; ++r) yv[r] += s[r];
          }
          // The wide entries of these rows: A(r, c) x[c] to row r, A(r, c) x[r] to row c.
          double* t = wideSums_[b].data();
          std::fill(wideSums_[b].begin(), wideSums_[b].end(), 0.0);
          for (int r = r0; r < r1; ++r) {
            const double xr = xv[r];
            double acc = 0.0;
            for (long k = wideStart_[r]; k < wideStart_[r + 1]; ++k) {
              const int w = wideCol_[k];
              acc += wideValues_[k] * xw[w];
              t[w] += wideValues_[k] * xr;
            }
            yv[r] += acc;
          }
        }
      },
      tbb::simple_partitioner());
  // The wide columns' own rows: the diagonal and every row block's sums, in order.
  const int nw = static_cast<int>(wideColumns_.size());
  tbb::parallel_for(tbb::blocked_range<int>(0, nw, 512), [&](const tbb::blocked_range<int>& rg) {
    for (int w = rg.begin(); w < rg.end(); ++w) {
      const int c = wideColumns_[w];
      double acc = wideDiagonal_[w] >= 0 ? val[wideDiagonal_[w]] * xv[c] : 0.0;
      for (const auto& t : wideSums_) acc += t[w];
      yv[c] += acc;
    }
  });
}

}  // namespace hexweb::solve
