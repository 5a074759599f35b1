// Cor. 4: the sufficient conditions det(Δp_j¹, Δp_k², Δp_l³) > 0 (or all < 0) for a web
// without points at infinity, kept only for the triples (j,k,l) whose support box of
// B̃_j(u)B̃_k(v)B̃_l(w) meets the plane u+v+w = c inside the parameter domain.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "kernel/planar/planar_web_surface.h"

namespace hexweb::planar {

// Indices into the difference lists Δp^1, Δp^2, Δp^3 (eq. 5).
struct Cor4Triple {
  int j = 0, k = 0, l = 0;
};

struct Cor4Report {
  int numTriples = 0;
  int sign = 1;               // reference sign: of det(ċ1,ċ2,ċ3) at the domain centre
  bool satisfied = false;     // sign·det > 0 for every triple
  double minSignedDet = 0.0;  // min over triples of sign·det
  double maxSignedDet = 0.0;
  std::optional<Cor4Triple> firstOffending;  // first triple (in order) with sign·det <= 0
  double offendingDet = 0.0;
};

class Cor4Constraints {
 public:
  // Throws std::invalid_argument if the plane meets no support box inside the domain.
  Cor4Constraints(const PlanarWebSurface& web, const ParameterDomain& domain);

  // Triples in lexicographic (j,k,l) order.
  const std::vector<Cor4Triple>& triples() const { return triples_; }
  int size() const { return static_cast<int>(triples_.size()); }
  int sign() const { return sign_; }
  // Support box of B̃_j B̃_k B̃_l clipped to the domain's u, v, w ranges.
  std::array<std::array<double, 2>, 3> clippedBox(const Cor4Triple& t) const;

  // Determinants for a pole vector x (PlanarWebSurface::poleVector layout); when `jacobian` is
  // non-null it gets size() by x.size() derivatives (row-major, d det / d x).
  void evaluate(const double* x, double* det, double* jacobian) const;
  Eigen::VectorXd determinants(const Eigen::VectorXd& x) const;
  Cor4Report report(const Eigen::VectorXd& x) const;

 private:
  std::array<int, 3> offsets_;
  int numVariables_;
  ParameterDomain domain_;
  std::array<std::vector<std::array<double, 2>>, 3> supports_;
  std::vector<Cor4Triple> triples_;
  int sign_ = 1;
};

}  // namespace hexweb::planar
