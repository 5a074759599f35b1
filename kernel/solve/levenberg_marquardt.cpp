#include "kernel/solve/levenberg_marquardt.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <Eigen/Cholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "kernel/solve/sparse_cholesky.h"
#include "kernel/solve/symmetric_product.h"

namespace hexweb::solve {

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Residual and Jacobian storage of one term, with the positions of its blocks' column pairs
// in the values of the upper triangle of JᵀJ.
struct TermBuffers {
  std::vector<int> rOffset, jOffset, pOffset;  // per block
  std::vector<double> r, J;
  std::vector<int> pos;  // per block, numCols² entries: index into H values or -1 (lower part)
};

class NormalEquations {
 public:
  explicit NormalEquations(const Problem& problem) : problem_(problem) {
    const int n = problem.numVariables();
    // The upper triangle's pattern, column by column: every pair a <= b of a static term's
    // block, every declared pair of a dynamic term, and the diagonal. Two passes (count, then
    // fill a flat array) and a sort per column; no per-column vectors, no triplets.
    std::vector<std::vector<std::pair<int, int>>> declared(problem.terms().size());
    for (size_t k = 0; k < problem.terms().size(); ++k)
      if (problem.terms()[k]->dynamic()) problem.terms()[k]->potentialPairs(declared[k]);
    auto forEachPair = [&](auto&& f) {
      for (size_t k = 0; k < problem.terms().size(); ++k) {
        const Term& t = *problem.terms()[k];
        if (t.dynamic()) {
          // Its current blocks are among the declared pairs (layout() checks).
          for (const auto& [a, b] : declared[k]) f(std::min(a, b), std::max(a, b));
          continue;
        }
        for (int b = 0; b < t.numBlocks(); ++b) {
          const int* c = t.cols(b);
          const int m = t.numCols(b);
          for (int p = 0; p < m; ++p)
            for (int q = p + 1; q < m; ++q) f(std::min(c[p], c[q]), std::max(c[p], c[q]));
        }
      }
    };
    std::vector<int> start(n + 1, 0);
    for (int c = 0; c < n; ++c) start[c + 1] = 1;  // the diagonal
    forEachPair([&](int, int b) { ++start[b + 1]; });
    for (int c = 0; c < n; ++c) start[c + 1] += start[c];
    std::vector<int> rows(start[n]);
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int c = 0; c < n; ++c) rows[fill[c]++] = c;
    forEachPair([&](int a, int b) { rows[fill[b]++] = a; });
    std::vector<int> unique(n, 0);
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 512), [&](const tbb::blocked_range<int>& rg) {
      for (int c = rg.begin(); c < rg.end(); ++c) {
        int* b = rows.data() + start[c];
        int* e = rows.data() + start[c + 1];
        std::sort(b, e);
        unique[c] = static_cast<int>(std::unique(b, e) - b);
      }
    });
    long nnz = 0;
    for (int c = 0; c < n; ++c) nnz += unique[c];
    H_.resize(n, n);
    H_.resizeNonZeros(nnz);
    int* outer = H_.outerIndexPtr();
    int* inner = H_.innerIndexPtr();
    outer[0] = 0;
    for (int c = 0; c < n; ++c) {
      std::copy(rows.data() + start[c], rows.data() + start[c] + unique[c], inner + outer[c]);
      outer[c + 1] = outer[c] + unique[c];
    }
    std::fill(H_.valuePtr(), H_.valuePtr() + nnz, 0.0);
    diagPos_.resize(n);
    for (int c = 0; c < n; ++c) diagPos_[c] = find(c, c);
    buffers_.resize(problem.terms().size());
    for (size_t k = 0; k < problem.terms().size(); ++k) layout(k);
  }

  // Recomputes storage and pair positions of term k (after a dynamic term's update()).
  void layout(size_t k) {
    const Term& t = *problem_.terms()[k];
    TermBuffers& tb = buffers_[k];
    const int nb = t.numBlocks();
    tb.rOffset.resize(nb + 1);
    tb.jOffset.resize(nb + 1);
    tb.pOffset.resize(nb + 1);
    tb.rOffset[0] = tb.jOffset[0] = tb.pOffset[0] = 0;
    for (int b = 0; b < nb; ++b) {
      tb.rOffset[b + 1] = tb.rOffset[b] + t.rows(b);
      tb.jOffset[b + 1] = tb.jOffset[b] + t.rows(b) * t.numCols(b);
      tb.pOffset[b + 1] = tb.pOffset[b] + t.numCols(b) * t.numCols(b);
    }
    tb.r.resize(tb.rOffset[nb]);
    tb.J.resize(tb.jOffset[nb]);
    tb.pos.resize(tb.pOffset[nb]);
    tbb::parallel_for(tbb::blocked_range<int>(0, nb, 256), [&](const tbb::blocked_range<int>& rg) {
      for (int b = rg.begin(); b < rg.end(); ++b) {
        const int* c = t.cols(b);
        const int m = t.numCols(b);
        const int* inner = H_.innerIndexPtr();
        for (int q = 0; q < m; ++q) {
          int previous = -2;  // slot of (c[p-1], c[q])
          for (int p = 0; p < m; ++p) {
            int& slot = tb.pos[tb.pOffset[b] + p * m + q];
            if (c[p] > c[q]) {
              slot = -1;
              previous = -2;
              continue;
            }
            // A vertex's x, y, z are consecutive columns and, in column c[q], consecutive
            // rows: one search per vertex instead of three.
            if (p > 0 && previous >= 0 && c[p] == c[p - 1] + 1 &&
                previous + 1 < H_.outerIndexPtr()[c[q] + 1] && inner[previous + 1] == c[p])
              slot = previous + 1;
            else
              slot = find(c[p], c[q]);
            if (slot < 0)
              throw std::logic_error(t.name() + ": block couples a pair it did not declare");
            previous = slot;
          }
        }
      }
    });
  }

  // Evaluates all blocks at x. Returns false on a non-finite value.
  bool evaluate(const Eigen::VectorXd& x) {
    bool finite = true;
    for (size_t k = 0; k < buffers_.size(); ++k) {
      const Term& t = *problem_.terms()[k];
      TermBuffers& tb = buffers_[k];
      // NaN-fill so that a block that forgets an entry is caught (Ceres' habit).
      std::fill(tb.J.begin(), tb.J.end(), std::numeric_limits<double>::quiet_NaN());
      const bool ok = tbb::parallel_reduce(
          tbb::blocked_range<int>(0, t.numBlocks(), 256), true,
          [&](const tbb::blocked_range<int>& rg, bool acc) {
            for (int b = rg.begin(); b < rg.end(); ++b) {
              t.evaluateBlock(b, x.data(), &tb.r[tb.rOffset[b]], &tb.J[tb.jOffset[b]]);
              for (int i = tb.rOffset[b]; i < tb.rOffset[b + 1]; ++i) acc &= std::isfinite(tb.r[i]);
              for (int i = tb.jOffset[b]; i < tb.jOffset[b + 1]; ++i) acc &= std::isfinite(tb.J[i]);
            }
            return acc;
          },
          [](bool a, bool b) { return a && b; });
      finite = finite && ok;
    }
    return finite;
  }

  // H = Σ w JᵀJ (upper), g = Σ w Jᵀr, from the last evaluate().
  void assemble(Eigen::VectorXd& g) {
    double* h = H_.valuePtr();
    std::fill(h, h + H_.nonZeros(), 0.0);
    g.setZero(problem_.numVariables());
    for (size_t k = 0; k < buffers_.size(); ++k) {
      const Term& t = *problem_.terms()[k];
      const TermBuffers& tb = buffers_[k];
      const double w = t.weight();
      for (int b = 0; b < t.numBlocks(); ++b) {
        const int m = t.numCols(b), rows = t.rows(b);
        const int* c = t.cols(b);
        const double* J = &tb.J[tb.jOffset[b]];
        const double* r = &tb.r[tb.rOffset[b]];
        const int* pos = &tb.pos[tb.pOffset[b]];
        for (int p = 0; p < m; ++p) {
          double gp = 0.0;
          for (int i = 0; i < rows; ++i) gp += J[i * m + p] * r[i];
          g[c[p]] += w * gp;
          for (int q = 0; q < m; ++q) {
            const int s = pos[p * m + q];
            if (s < 0) continue;
            double hpq = 0.0;
            for (int i = 0; i < rows; ++i) hpq += J[i * m + p] * J[i * m + q];
            h[s] += w * hpq;
          }
        }
      }
    }
  }

  Eigen::SparseMatrix<double>& H() { return H_; }
  const std::vector<int>& diagPos() const { return diagPos_; }

 private:
  int find(int row, int col) const {
    const int* begin = H_.innerIndexPtr() + H_.outerIndexPtr()[col];
    const int* end = H_.innerIndexPtr() + H_.outerIndexPtr()[col + 1];
    const int* it = std::lower_bound(begin, end, row);
    return (it != end && *it == row) ? static_cast<int>(it - H_.innerIndexPtr()) : -1;
  }

  const Problem& problem_;
  Eigen::SparseMatrix<double> H_;
  std::vector<int> diagPos_;
  std::vector<TermBuffers> buffers_;
};

// Vector passes of the conjugate gradients: entries per task, and blocks per task of the
// block-Jacobi preconditioner. Fixed, so that the sums' order does not depend on the threads.
constexpr int kVectorGrain = 32768;
constexpr int kBlockGrain = 8192;

// Σ f(i) over [0, n), on the threads, in a fixed order.
template <typename F>
double parallelSum(int n, const F& f) {
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<int>(0, n, kVectorGrain), 0.0,
      [&](const tbb::blocked_range<int>& rg, double acc) {
        for (int i = rg.begin(); i < rg.end(); ++i) acc += f(i);
        return acc;
      },
      std::plus<double>(), tbb::simple_partitioner());
}

// f(i, a, b) over [0, n), adding to two sums; on the threads, in a fixed order.
struct Sums2 {
  double a = 0.0, b = 0.0;
};
template <typename F>
Sums2 parallelSums2(int n, const F& f) {
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<int>(0, n, kVectorGrain), Sums2{},
      [&](const tbb::blocked_range<int>& rg, Sums2 acc) {
        for (int i = rg.begin(); i < rg.end(); ++i) f(i, acc.a, acc.b);
        return acc;
      },
      [](Sums2 u, Sums2 v) {
        return Sums2{u.a + v.a, u.b + v.b};
      },
      tbb::simple_partitioner());
}

// Solves (H + μD)δ = -g, by one of three methods that the solve escalates through:
//  - Jacobi: conjugate gradients preconditioned by the block diagonal of H + μD (a vertex's
//    3×3 block, an auxiliary block such as a plane's (n, u) whole): O(#V) to set up, so an
//    iteration costs little more than the matrix-vector products; its steps at a residual
//    tolerance are far less exact (the default, with the model test and the exact finish).
//  - Decoupled: conjugate gradients preconditioned by a CHOLMOD factorization of H + μD without
//    the couplings between different vertices (fairing, geodesic). The auxiliary variables
//    (planes, circles) couple whole polylines: this keeps every vertex-auxiliary coupling
//    exact, and its factor grows with the number of polylines squared.
//  - Direct: CHOLMOD on the whole matrix.
// Conjugate gradients stop at the residual tolerance or, with a model tolerance, by the
// quadratic-model test. When they reach neither within the iteration cap, the solve moves to
// the next method for this and every later iteration.
class StepSolver {
 public:
  enum class Method { Jacobi, Decoupled, Direct };

  StepSolver(const Eigen::SparseMatrix<double>& H, int numVertexVars,
             const std::vector<std::pair<int, int>>& auxBlocks, Method method, double tolerance,
             double modelTolerance, int maxIterations, int jacobiMaxIterations)
      : H_(H),
        product_(H),
        nv_(numVertexVars),
        method_(method),
        tolerance_(tolerance),
        modelTolerance_(modelTolerance),
        maxIterations_(maxIterations),
        jacobiMaxIterations_(jacobiMaxIterations) {
    // Jacobi blocks: vertices, the auxiliary blocks, and 1×1 for any other variable.
    const int n = static_cast<int>(H.rows());
    std::vector<int> blockOf(n, -1);
    for (int v = 0; 3 * v < numVertexVars; ++v) blocks_.emplace_back(3 * v, 3);
    for (const auto& b : auxBlocks) blocks_.push_back(b);
    for (size_t k = 0; k < blocks_.size(); ++k)
      for (int i = blocks_[k].first; i < blocks_[k].first + blocks_[k].second; ++i)
        blockOf[i] = static_cast<int>(k);
    for (int i = 0; i < n; ++i)
      if (blockOf[i] < 0) blocks_.emplace_back(i, 1);
  }

  bool analyze() {
    if (method_ == Method::Jacobi) return analyzeJacobi();
    if (method_ == Method::Decoupled) return analyzeDecoupled();
    return direct_.analyze(H_);
  }

  // Hmu: H + μD in H's pattern. Returns false when the matrix is not positive definite.
  bool solve(const Eigen::SparseMatrix<double>& Hmu, const Eigen::VectorXd& b, Eigen::VectorXd& x,
             Summary& s) {
    auto t = Clock::now();
    auto lap = [&](double& bucket) {
      const auto now = Clock::now();
      bucket += seconds(t, now);
      t = now;
    };
    if (method_ == Method::Jacobi) {
      const bool factored = factorJacobi(Hmu);
      lap(s.timeFactorize);
      const bool solved = factored && conjugateGradients(Hmu, b, x, s);
      lap(s.timeSolve);
      if (solved) return true;
      if (!factored) return false;  // not positive definite: the caller regularizes more
      method_ = Method::Decoupled;
      ++s.pcgFallbacks;
      const bool analyzed = analyzeDecoupled();
      lap(s.timeAnalyze);
      if (!analyzed) return false;
    }
    if (method_ == Method::Decoupled) {
      const double* h = Hmu.valuePtr();
      double* p = P_.valuePtr();
      for (size_t k = 0; k < keep_.size(); ++k) p[k] = h[keep_[k]];
      const bool factored = precond_.factorize(P_);
      lap(s.timeFactorize);
      const bool solved = factored && conjugateGradients(Hmu, b, x, s);
      lap(s.timeSolve);
      if (solved) return true;
      method_ = Method::Direct;
      ++s.pcgFallbacks;
      const bool analyzed = direct_.analyze(H_);
      lap(s.timeAnalyze);
      if (!analyzed) return false;
    }
    const bool factored = direct_.factorize(Hmu);
    lap(s.timeFactorize);
    if (!factored) return false;
    x = direct_.solve(b);
    lap(s.timeSolve);
    return x.size() == b.size() && x.allFinite();
  }

  // True while the steps are truncated or block-Jacobi ones: their stops (a small decrease,
  // a stall, rejected steps) say that such steps no longer make progress, not that the
  // minimum is reached.
  bool inexact() const {
    return method_ == Method::Jacobi || (method_ == Method::Decoupled && modelTolerance_ > 0.0);
  }

  // The exact finish: from now on, Decoupled PCG at the residual tolerance without the model
  // test (the steps of the former default). False when the steps are exact already or the
  // analysis fails.
  bool finishExactly(Summary& s) {
    if (!inexact()) return false;
    const auto t = Clock::now();
    modelTolerance_ = 0.0;
    bool ok = true;
    if (method_ == Method::Jacobi) {
      method_ = Method::Decoupled;
      ok = analyzeDecoupled();
      if (!ok) {
        method_ = Method::Direct;
        ok = direct_.analyze(H_);
      }
    }
    s.timeAnalyze += seconds(t, Clock::now());
    if (ok) s.exactFinishAt = s.iterations;
    return ok;
  }

  const char* methodName() const {
    return method_ == Method::Jacobi      ? "pcg-jacobi"
           : method_ == Method::Decoupled ? "pcg"
                                          : "direct";
  }
  double factorNonZeros() const {
    if (method_ == Method::Jacobi) {
      double nz = 0.0;
      for (const auto& b : blocks_) nz += 0.5 * b.second * (b.second + 1);
      return nz;
    }
    return method_ == Method::Decoupled ? precond_.factorNonZeros() : direct_.factorNonZeros();
  }

 private:
  bool analyzeJacobi() {
    // Each block's upper-triangle entries in H's values (-1: not in the pattern).
    blockStart_.assign(blocks_.size() + 1, 0);
    for (size_t k = 0; k < blocks_.size(); ++k)
      blockStart_[k + 1] = blockStart_[k] + blocks_[k].second * blocks_[k].second;
    blockPos_.assign(blockStart_.back(), -1);
    inverse_.assign(blockStart_.back(), 0.0);
    const int* outer = H_.outerIndexPtr();
    const int* inner = H_.innerIndexPtr();
    for (size_t k = 0; k < blocks_.size(); ++k) {
      const auto [first, m] = blocks_[k];
      for (int j = 0; j < m; ++j) {
        const int col = first + j;
        for (int q = outer[col]; q < outer[col + 1]; ++q) {
          const int row = inner[q];
          if (row >= first && row <= col) blockPos_[blockStart_[k] + (row - first) * m + j] = q;
        }
      }
    }
    return true;
  }

  // A block that is positive definite only in exact arithmetic (a plane of a short polyline at
  // a small μ) is preconditioned by its diagonal: conjugate gradients need a positive definite
  // M, not the exact block. False when a diagonal entry is not positive.
  template <typename Block, typename Out>
  static bool diagonalInverse(const Block& A, Out& out) {
    out.setZero();
    for (int i = 0; i < A.rows(); ++i) {
      if (!(A(i, i) > 0.0)) return false;
      out(i, i) = 1.0 / A(i, i);
    }
    return true;
  }

  // Inverts every diagonal block of Hmu. False when a block is not positive definite.
  bool factorJacobi(const Eigen::SparseMatrix<double>& Hmu) {
    const double* h = Hmu.valuePtr();
    return tbb::parallel_reduce(
        tbb::blocked_range<int>(0, static_cast<int>(blocks_.size()), 1024), true,
        [&](const tbb::blocked_range<int>& rg, bool ok) {
          // One matrix and one factorization per range, reused: no allocation per block of
          // the same size as the previous one.
          Eigen::MatrixXd B;
          Eigen::LLT<Eigen::MatrixXd> llt;
          for (int k = rg.begin(); k < rg.end(); ++k) {
            const int m = blocks_[k].second;
            const int* pos = &blockPos_[blockStart_[k]];
            double* inv = &inverse_[blockStart_[k]];
            B.resize(m, m);
            for (int i = 0; i < m; ++i)
              for (int j = i; j < m; ++j)
                B(i, j) = B(j, i) = pos[i * m + j] >= 0 ? h[pos[i * m + j]] : 0.0;
            llt.compute(B);
            Eigen::Map<Eigen::MatrixXd> out(inv, m, m);
            if (llt.info() == Eigen::Success) {
              out.setIdentity();
              llt.solveInPlace(out);
            } else {
              ok &= diagonalInverse(B, out);
            }
          }
          return ok;
        },
        [](bool a, bool b) { return a && b; });
  }

  bool analyzeDecoupled() {
    // Pattern of the preconditioner: H without entries between two different vertices, column
    // by column (H's columns are sorted, so are P's).
    const int n = static_cast<int>(H_.cols());
    const int* outer = H_.outerIndexPtr();
    const int* inner = H_.innerIndexPtr();
    keep_.clear();
    std::vector<int> start(n + 1, 0);
    for (int c = 0; c < n; ++c) {
      for (int k = outer[c]; k < outer[c + 1]; ++k) {
        const int r = inner[k];
        if (r < nv_ && c < nv_ && r / 3 != c / 3) continue;
        keep_.push_back(k);
      }
      start[c + 1] = static_cast<int>(keep_.size());
    }
    P_.resize(n, n);
    P_.resizeNonZeros(static_cast<Eigen::Index>(keep_.size()));
    std::copy(start.begin(), start.end(), P_.outerIndexPtr());
    for (size_t k = 0; k < keep_.size(); ++k) P_.innerIndexPtr()[k] = inner[keep_[k]];
    std::fill(P_.valuePtr(), P_.valuePtr() + keep_.size(), 0.0);
    return precond_.analyze(P_);
  }

  // z = M⁻¹ r for the current preconditioner; rz = rᵀz. False on a failed solve.
  bool precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z, double& rz) {
    if (method_ == Method::Decoupled) {
      z = precond_.solve(r);
      if (z.size() != r.size()) return false;
      rz = parallelSum(static_cast<int>(r.size()), [&](int i) { return r[i] * z[i]; });
      return true;
    }
    z.resize(r.size());
    rz = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<int>(0, static_cast<int>(blocks_.size()), kBlockGrain), 0.0,
        [&](const tbb::blocked_range<int>& rg, double acc) {
          for (int k = rg.begin(); k < rg.end(); ++k) {
            const auto [first, m] = blocks_[k];
            const double* inv = &inverse_[blockStart_[k]];
            for (int i = 0; i < m; ++i) {
              double zi = 0.0;
              for (int j = 0; j < m; ++j) zi += inv[i * m + j] * r[first + j];
              z[first + i] = zi;
              acc += r[first + i] * zi;
            }
          }
          return acc;
        },
        std::plus<double>(), tbb::simple_partitioner());
    return true;
  }

  // Preconditioned conjugate gradients on the threads: the product by the SymmetricProduct, the
  // vector updates and their dot products fused into one pass each, every sum in a fixed order
  // (the same steps on any number of threads).
  bool conjugateGradients(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
                          Eigen::VectorXd& x, Summary& s) {
    const int n = static_cast<int>(b.size());
    const double bnorm = std::sqrt(parallelSum(n, [&](int i) { return b[i] * b[i]; }));
    x.setZero(n);
    if (bnorm == 0.0) return true;
    product_.setMatrix(A);
    Eigen::VectorXd r = b, z;
    double rz = 0.0;
    if (!precondition(r, z, rz)) return false;
    Eigen::VectorXd p = z, Ap(n);
    const int cap = method_ == Method::Jacobi ? jacobiMaxIterations_ : maxIterations_;
    const bool modelTest = modelTolerance_ > 0.0;
    double q0 = 0.0;  // the quadratic model ½xᵀAx - bᵀx at the previous iterate
    for (int it = 1; it <= cap; ++it) {
      product_.apply(p, Ap);
      const double pAp = parallelSum(n, [&](int i) { return p[i] * Ap[i]; });
      if (!(pAp > 0.0)) return false;
      const double alpha = rz / pAp;
      // x += αp, r -= αAp; with them ‖r‖² and, for the model test, xᵀ(r + b).
      const Sums2 sums = parallelSums2(n, [&](int i, double& rr, double& xrb) {
        x[i] += alpha * p[i];
        r[i] -= alpha * Ap[i];
        rr += r[i] * r[i];
        if (modelTest) xrb += x[i] * (r[i] + b[i]);
      });
      ++s.pcgIterations;
      if (std::sqrt(sums.a) <= tolerance_ * bnorm) return x.allFinite();
      // Nash and Sofer's truncated-Newton test (Ceres' LM uses it with η = 0.1): stop when
      // this iteration's decrease of the model is below η times the mean decrease so far,
      // it·(q_it - q_it-1)/q_it < η. A test on the model, so it means the same under any
      // preconditioner, unlike a residual tolerance. q = -½xᵀ(r + b) holds for any x.
      if (modelTest) {
        const double q1 = -0.5 * sums.b;
        if (q1 < 0.0 && it * (q1 - q0) / q1 < modelTolerance_) return x.allFinite();
        q0 = q1;
      }
      double rzNew = 0.0;
      if (!precondition(r, z, rzNew)) return false;
      const double beta = rzNew / rz;
      tbb::parallel_for(tbb::blocked_range<int>(0, n, kVectorGrain),
                        [&](const tbb::blocked_range<int>& rg) {
                          for (int i = rg.begin(); i < rg.end(); ++i) p[i] = z[i] + beta * p[i];
                        });
      rz = rzNew;
    }
    return false;
  }

  const Eigen::SparseMatrix<double>& H_;
  SymmetricProduct product_;  // H's pattern
  int nv_;
  Method method_;
  double tolerance_, modelTolerance_;
  int maxIterations_, jacobiMaxIterations_;
  SparseCholesky direct_{true}, precond_{false};
  Eigen::SparseMatrix<double> P_;
  std::vector<int> keep_;
  std::vector<std::pair<int, int>> blocks_;  // Jacobi blocks (first, size)
  std::vector<int> blockStart_, blockPos_;
  std::vector<double> inverse_;  // per block, row-major m×m
};

double total(const std::vector<double>& e) {
  double s = 0.0;
  for (double v : e) s += v;
  return s;
}

}  // namespace

const char* toString(Termination t) {
  switch (t) {
    case Termination::Converged:
      return "converged";
    case Termination::MaxIterations:
      return "max-iterations";
    case Termination::TimeLimit:
      return "time-limit";
    case Termination::NoProgress:
      return "no-progress";
    case Termination::UserStopped:
      return "user-stopped";
    case Termination::Failure:
      return "failure";
  }
  return "?";
}

bool Options::isValid(std::string* message) const {
  auto fail = [&](const char* m) {
    if (message) *message = m;
    return false;
  };
  if (maxIterations < 1) return fail("max_iterations: expected >= 1");
  if (!(timeLimitS > 0.0) || !std::isfinite(timeLimitS)) return fail("time_limit_s: expected > 0");
  if (!(functionTolerance >= 0.0)) return fail("function_tolerance: expected >= 0");
  if (!(gradientTolerance >= 0.0)) return fail("gradient_tolerance: expected >= 0");
  if (!(stepTolerance >= 0.0)) return fail("step_tolerance: expected >= 0");
  if (!(initialLambda > 0.0) || !std::isfinite(initialLambda))
    return fail("initial_lambda: expected > 0");
  if (maxRejected < 1) return fail("max_rejected: expected >= 1");
  if (maxStalled < 1) return fail("max_stalled: expected >= 1");
  if (!(pcgTolerance > 0.0 && pcgTolerance < 1.0)) return fail("pcg_tolerance: expected in (0, 1)");
  if (pcgMaxIterations < 1) return fail("pcg_max_iterations: expected >= 1");
  if (!(pcgModelTolerance >= 0.0 && pcgModelTolerance < 1.0))
    return fail("pcg_model_tolerance: expected in [0, 1)");
  if (pcgJacobiMaxIterations < 1) return fail("pcg_jacobi_max_iterations: expected >= 1");
  return true;
}

Summary solveLevenbergMarquardt(Problem& problem, const Options& options) {
  Summary s;
  const auto t0 = Clock::now();
  std::string why;
  if (!options.isValid(&why)) {
    s.message = "invalid solver options: " + why;
    return s;
  }
  for (const auto& t : problem.terms()) {
    s.termNames.push_back(t->name());
    s.numResiduals += t->numResiduals();
  }
  s.numVariables = problem.numVariables();
  Eigen::VectorXd& x = problem.x();
  if (!x.allFinite()) {
    s.message = "initial variables are not finite";
    return s;
  }

  auto tick = Clock::now();
  auto lap = [&](double& bucket) {
    const auto now = Clock::now();
    bucket += seconds(tick, now);
    tick = now;
  };
  auto updateTerms = [&](const Eigen::VectorXd& at) {
    for (const auto& t : problem.terms()) t->update(at.data());
  };

  updateTerms(x);
  lap(s.timeUpdate);
  NormalEquations ne(problem);
  s.nonZeros = ne.H().nonZeros();
  const bool hasAux = problem.numVariables() > 3 * problem.numVertices();
  const bool pcg = options.linearSolver == Options::LinearSolver::Pcg ||
                   (options.linearSolver == Options::LinearSolver::Auto && hasAux);
  const auto method = !pcg ? StepSolver::Method::Direct
                      : options.pcgPreconditioner == Options::Preconditioner::BlockJacobi
                          ? StepSolver::Method::Jacobi
                          : StepSolver::Method::Decoupled;
  StepSolver stepSolver(ne.H(), 3 * problem.numVertices(), problem.auxBlocks(), method,
                        options.pcgTolerance, options.pcgModelTolerance, options.pcgMaxIterations,
                        options.pcgJacobiMaxIterations);
  if (!stepSolver.analyze()) {
    s.message = "CHOLMOD analysis failed";
    return s;
  }
  s.factorNonZeros = stepSolver.factorNonZeros();
  lap(s.timeAnalyze);
  // The exact finish times its analysis itself (timeAnalyze): the time before it (the caller's
  // checks) is the evaluation's, the next lap starts after it.
  auto finishExactly = [&]() {
    lap(s.timeEvaluate);
    const bool ok = stepSolver.finishExactly(s);
    tick = Clock::now();
    return ok;
  };

  std::vector<double> energies = problem.termEnergies(x);
  double energy = total(energies);
  s.initialTermEnergies = energies;
  s.initialEnergy = energy;
  lap(s.timeEvaluate);
  if (!std::isfinite(energy)) {
    s.message = "initial energy is not finite";
    return s;
  }

  Eigen::VectorXd bestX = x;
  double bestEnergy = energy;
  std::vector<double> bestEnergies = energies;
  int stalled = 0;
  Eigen::VectorXd g, delta, xNew;
  Eigen::VectorXd hValues;
  double mu = -1.0, nu = 2.0;
  double muAccepted = options.initialLambda;  // μ after the last accepted step
  int rejected = 0;
  bool needEvaluate = true;
  s.termination = Termination::MaxIterations;
  s.message = "iteration limit reached";
  for (int it = 0; it < options.maxIterations; ++it) {
    if (seconds(t0, Clock::now()) > options.timeLimitS) {
      s.termination = Termination::TimeLimit;
      s.message = "time limit reached";
      break;
    }
    if (needEvaluate) {
      if (!ne.evaluate(x)) {
        s.termination = Termination::Failure;
        s.message = "non-finite residual or Jacobian at the current iterate";
        break;
      }
      lap(s.timeEvaluate);
      ne.assemble(g);
      hValues = Eigen::Map<const Eigen::VectorXd>(ne.H().valuePtr(), ne.H().nonZeros());
      lap(s.timeAssemble);
      needEvaluate = false;
      const double gmax = g.cwiseAbs().maxCoeff();
      if (gmax <= options.gradientTolerance) {
        s.termination = Termination::Converged;
        s.message = "gradient below tolerance";
        break;
      }
    }
    // H + μ·D with Marquardt's D = diag(H), clamped away from zero.
    double dmax = 0.0;
    for (int p : ne.diagPos()) dmax = std::max(dmax, hValues[p]);
    if (mu < 0.0) mu = options.initialLambda;
    double* h = ne.H().valuePtr();
    std::copy(hValues.data(), hValues.data() + hValues.size(), h);
    const double floor = std::max(1e-12 * dmax, std::numeric_limits<double>::min());
    for (int p : ne.diagPos()) h[p] += mu * std::max(hValues[p], floor);
    ++s.iterations;
    const bool ok = stepSolver.solve(ne.H(), -g, delta, s);
    tick = Clock::now();  // the step solver timed its own phases
    IterationInfo info;
    info.iteration = s.iterations;
    if (!ok) {  // not positive definite at this μ: regularize more
      mu *= nu;
      nu *= 2.0;
      if (++rejected > options.maxRejected) {
        s.termination = Termination::NoProgress;
        s.message = "factorization failed repeatedly";
        break;
      }
      continue;
    }
    // Predicted decrease of the Gauss-Newton model, -(2gᵀδ + δᵀHδ) with H without μD (the
    // step may be inexact, so δᵀHδ is computed, not inferred).
    std::copy(hValues.data(), hValues.data() + hValues.size(), h);
    const double predicted =
        -(2.0 * g.dot(delta) + delta.dot(ne.H().selfadjointView<Eigen::Upper>() * delta));
    const double stepNorm = delta.norm();
    xNew = x + delta;
    for (const auto& t : problem.terms()) t->project(xNew.data());
    std::vector<double> eNew = problem.termEnergies(xNew);
    const double energyNew = total(eNew);
    lap(s.timeEvaluate);
    info.stepNorm = stepNorm;
    info.mu = mu;
    if (std::isfinite(energyNew) && energyNew < energy) {
      const double rho = predicted > 0.0 ? (energy - energyNew) / predicted : 0.5;
      mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      muAccepted = mu;
      nu = 2.0;
      rejected = 0;
      const double decrease = energy - energyNew;
      x = xNew;
      ++s.acceptedSteps;
      updateTerms(x);
      lap(s.timeUpdate);
      energies = problem.termEnergies(x);
      const double before = energy;
      energy = total(energies);
      lap(s.timeEvaluate);
      // With closest-point terms the energy after update() may rise; keep the best iterate
      // and stop once it has not improved for a few accepted steps.
      bool stop = false;
      if (energy < bestEnergy * (1.0 - options.functionTolerance)) {
        bestEnergy = energy;
        bestX = x;
        bestEnergies = energies;
        stalled = 0;
      } else {
        stop = ++stalled >= options.maxStalled;
      }
      needEvaluate = true;
      info.accepted = true;
      info.x = x.data();
      info.energy = energy;
      info.termEnergies = energies;
      info.elapsedS = seconds(t0, Clock::now());
      info.inexact = stepSolver.inexact() && options.exactFinish;
      const Verdict verdict = options.callback ? options.callback(info) : Verdict::Continue;
      if (verdict == Verdict::Stop) {
        s.termination = Termination::UserStopped;
        s.message = "stopped by the caller";
        break;
      }
      const char* why = stop ? "energy stalled (closest-point updates no longer improve it)"
                        : decrease <= options.functionTolerance * before
                            ? "relative energy decrease below tolerance"
                        : stepNorm <= options.stepTolerance * (x.norm() + options.stepTolerance)
                            ? "step below tolerance"
                            : nullptr;
      const bool callerStop = verdict == Verdict::FinishExactly;
      if (why || callerStop) {
        if (!(info.inexact && finishExactly())) {
          // A caller's stop on exact steps ends the solve as the caller's; on inexact steps
          // whose finish could not start (its analysis failed), as the caller's test.
          s.termination =
              callerStop && !info.inexact ? Termination::UserStopped : Termination::Converged;
          s.message = !callerStop     ? why
                      : !info.inexact ? "stopped by the caller"
                                      : "the caller's stop test (the exact finish could not start)";
          break;
        }
        stalled = 0;  // the exact finish starts: its own stall count
      }
    } else {
      mu *= nu;
      nu *= 2.0;
      info.x = x.data();
      info.energy = energy;
      info.termEnergies = energies;
      info.elapsedS = seconds(t0, Clock::now());
      info.inexact = stepSolver.inexact() && options.exactFinish;
      const Verdict verdict = options.callback ? options.callback(info) : Verdict::Continue;
      if (verdict == Verdict::Stop || (verdict == Verdict::FinishExactly && !info.inexact)) {
        s.termination = Termination::UserStopped;
        s.message = "stopped by the caller";
        break;
      }
      if (++rejected > options.maxRejected || verdict == Verdict::FinishExactly) {
        if (info.inexact && finishExactly()) {
          // The exact steps start from the damping of the last accepted step, not from the
          // one the rejections have inflated (by 2^(1+…+maxRejected)).
          rejected = 0;
          mu = muAccepted;
          nu = 2.0;
          continue;
        }
        s.termination = Termination::Converged;
        s.message = "no further decrease possible (steps rejected)";
        break;
      }
    }
    for (size_t k = 0; k < problem.terms().size(); ++k)
      if (problem.terms()[k]->dynamic() && info.accepted) ne.layout(k);
  }
  if (bestEnergy < energy) {
    x = bestX;
    energy = bestEnergy;
    energies = bestEnergies;
  }
  s.finalTermEnergies = energies;
  s.finalEnergy = energy;
  s.linearSolver = stepSolver.methodName();
  s.timeTotal = seconds(t0, Clock::now());
  return s;
}

}  // namespace hexweb::solve
