#include "kernel/terms/fairing.h"

#include <stdexcept>

namespace hexweb::terms {

namespace {
constexpr double kCoef2[3] = {1.0, -2.0, 1.0};
constexpr double kCoef3[4] = {1.0, -3.0, 3.0, -1.0};
}  // namespace

FairingTerm::FairingTerm(const std::vector<const lattice::Polyline*>& polylines, int order,
                         std::string label)
    : order_(order), name_(std::move(label)) {
  if (order != 2 && order != 3) throw std::invalid_argument("FairingTerm: order must be 2 or 3");
  const int len = order + 1;
  std::vector<int> cols(len);
  for (const lattice::Polyline* pl : polylines) {
    const int n = static_cast<int>(pl->vertices.size());
    const int stencils = pl->closed ? (n >= len ? n : 0) : n - order;
    for (int s = 0; s < stencils; ++s)
      for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < len; ++k) cols[k] = 3 * pl->vertices[(s + k) % n] + c;
        addBlock(1, cols);
      }
  }
}

void FairingTerm::evaluateBlock(int b, const double* x, double* r, double* J) const {
  const double* coef = order_ == 2 ? kCoef2 : kCoef3;
  const int* c = cols(b);
  double sum = 0.0;
  for (int k = 0; k <= order_; ++k) sum += coef[k] * x[c[k]];
  r[0] = sum;
  if (J)
    for (int k = 0; k <= order_; ++k) J[k] = coef[k];
}

}  // namespace hexweb::terms
