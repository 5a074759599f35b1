// f_bdry, paper Sec. 3 "Reference Boundary", in both variants:
//  - Closest: Σ_x ‖x - x'‖² over samples x of the boundary curve ∂Φ, x' the closest point of
//    the web's boundary polyline, written as (1-t)·v_a + t·v_b; per sample and coordinate 1
//    residual, 2 columns; recomputed in update().
//  - Tangent: Σ_v dist(v, T_v')² over the web's boundary vertices, v' the projection of v onto
//    ∂Φ and T_v' its tangent line: residual (I - ttᵀ)(v - v'), 3 residuals, 3 columns (the
//    variant of Fig. 9).
#pragma once

#include <vector>

#include "kernel/reference/surface.h"
#include "kernel/solve/term.h"

namespace hexweb::terms {

class BoundaryClosestTerm : public solve::Term {
 public:
  // loop: web vertex ids of the boundary polyline in order (closed when `closed`).
  BoundaryClosestTerm(std::vector<int> loop, bool closed, std::vector<Eigen::Vector3d> samples);
  std::string name() const override { return "boundary"; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override;
  void update(const double* x) override;
  bool dynamic() const override { return true; }
  void potentialPairs(std::vector<std::pair<int, int>>& pairs) const override;
  int summands() const override { return numBlocks() / 3; }

 private:
  std::vector<int> loop_;
  bool closed_;
  std::vector<Eigen::Vector3d> samples_;
  std::vector<double> t_;  // per sample: parameter on its segment
};

class BoundaryTangentTerm : public solve::Term {
 public:
  BoundaryTangentTerm(const reference::BoundaryCurve& curve, const std::vector<int>& vertices);
  std::string name() const override { return "boundary"; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override;
  void update(const double* x) override;

 private:
  const reference::BoundaryCurve& curve_;
  std::vector<Eigen::Vector3d> foot_, tangent_;
};

}  // namespace hexweb::terms
