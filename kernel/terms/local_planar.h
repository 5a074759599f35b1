// The paper's alternative local planarity functional f̃_planar (Sec. 3.1, "An alternative local
// functional"): for every four consecutive vertices v0, v1, v2, v3 of a polyline, the distance
// δ of the lines v0 ∨ v1 and v2 ∨ v3, squared and summed. No auxiliary variables.
//
// With a = v1 − v0, b = v3 − v2, c = v2 − v0 and n = a × b the signed line distance is
// c·n / |n| = det[a, b, c] / |a × b|. Its degenerate case, parallel lines (|n| → 0: four
// vertices in a row on a straight line or on two parallel edges), has no limit: the distance
// jumps. The residual is regularized so that it stays smooth there:
//
//   δ_η = c·n / sqrt(|n|² + η²|a|²|b|² + ε),
//
// i.e. the denominator is |a||b| sqrt(sin²θ + η²) with θ the angle of the two lines: for
// θ ≫ η it is the line distance (relative error about η²/(2 sin²θ)), for θ → 0 it goes to 0
// smoothly (|δ_η| ≤ |c| always) instead of jumping. ε = (1e-9·scale²)² only keeps coincident
// vertices (a = 0 or b = 0) finite. The default η = 1e-2 (0.6°) is well below the angle of the
// first and third edge of a polyline that curves at all (fig06: several degrees), so the term is
// the paper's δ where planarity means something, and only straight runs (where f̃ = 0 does not
// imply planarity anyway, see the paper) are damped.
//
// Blocks: one per quadruple (closed polylines wrap around; polylines of fewer than 4 vertices
// have none), 1 residual, 12 columns v0..v3 (x, y, z each).
#pragma once

#include <string>
#include <vector>

#include "kernel/lattice/lattice.h"
#include "kernel/solve/term.h"

namespace hexweb::terms {

// δ_η of the lines v0∨v1 and v2∨v3 as above; `grad` (may be null) receives the 12 partial
// derivatives (v0, v1, v2, v3; x, y, z each). Coincident vertices (|a|²|b|² <= ε, or one edge
// vanishingly short against the other) give δ = 0 with a zero gradient.
double localPlanarResidual(const double* v0, const double* v1, const double* v2, const double* v3,
                           double eta, double epsilon, double* grad);

class LocalPlanarTerm : public solve::Term {
 public:
  static constexpr double kDefaultEta = 1e-2;
  // `scale` > 0: a typical edge length (for ε). Throws std::invalid_argument for scale <= 0 or
  // eta < 0.
  LocalPlanarTerm(const std::vector<const lattice::Polyline*>& polylines, double scale,
                  std::string label, double eta = kDefaultEta);
  std::string name() const override { return name_; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override;
  double eta() const { return eta_; }

 private:
  double eta_ = kDefaultEta;
  double epsilon_ = 0.0;
  std::string name_;
};

}  // namespace hexweb::terms
