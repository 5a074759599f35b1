#include "kernel/planar/cor4_constraints.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace hexweb::planar {

Cor4Constraints::Cor4Constraints(const PlanarWebSurface& web, const ParameterDomain& domain)
    : offsets_(web.poleOffsets()), numVariables_(web.numVariables()), domain_(domain) {
  const std::array<std::array<double, 2>, 3> range = {domain.u, domain.v, domain.w};
  // Per curve: the supports clipped to the domain range, or an empty interval.
  std::array<std::vector<int>, 3> live;
  for (int r = 0; r < 3; ++r) {
    const NormalPlaneFamily& C = web.curve(r);
    for (int j = 0; j < C.numDifferences(); ++j) {
      const auto s = C.differenceSupport(j);
      const std::array<double, 2> clip{std::max(s[0], range[r][0]), std::min(s[1], range[r][1])};
      supports_[r].push_back(clip);
      // Positive overlap only: a support that merely touches the range has B̃_j = 0 there.
      if (clip[0] < clip[1]) live[r].push_back(j);
    }
  }
  const double c = domain.c;
  for (int j : live[0])
    for (int k : live[1])
      for (int l : live[2]) {
        const double lo = supports_[0][j][0] + supports_[1][k][0] + supports_[2][l][0];
        const double hi = supports_[0][j][1] + supports_[1][k][1] + supports_[2][l][1];
        if (lo <= c && c <= hi) triples_.push_back({j, k, l});
      }
  if (triples_.empty()) {
    std::ostringstream s;
    s << "the plane u+v+w = c (c = " << c << ") misses every support box of the Cor. 4 triples "
      << "inside the domain u in [" << domain.u[0] << ", " << domain.u[1] << "], v in ["
      << domain.v[0] << ", " << domain.v[1] << "], w in [" << domain.w[0] << ", " << domain.w[1]
      << "]";
    throw std::invalid_argument(s.str());
  }
  const auto m = domain.centre();
  sign_ = web.denominator(m[0], m[1]) < 0.0 ? -1 : 1;
}

std::array<std::array<double, 2>, 3> Cor4Constraints::clippedBox(const Cor4Triple& t) const {
  return {supports_[0][t.j], supports_[1][t.k], supports_[2][t.l]};
}

void Cor4Constraints::evaluate(const double* x, double* det, double* jacobian) const {
  if (jacobian) std::fill(jacobian, jacobian + size() * numVariables_, 0.0);
  auto pole = [&](int r, int i) {
    return Eigen::Map<const Eigen::Vector3d>(x + 3 * (offsets_[r] + i));
  };
  for (int m = 0; m < size(); ++m) {
    const Cor4Triple& t = triples_[m];
    const int idx[3] = {t.j, t.k, t.l};
    Eigen::Vector3d d[3];
    for (int r = 0; r < 3; ++r) d[r] = pole(r, idx[r] + 1) - pole(r, idx[r]);
    det[m] = d[0].dot(d[1].cross(d[2]));
    if (!jacobian) continue;
    // ∂det/∂Δ1 = Δ2 × Δ3 (cyclic), and Δ_r = p_{i+1} − p_i.
    const Eigen::Vector3d g[3] = {d[1].cross(d[2]), d[2].cross(d[0]), d[0].cross(d[1])};
    double* row = jacobian + static_cast<size_t>(m) * numVariables_;
    for (int r = 0; r < 3; ++r)
      for (int a = 0; a < 3; ++a) {
        row[3 * (offsets_[r] + idx[r] + 1) + a] += g[r][a];
        row[3 * (offsets_[r] + idx[r]) + a] -= g[r][a];
      }
  }
}

Eigen::VectorXd Cor4Constraints::determinants(const Eigen::VectorXd& x) const {
  if (x.size() != numVariables_) throw std::invalid_argument("wrong pole vector size");
  Eigen::VectorXd d(size());
  evaluate(x.data(), d.data(), nullptr);
  return d;
}

Cor4Report Cor4Constraints::report(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd d = determinants(x);
  Cor4Report R;
  R.numTriples = size();
  R.sign = sign_;
  R.minSignedDet = (sign_ * d).minCoeff();
  R.maxSignedDet = (sign_ * d).maxCoeff();
  R.satisfied = R.minSignedDet > 0.0;
  for (int m = 0; m < size(); ++m)
    if (sign_ * d[m] <= 0.0) {
      R.firstOffending = triples_[m];
      R.offendingDet = d[m];
      break;
    }
  return R;
}

}  // namespace hexweb::planar
