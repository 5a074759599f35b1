// Checks a term's analytic Jacobian against central finite differences at x (Ceres'
// GradientChecker habit), over the WHOLE term as the solver assembles it:
//  - the term must have blocks, every block rows and columns, every column a variable of x;
//  - the sparse Jacobian is assembled as kernel/solve/levenberg_marquardt.cpp
//    (NormalEquations::evaluate/assemble) does: the blocks' rows stacked in block order, block
//    entry (i, k) in global column cols(b)[k], a column listed twice in a block summed; the
//    block Jacobians NaN-filled before evaluation so a forgotten entry shows;
//  - it is compared entry by entry with a dense central-difference Jacobian over ALL variables
//    (every block's residuals re-evaluated for a perturbation of every variable), so a
//    residual depending on a variable its block does not list (a dropped column), an entry
//    under the wrong column or with the wrong sign, and a block coupling what it does not say
//    all show up;
//  - a dynamic term must declare (potentialPairs) every column pair its current blocks couple:
//    the solver's fixed JᵀJ pattern has no place for any other.
// Cost: 2·#variables evaluations of every block: meant for small problems (a few hundred
// variables).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "kernel/solve/term.h"

namespace hexweb::test {

struct JacobianReport {
  bool ok = true;
  std::string failure;    // the first structural problem, or the worst entry when it fails
  double maxError = 0.0;  // max over all entries of |fd − analytic| / max(1, |fd|)
  int worstRow = -1, worstCol = -1, worstBlock = -1;
  double worstAnalytic = 0.0, worstFd = 0.0;
  int rows = 0, cols = 0;  // of the assembled Jacobian
};

// The term's residuals stacked in block order at x (no Jacobian).
inline std::vector<double> stackedResiduals(const solve::Term& t, const double* x) {
  std::vector<double> r(t.numResiduals());
  int off = 0;
  for (int b = 0; b < t.numBlocks(); ++b) {
    t.evaluateBlock(b, x, r.data() + off, nullptr);
    off += t.rows(b);
  }
  return r;
}

// Compares the whole assembled Jacobian at x with central differences of step h; fails where
// an entry's error exceeds `tolerance` or the term is malformed.
inline JacobianReport checkJacobian(const solve::Term& t, std::vector<double> x, double tolerance,
                                    double h = 1e-6) {
  JacobianReport rep;
  const int n = static_cast<int>(x.size());
  rep.cols = n;
  auto fail = [&](const std::string& why) {
    rep.ok = false;
    if (rep.failure.empty()) rep.failure = t.name() + ": " + why;
    return rep;
  };
  if (t.numBlocks() == 0) return fail("the term has no blocks");
  if (t.numResiduals() == 0) return fail("the term has no residual rows");
  std::vector<int> rowOffset(t.numBlocks() + 1, 0);
  int sumRows = 0;
  for (int b = 0; b < t.numBlocks(); ++b) {
    if (t.rows(b) <= 0) return fail("block " + std::to_string(b) + " has no rows");
    if (t.numCols(b) <= 0) return fail("block " + std::to_string(b) + " has no columns");
    for (int k = 0; k < t.numCols(b); ++k)
      if (t.cols(b)[k] < 0 || t.cols(b)[k] >= n)
        return fail("block " + std::to_string(b) + " column " + std::to_string(t.cols(b)[k]) +
                    " is not a variable (x has " + std::to_string(n) + ")");
    rowOffset[b + 1] = rowOffset[b] + t.rows(b);
    sumRows += t.rows(b);
  }
  if (sumRows != t.numResiduals())
    return fail("numResiduals() " + std::to_string(t.numResiduals()) + " != sum of block rows " +
                std::to_string(sumRows));
  const int m = sumRows;
  rep.rows = m;

  // The assembled sparse Jacobian, stored densely (small problems), and its row -> block map.
  std::vector<double> A(static_cast<size_t>(m) * n, 0.0);
  std::vector<int> blockOfRow(m);
  for (int b = 0; b < t.numBlocks(); ++b) {
    const int rows = t.rows(b), mc = t.numCols(b);
    std::vector<double> r(rows), J(static_cast<size_t>(rows) * mc, std::nan(""));
    t.evaluateBlock(b, x.data(), r.data(), J.data());
    for (int i = 0; i < rows; ++i) {
      blockOfRow[rowOffset[b] + i] = b;
      if (!std::isfinite(r[i]))
        return fail("block " + std::to_string(b) + " residual " + std::to_string(i) +
                    " is not finite");
      for (int k = 0; k < mc; ++k) {
        const double v = J[static_cast<size_t>(i) * mc + k];
        if (!std::isfinite(v))
          return fail("block " + std::to_string(b) + " Jacobian entry (" + std::to_string(i) +
                      ", " + std::to_string(k) + ") not finite (or not written)");
        A[static_cast<size_t>(rowOffset[b] + i) * n + t.cols(b)[k]] += v;
      }
    }
  }

  // Dense central differences over every variable.
  for (int c = 0; c < n; ++c) {
    const double x0 = x[c];
    x[c] = x0 + h;
    const std::vector<double> rp = stackedResiduals(t, x.data());
    x[c] = x0 - h;
    const std::vector<double> rm = stackedResiduals(t, x.data());
    x[c] = x0;
    for (int i = 0; i < m; ++i) {
      const double fd = (rp[i] - rm[i]) / (2.0 * h);
      const double an = A[static_cast<size_t>(i) * n + c];
      const double err = std::abs(fd - an) / std::max(1.0, std::abs(fd));
      if (!(err <= rep.maxError)) {  // also catches NaN
        rep.maxError = std::isfinite(err) ? err : HUGE_VAL;
        rep.worstRow = i;
        rep.worstCol = c;
        rep.worstBlock = blockOfRow[i];
        rep.worstAnalytic = an;
        rep.worstFd = fd;
      }
    }
  }

  // A dynamic term: every pair of its current blocks' columns among the declared pairs.
  if (t.dynamic()) {
    std::vector<std::pair<int, int>> pairs;
    t.potentialPairs(pairs);
    std::set<std::pair<int, int>> declared;
    for (const auto& [a, b] : pairs) declared.insert(std::minmax(a, b));
    for (int b = 0; b < t.numBlocks(); ++b)
      for (int p = 0; p < t.numCols(b); ++p)
        for (int q = 0; q < t.numCols(b); ++q) {
          const int c1 = t.cols(b)[p], c2 = t.cols(b)[q];
          if (c1 < c2 && !declared.count({c1, c2}))
            return fail("dynamic block " + std::to_string(b) + " couples columns (" +
                        std::to_string(c1) + ", " + std::to_string(c2) +
                        ") it did not declare in potentialPairs");
        }
  }

  if (rep.maxError > tolerance) {
    std::ostringstream o;
    o << "Jacobian entry (row " << rep.worstRow << " of block " << rep.worstBlock << ", column "
      << rep.worstCol << ") analytic " << rep.worstAnalytic << ", finite differences "
      << rep.worstFd << ": relative error " << rep.maxError << " > " << tolerance;
    const int b = rep.worstBlock;
    const bool listed =
        std::find(t.cols(b), t.cols(b) + t.numCols(b), rep.worstCol) != t.cols(b) + t.numCols(b);
    if (!listed) o << " (column " << rep.worstCol << " is not among the block's columns)";
    return fail(o.str());
  }
  return rep;
}

// For EXPECT_TRUE / ASSERT_TRUE: the report's failure as the message.
inline ::testing::AssertionResult jacobianMatches(const solve::Term& t,
                                                  const std::vector<double>& x, double tolerance,
                                                  double h = 1e-6) {
  const JacobianReport r = checkJacobian(t, x, tolerance, h);
  if (r.ok)
    return ::testing::AssertionSuccess()
           << t.name() << ": " << r.rows << " x " << r.cols << ", max error " << r.maxError;
  return ::testing::AssertionFailure() << r.failure;
}

// The largest relative error over the whole assembled Jacobian; infinity (and a test failure)
// when the term is malformed (no blocks, no rows, a column outside x, a non-finite entry, an
// undeclared dynamic coupling), so EXPECT_LT(maxJacobianError(...), tol) cannot pass then.
inline double maxJacobianError(const solve::Term& t, std::vector<double> x, double h = 1e-6) {
  const JacobianReport r = checkJacobian(t, std::move(x), HUGE_VAL, h);
  if (!r.ok) {
    ADD_FAILURE() << r.failure;
    return HUGE_VAL;
  }
  return r.maxError;
}

}  // namespace hexweb::test
