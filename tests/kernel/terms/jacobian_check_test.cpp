// The Jacobian checker itself (tests/kernel/jacobian_check.h): deliberately broken terms built
// here must fail it, each for its own reason, and the correct one must pass.
#include "tests/kernel/jacobian_check.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

using namespace hexweb;

namespace {

// Second differences x[a] − 2 x[b] + x[c] of a chain of scalar variables, one block per
// stencil. The Defect switches on one mistake.
enum class Defect {
  None,
  DroppedColumn,   // the last stencil's block lists only a, b (reads x[c] all the same)
  WrongSign,       // block 2's entry of column b has the wrong sign
  SwappedColumns,  // block 1 writes the entries of a and c under each other's column
  ForgottenEntry,  // block 0 does not write its middle entry
  UndeclaredPair,  // dynamic, but potentialPairs leaves out the pairs of block 0
  NoBlocks,        // no blocks at all
};

class SecondDifferences : public solve::Term {
 public:
  SecondDifferences(int n, Defect defect) : defect_(defect) {
    if (defect == Defect::NoBlocks) return;
    for (int s = 0; s + 2 < n; ++s) {
      stencil_.push_back({s, s + 1, s + 2});
      const bool last = s + 3 == n;
      if (defect == Defect::DroppedColumn && last)
        addBlock(1, {s, s + 1});
      else
        addBlock(1, {s, s + 1, s + 2});
    }
  }
  std::string name() const override { return "second differences"; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override {
    const auto& st = stencil_[b];
    // The residual always reads all three variables, whatever the block lists.
    r[0] = x[st[0]] - 2.0 * x[st[1]] + x[st[2]] + 0.1 * x[st[1]] * x[st[1]];
    if (!J) return;
    const double da = 1.0, db = -2.0 + 0.2 * x[st[1]], dc = 1.0;
    J[0] = da;
    if (!(defect_ == Defect::ForgottenEntry && b == 0)) J[1] = db;
    if (numCols(b) == 3) J[2] = dc;
    if (defect_ == Defect::WrongSign && b == 2) J[1] = -db;
    if (defect_ == Defect::SwappedColumns && b == 1) J[0] = dc, J[2] = da + 0.5;
  }
  bool dynamic() const override { return defect_ == Defect::UndeclaredPair; }
  void potentialPairs(std::vector<std::pair<int, int>>& pairs) const override {
    for (int b = 1; b < numBlocks(); ++b)
      for (int p = 0; p < 3; ++p)
        for (int q = p + 1; q < 3; ++q) pairs.emplace_back(stencil_[b][p], stencil_[b][q]);
  }

 private:
  Defect defect_;
  std::vector<std::array<int, 3>> stencil_;
};

std::vector<double> point(int n) {
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k) x[k] = 0.3 * k * k - 0.7 * k + 0.2;
  return x;
}

// The check as it was before issue 17: each block against differences in its own columns only.
double blockLocalError(const solve::Term& t, std::vector<double> x, double h = 1e-6) {
  double worst = 0.0;
  for (int b = 0; b < t.numBlocks(); ++b) {
    const int m = t.numCols(b);
    std::vector<double> r(1), J(m), rp(1), rm(1);
    t.evaluateBlock(b, x.data(), r.data(), J.data());
    for (int k = 0; k < m; ++k) {
      const int c = t.cols(b)[k];
      const double x0 = x[c];
      x[c] = x0 + h;
      t.evaluateBlock(b, x.data(), rp.data(), nullptr);
      x[c] = x0 - h;
      t.evaluateBlock(b, x.data(), rm.data(), nullptr);
      x[c] = x0;
      worst = std::max(worst, std::abs((rp[0] - rm[0]) / (2 * h) - J[k]));
    }
  }
  return worst;
}

constexpr int kN = 7;

}  // namespace

TEST(JacobianCheck, CorrectTermPasses) {
  SecondDifferences t(kN, Defect::None);
  ASSERT_EQ(t.numBlocks(), kN - 2);
  const test::JacobianReport r = test::checkJacobian(t, point(kN), 1e-7);
  EXPECT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.rows, kN - 2);
  EXPECT_EQ(r.cols, kN);
  EXPECT_LT(r.maxError, 1e-7);
  EXPECT_TRUE(test::jacobianMatches(t, point(kN), 1e-7));
}

TEST(JacobianCheck, DroppedColumnFails) {
  SecondDifferences t(kN, Defect::DroppedColumn);
  // The old block-local check never perturbs the dropped column and passes.
  EXPECT_LT(blockLocalError(t, point(kN)), 1e-7);
  const test::JacobianReport r = test::checkJacobian(t, point(kN), 1e-7);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.worstBlock, kN - 3);
  EXPECT_EQ(r.worstCol, kN - 1);
  EXPECT_NEAR(r.worstFd, 1.0, 1e-8);
  EXPECT_EQ(r.worstAnalytic, 0.0);
  EXPECT_NE(r.failure.find("is not among the block's columns"), std::string::npos) << r.failure;
  EXPECT_NONFATAL_FAILURE(EXPECT_TRUE(test::jacobianMatches(t, point(kN), 1e-7)),
                          "is not among the block's columns");
}

TEST(JacobianCheck, WrongSignInOneBlockFails) {
  SecondDifferences t(kN, Defect::WrongSign);
  const test::JacobianReport r = test::checkJacobian(t, point(kN), 1e-7);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.worstBlock, 2);
  EXPECT_EQ(r.worstCol, 3);  // block 2's middle variable
  EXPECT_NEAR(r.worstAnalytic, -r.worstFd, 1e-8);
  EXPECT_NONFATAL_FAILURE(EXPECT_TRUE(test::jacobianMatches(t, point(kN), 1e-7)),
                          "of block 2, column 3");
}

TEST(JacobianCheck, EntriesUnderTheWrongColumnFail) {
  SecondDifferences t(kN, Defect::SwappedColumns);
  const test::JacobianReport r = test::checkJacobian(t, point(kN), 1e-7);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.worstBlock, 1);
}

TEST(JacobianCheck, ForgottenEntryFails) {
  SecondDifferences t(kN, Defect::ForgottenEntry);
  const test::JacobianReport r = test::checkJacobian(t, point(kN), 1e-7);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("not written"), std::string::npos) << r.failure;
}

TEST(JacobianCheck, UndeclaredDynamicCouplingFails) {
  SecondDifferences t(kN, Defect::UndeclaredPair);
  // The derivatives themselves are right; the solver's pattern would have no place for block 0.
  EXPECT_LT(blockLocalError(t, point(kN)), 1e-7);
  const test::JacobianReport r = test::checkJacobian(t, point(kN), 1e-7);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("dynamic block 0 couples columns (0, 1)"), std::string::npos)
      << r.failure;
}

TEST(JacobianCheck, TermWithoutBlocksFails) {
  SecondDifferences t(kN, Defect::NoBlocks);
  const test::JacobianReport r = test::checkJacobian(t, point(kN), 1e-7);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("no blocks"), std::string::npos) << r.failure;
  // The old return value for such a term was 0, a pass; now it is a failure and infinity.
  double e = 0.0;
  EXPECT_NONFATAL_FAILURE(e = test::maxJacobianError(t, point(kN)), "no blocks");
  EXPECT_EQ(e, HUGE_VAL);
}

TEST(JacobianCheck, ColumnOutsideTheVariablesFails) {
  SecondDifferences t(kN, Defect::None);
  const test::JacobianReport r = test::checkJacobian(t, point(kN - 1), 1e-7);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("is not a variable"), std::string::npos) << r.failure;
}
