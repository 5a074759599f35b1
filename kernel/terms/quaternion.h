// Rotations from unnormalized quaternions, shared by the terms with a rotation among their
// auxiliary variables (circular: the circle's frame; congruent: the polyline's rigid motion).
#pragma once

#include <Eigen/Core>
#include <array>

namespace hexweb::terms {

// P(q) = |q|² R(q) for q = (w, x, y, z): quadratic in q, so R(q) = P(q) / |q|² for any q ≠ 0.
inline Eigen::Matrix3d quadraticRotation(double w, double x, double y, double z) {
  Eigen::Matrix3d P;
  P << w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y), 2 * (x * y + w * z),
      w * w - x * x + y * y - z * z, 2 * (y * z - w * x), 2 * (x * z - w * y), 2 * (y * z + w * x),
      w * w - x * x - y * y + z * z;
  return P;
}

// dP/dq_k for k = w, x, y, z.
inline std::array<Eigen::Matrix3d, 4> quadraticRotationDerivatives(double w, double x, double y,
                                                                   double z) {
  std::array<Eigen::Matrix3d, 4> d;
  d[0] << w, -z, y, z, w, -x, -y, x, w;
  d[1] << x, y, z, y, -x, -w, z, w, -x;
  d[2] << -y, x, w, x, y, z, -w, z, -y;
  d[3] << -z, -w, x, w, -z, y, x, y, z;
  for (auto& m : d) m *= 2.0;
  return d;
}

}  // namespace hexweb::terms
