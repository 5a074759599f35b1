#include "kernel/terms/local_planar.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hexweb::terms {

double localPlanarResidual(const double* v0, const double* v1, const double* v2, const double* v3,
                           double eta, double epsilon, double* grad) {
  using V3 = Eigen::Vector3d;
  const V3 p0(v0[0], v0[1], v0[2]), p1(v1[0], v1[1], v1[2]), p2(v2[0], v2[1], v2[2]),
      p3(v3[0], v3[1], v3[2]);
  const V3 a = p1 - p0, b = p3 - p2, c = p2 - p0;
  const V3 n = a.cross(b);
  const double aa = a.squaredNorm(), bb = b.squaredNorm();
  // Coincident vertices (a or b ≈ 0): no lines, no condition. Without this the residual is 0
  // but its gradient (b × c)/sqrt(ε) is huge (~1e9 per unit).
  if (!(aa * bb > std::max(epsilon, 1e-24 * (aa + bb) * (aa + bb)))) {
    if (grad)
      for (int i = 0; i < 12; ++i) grad[i] = 0.0;
    return 0.0;
  }
  const double s = c.dot(n);
  const double D2 = n.squaredNorm() + eta * eta * aa * bb + epsilon;
  const double D = std::sqrt(D2);
  const double r = s / D;
  if (grad) {
    // ds/da = b × c, ds/db = c × a, ds/dc = n; d(D²)/da = 2 (b × n + η²|b|² a),
    // d(D²)/db = 2 (n × a + η²|a|² b); dr = ds/D − s/(2D³) d(D²).
    const double k = s / (D2 * D);
    const V3 ga = b.cross(c) / D - k * (b.cross(n) + eta * eta * bb * a);
    const V3 gb = c.cross(a) / D - k * (n.cross(a) + eta * eta * aa * b);
    const V3 gc = n / D;
    const V3 g0 = -ga - gc, g1 = ga, g2 = gc - gb, g3 = gb;
    for (int i = 0; i < 3; ++i) {
      grad[i] = g0[i];
      grad[3 + i] = g1[i];
      grad[6 + i] = g2[i];
      grad[9 + i] = g3[i];
    }
  }
  return r;
}

LocalPlanarTerm::LocalPlanarTerm(const std::vector<const lattice::Polyline*>& polylines,
                                 double scale, std::string label, double eta)
    : eta_(eta), name_(std::move(label)) {
  if (!(scale > 0.0)) throw std::invalid_argument("local planar term: scale must be positive");
  if (!(eta >= 0.0)) throw std::invalid_argument("local planar term: eta must be >= 0");
  const double e = 1e-9 * scale * scale;
  epsilon_ = e * e;
  std::vector<int> cols(12);
  for (const lattice::Polyline* pl : polylines) {
    const int n = static_cast<int>(pl->vertices.size());
    if (n < 4) continue;
    const int quads = pl->closed ? n : n - 3;
    for (int s = 0; s < quads; ++s) {
      for (int k = 0; k < 4; ++k)
        for (int c = 0; c < 3; ++c) cols[3 * k + c] = 3 * pl->vertices[(s + k) % n] + c;
      addBlock(1, cols);
    }
  }
}

void LocalPlanarTerm::evaluateBlock(int b, const double* x, double* r, double* J) const {
  const int* c = cols(b);
  // Columns are consecutive per vertex (3v, 3v+1, 3v+2).
  r[0] = localPlanarResidual(x + c[0], x + c[3], x + c[6], x + c[9], eta_, epsilon_, J);
}

}  // namespace hexweb::terms
