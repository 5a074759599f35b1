// Compares a term's analytic Jacobian with central finite differences at x (Ceres'
// GradientChecker habit). Returns the largest relative error over all blocks.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "kernel/solve/term.h"

namespace hexweb::test {

inline double maxJacobianError(const solve::Term& t, std::vector<double> x, double h = 1e-6) {
  double worst = 0.0;
  for (int b = 0; b < t.numBlocks(); ++b) {
    const int rows = t.rows(b), m = t.numCols(b);
    std::vector<double> r(rows), J(static_cast<size_t>(rows) * m, std::nan("")), rp(rows), rm(rows);
    t.evaluateBlock(b, x.data(), r.data(), J.data());
    for (double v : J) EXPECT_TRUE(std::isfinite(v)) << t.name() << " block " << b;
    for (int k = 0; k < m; ++k) {
      const int c = t.cols(b)[k];
      const double x0 = x[c];
      x[c] = x0 + h;
      t.evaluateBlock(b, x.data(), rp.data(), nullptr);
      x[c] = x0 - h;
      t.evaluateBlock(b, x.data(), rm.data(), nullptr);
      x[c] = x0;
      for (int i = 0; i < rows; ++i) {
        const double fd = (rp[i] - rm[i]) / (2.0 * h);
        // A column that appears twice in a block gets the sum of its entries.
        double analytic = 0.0;
        for (int k2 = 0; k2 < m; ++k2)
          if (t.cols(b)[k2] == c) analytic += J[i * m + k2];
        worst = std::max(worst, std::abs(fd - analytic) / std::max(1.0, std::abs(fd)));
      }
    }
  }
  return worst;
}

}  // namespace hexweb::test
