// f_geod(L_r) and f_geod^all, paper Sec. 3.2, eq. (10) (straightest geodesics [PS98]): at an
// interior vertex v with edges e1..e6 (e_r, e_{r+3} in E_r) and angles ω_k = ∠(e_k, e_{k+1}),
// the polyline of family r through v is geodesic when ω_r + ω_{r+1} + ω_{r+2} equals
// ω_{r+3} + ω_{r+4} + ω_{r+5}. Residuals are divided by the average edge length e, so the
// energy carries the paper's 1/e² factor. Blocks: one per interior vertex of the selected
// polylines, columns v and its six ring neighbours e1..e6 (21 columns, 3 per point).
// Boundary vertices contribute nothing (eq. (10) cannot be evaluated there).
#pragma once

#include <string>
#include <vector>

#include "kernel/lattice/lattice.h"
#include "kernel/solve/term.h"

namespace hexweb::terms {

class GeodesicTerm : public solve::Term {
 public:
  // family 1..3; `polylines` must belong to that family of L (every k-th selection or all);
  // e > 0 is the web's average edge length. An empty label gives "geodesic L<family>".
  // Throws std::invalid_argument on a bad family, a foreign polyline or e <= 0.
  GeodesicTerm(const lattice::Lattice& L, int family,
               const std::vector<const lattice::Polyline*>& polylines, double e,
               std::string label = "");
  std::string name() const override { return name_; }
  // 1 residual: (ω_r + ω_{r+1} + ω_{r+2} - ω_{r+3} - ω_{r+4} - ω_{r+5}) / e.
  void evaluateBlock(int b, const double* x, double* r, double* J) const override;
  // One summand per residual (paper Fig. 11 caption).
  int summands() const override { return numResiduals(); }
  int family() const { return family_; }
  // Vertex of block b.
  int vertex(int b) const { return cols(b)[0] / 3; }

 private:
  int family_;
  double invE_;
  std::string name_;
};

// f_geod^all: all three families geodesic ⇔ ω_i = ω_{i+3}, i = 1, 2, 3. One block of 3
// residuals (ω_i - ω_{i+3}) / e per interior vertex of L, same 21 columns as GeodesicTerm.
class GeodesicAllTerm : public solve::Term {
 public:
  // Throws std::invalid_argument when e <= 0.
  GeodesicAllTerm(const lattice::Lattice& L, double e, std::string label = "geodesic all");
  std::string name() const override { return name_; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override;
  int summands() const override { return numResiduals(); }
  int vertex(int b) const { return cols(b)[0] / 3; }

 private:
  double invE_;
  std::string name_;
};

}  // namespace hexweb::terms
