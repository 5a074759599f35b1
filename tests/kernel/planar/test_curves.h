// Random and fixed curve triples shared by the planar and deform tests.
#pragma once

#include <random>

#include "kernel/planar/planar_web_surface.h"

namespace hexweb::planar::testing {

// Curve r runs roughly along direction dirs[r]: poles j·dir + noise (so det(Δp) ≈ det(dirs)
// for small noise), degree 3 with `numPoles` poles and random interior knots on [0, 1].
inline NormalPlaneFamily randomCurve(std::mt19937& rng, const Eigen::Vector3d& dir, int numPoles,
                                     double noise, bool bezier) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<Eigen::Vector3d> P;
  const Eigen::Vector3d base(U(rng), U(rng), U(rng));
  for (int j = 0; j < numPoles; ++j)
    P.push_back(base + j * dir / (numPoles - 1) * 2.0 +
                noise * Eigen::Vector3d(U(rng), U(rng), U(rng)));
  if (bezier) return NormalPlaneFamily::bezier(P);
  const int degree = 3;
  const int interior = numPoles - degree - 1;
  std::vector<double> knots{0.0};
  std::vector<double> cuts;
  for (int k = 0; k < interior; ++k)
    cuts.push_back(0.15 + 0.7 * (k + 0.5 + 0.4 * U(rng)) / interior);
  std::sort(cuts.begin(), cuts.end());
  for (double t : cuts) knots.push_back(t);
  knots.push_back(1.0);
  std::vector<int> mults(knots.size(), 1);
  mults.front() = mults.back() = degree + 1;
  return NormalPlaneFamily::bspline(degree, P, knots, mults);
}

// A web with curves along the three coordinate axes, bent a little (Fig. 5-like).
inline PlanarWebSurface fig5Web() {
  auto bsp = [](std::vector<Eigen::Vector3d> P) {
    return NormalPlaneFamily::bspline(3, P, {0.0, 0.5, 1.0}, {4, 1, 4});
  };
  return PlanarWebSurface(
      {bsp({{0, 0, 0}, {0.5, 0.1, 0.2}, {1.0, -0.1, 0.4}, {1.5, 0.2, 0.3}, {2.0, 0.0, 0.0}}),
       bsp({{0, 0, 0}, {0.1, 0.5, -0.2}, {-0.2, 1.0, 0.1}, {0.1, 1.5, 0.3}, {0.0, 2.0, 0.1}}),
       bsp({{0.2, 0.1, 0}, {0.3, -0.1, 0.5}, {0.0, 0.2, 1.0}, {-0.2, 0.1, 1.5}, {0.1, 0.0, 2.0}})},
      1.5);
}

}  // namespace hexweb::planar::testing
