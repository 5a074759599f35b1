// A solve test's check that its result is not degenerate (rows shrunk onto a point, a web
// collapsed to a line), shared by the term tests whose residuals such a result would satisfy.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "kernel/lattice/lattice.h"

namespace hexweb {

// Non-degenerate results: every row of family r keeps its length within 10% of the start, and
// the bounding box (its diagonal and each side) keeps its size within 10%.
inline void expectShapeKept(const lattice::Lattice& L, int r, const Eigen::MatrixX3d& start,
                            const Eigen::MatrixX3d& end) {
  auto length = [](const lattice::Polyline& pl, const Eigen::MatrixX3d& P) {
    double l = 0.0;
    for (size_t k = 1; k < pl.vertices.size(); ++k)
      l += (P.row(pl.vertices[k]) - P.row(pl.vertices[k - 1])).norm();
    return l;
  };
  for (const auto& pl : L.polylines(r)) {
    const double l0 = length(pl, start), l1 = length(pl, end);
    EXPECT_NEAR(l1, l0, 0.1 * l0) << "row " << pl.index;
  }
  const Eigen::RowVector3d s0 = start.colwise().maxCoeff() - start.colwise().minCoeff(),
                           s1 = end.colwise().maxCoeff() - end.colwise().minCoeff();
  EXPECT_NEAR(s1.norm(), s0.norm(), 0.1 * s0.norm());
  for (int c = 0; c < 3; ++c)
    if (s0[c] > 0.1 * s0.norm()) {
      EXPECT_NEAR(s1[c], s0[c], 0.1 * s0[c]) << "side " << c;
    }
}

}  // namespace hexweb
