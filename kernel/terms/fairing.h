// f_fair,II and f_fair,III, paper Sec. 3 "Fairing": second and third differences of
// consecutive vertices of the given polylines, v0-2v1+v2 and v0-3v1+3v2-v3.
// One block per stencil and coordinate: 1 residual, order+1 columns.
#pragma once

#include <vector>

#include "kernel/lattice/lattice.h"
#include "kernel/solve/term.h"

namespace hexweb::terms {

class FairingTerm : public solve::Term {
 public:
  // order 2 or 3; closed polylines wrap around.
  FairingTerm(const std::vector<const lattice::Polyline*>& polylines, int order, std::string label);
  std::string name() const override { return name_; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override;
  // A stencil counts once, not once per coordinate.
  int summands() const override { return numBlocks() / 3; }

 private:
  int order_;
  std::string name_;
};

}  // namespace hexweb::terms
