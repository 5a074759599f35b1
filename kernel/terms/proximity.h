// f_prox, paper Sec. 3 "Reference Shape", in both variants:
//  - WebToReference: Σ_v dist(v, Φ)², linearized at the orthogonal projection v' of v onto Φ
//    as the signed distance along the unit direction n' from v' to v (the surface normal
//    where v' is inside a face): r = n'ᵀ(v - v'), equal to dist at v; 1 residual, 3 columns.
//  - ReferenceToWeb: ICP-style Σ_x ‖x - x'‖² over a dense sample x of Φ, x' the closest point
//    of the web's triangles written barycentrically in the triangle's vertices; per sample and
//    coordinate 1 residual, 3 columns. Closest points are recomputed in update().
#pragma once

#include <array>
#include <vector>

#include "kernel/reference/surface.h"
#include "kernel/solve/term.h"

namespace hexweb::terms {

class ProximityWebToReferenceTerm : public solve::Term {
 public:
  // `vertices`: ids of the web vertices that take part (usually all).
  ProximityWebToReferenceTerm(const reference::Surface& surface, const std::vector<int>& vertices);
  std::string name() const override { return "proximity"; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override;
  void update(const double* x) override;

 private:
  const reference::Surface& surface_;
  std::vector<Eigen::Vector3d> foot_, normal_;  // per block
};

class ProximityReferenceToWebTerm : public solve::Term {
 public:
  // F: #F by 3 triangles of the web; samples on the reference surface.
  ProximityReferenceToWebTerm(const Eigen::MatrixX3i& F, std::vector<Eigen::Vector3d> samples);
  std::string name() const override { return "proximity"; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override;
  void update(const double* x) override;
  bool dynamic() const override { return true; }
  void potentialPairs(std::vector<std::pair<int, int>>& pairs) const override;
  int summands() const override { return numBlocks() / 3; }

 private:
  Eigen::MatrixX3i F_;
  std::vector<Eigen::Vector3d> samples_;
  std::vector<Eigen::Vector3d> bary_;  // per sample
  reference::TriangleMeshIndex index_;
  bool built_ = false;
};

}  // namespace hexweb::terms
