// f_prox, paper Sec. 3 "Reference Shape", in both variants:
//  - WebToReference: Σ_v dist(v, Φ)², linearized at the orthogonal projection v' of v onto Φ
//    as the signed distance along the unit direction n' from v' to v (the surface normal
//    where v' is inside a face): r = n'ᵀ(v - v'), equal to dist at v. Where v' is on Φ's
//    border and v is off the normal there by more than 15 degrees, the distance to the border's
//    tangent line through v' (a corner: to v'), which has the same value at v: a vertex past
//    the border that moves across the border line moves away
//    from it, which the distance along n' alone does not see (measured: planarity and fairing
//    then held 85 vertices of an 80k-vertex dome web 3 mm past its border, E stalled at 7e-9
//    instead of 1.2e-11), while it may still slide along the border. 3 residuals (inside the
//    2nd and 3rd are zero), 3 columns.
//  - ReferenceToWeb: Σ_x dist(x, Ψ)² over a dense sample x of Φ, by CurveOnWebTerm below (the
//    same expression as the paper's f_bdry with the boundary curve's samples).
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
  // Of the last update(), per block: the vertex's position and its distance to the surface.
  const std::vector<Eigen::Vector3d>& updatedAt() const { return at_; }
  const std::vector<double>& distances() const { return distance_; }

 private:
  const reference::Surface& surface_;
  std::vector<Eigen::Vector3d> foot_, at_;  // per block
  // Per block, rows: n'; and on Φ's border the direction across the border line (or, at a
  // corner, two directions across n'); zero rows otherwise.
  std::vector<Eigen::Matrix3d> directions_;
  std::vector<double> distance_;
};

// The paper's f_bdry, ∫ dist(x, Ψ)² over the boundary curve, for a web reaching past the curve,
// and likewise f_prox over samples of the reference surface ("reference-to-web"): each sample x
// against its closest point p on the web, by the distance to the tangent plane there, n·(p − x) (n:
// the triangle's normal, held with the closest point until the next update). Unlike the
// point-to-point form ‖x − p‖ the web may slide along the curve freely, which a geodesic web needs
// (point to point converges at about 1% per iteration). Where the closest point is on the web's
// border (the curve ran off the web) the in-plane components count too, so the web is pulled back
// under the curve. Three rows per sample.
class CurveOnWebTerm : public solve::Term {
 public:
  CurveOnWebTerm(const Eigen::MatrixX3i& F, std::vector<Eigen::Vector3d> samples,
                 std::string label = "boundary");
  std::string name() const override { return name_; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override;
  void update(const double* x) override;
  bool dynamic() const override { return true; }
  void potentialPairs(std::vector<std::pair<int, int>>& pairs) const override;

 private:
  Eigen::MatrixX3i F_;
  std::vector<Eigen::Vector3d> samples_;
  std::vector<Eigen::Vector3d> bary_;        // per sample
  std::vector<Eigen::Matrix3d> directions_;  // per sample: rows n, and t1, t2 (or 0)
  reference::MeshBorder border_;
  reference::TriangleMeshIndex index_;
  bool built_ = false;
  std::string name_;
};

}  // namespace hexweb::terms
