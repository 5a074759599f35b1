#include "kernel/terms/geodesic.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <stdexcept>

namespace hexweb::terms {

namespace {

// Columns of the 6-ring block at v: v first, then e1..e6's far ends.
std::vector<int> ringColumns(const lattice::Lattice& L, int v) {
  std::vector<int> cols;
  cols.reserve(21);
  for (int c = 0; c < 3; ++c) cols.push_back(3 * v + c);
  for (int w : L.ring(v))
    for (int c = 0; c < 3; ++c) cols.push_back(3 * w + c);
  return cols;
}

// The six angles ω_k = ∠(e_k, e_{k+1}) at the block's vertex and their gradients with respect
// to e_k (ga) and e_{k+1} (gb).
struct RingAngles {
  std::array<double, 6> w;
  std::array<Eigen::Vector3d, 6> ga, gb;
};

RingAngles ringAngles(const double* x, const int* cols) {
  const Eigen::Vector3d v(x[cols[0]], x[cols[1]], x[cols[2]]);
  std::array<Eigen::Vector3d, 6> e;
  for (int k = 0; k < 6; ++k) {
    const int* c = cols + 3 + 3 * k;
    e[k] = Eigen::Vector3d(x[c[0]], x[c[1]], x[c[2]]) - v;
  }
  RingAngles a;
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d& p = e[k];
    const Eigen::Vector3d& q = e[(k + 1) % 6];
    const Eigen::Vector3d n = p.cross(q);
    const double s = n.norm(), c = p.dot(q);
    // atan2 keeps the angle accurate near 0 and π, where acos loses digits.
    a.w[k] = std::atan2(s, c);
    // ∂ω/∂p = -(n̂ × p)/|p|², ∂ω/∂q = (n̂ × q)/|q|²: in the plane of p and q, perpendicular to
    // each. For (near-)collinear edges the plane is undefined and any normal of p gives a
    // subgradient; keep it finite.
    Eigen::Vector3d nh;
    if (s > 1e-12 * p.norm() * q.norm() && s > 0.0)
      nh = n / s;
    else if (p.squaredNorm() > 0.0)
      nh = p.unitOrthogonal();
    else if (q.squaredNorm() > 0.0)
      nh = q.unitOrthogonal();
    else
      nh = Eigen::Vector3d::UnitX();  // both edges collapsed: any direction, the gradient is 0
    const double pp = std::max(p.squaredNorm(), 1e-300), qq = std::max(q.squaredNorm(), 1e-300);
    a.ga[k] = -nh.cross(p) / pp;
    a.gb[k] = nh.cross(q) / qq;
  }
  return a;
}

// r = scale · Σ_k coef_k ω_k and its Jacobian row (21 entries) into J.
double combine(const RingAngles& a, const std::array<double, 6>& coef, double scale, double* J) {
  double r = 0.0;
  for (int k = 0; k < 6; ++k) r += coef[k] * a.w[k];
  if (J) {
    std::array<Eigen::Vector3d, 7> g;  // per point: v, ring 0..5
    for (auto& gi : g) gi.setZero();
    for (int k = 0; k < 6; ++k) {
      if (coef[k] == 0.0) continue;
      const Eigen::Vector3d da = coef[k] * a.ga[k], db = coef[k] * a.gb[k];
      g[1 + k] += da;
      g[1 + (k + 1) % 6] += db;
      g[0] -= da + db;  // e_k = ring_k - v
    }
    for (int p = 0; p < 7; ++p)
      for (int c = 0; c < 3; ++c) J[3 * p + c] = scale * g[p][c];
  }
  return scale * r;
}

double inverseEdge(double e) {
  if (!(e > 0.0) || !std::isfinite(e))
    throw std::invalid_argument("geodesic term: the average edge length must be positive");
  return 1.0 / e;
}

}  // namespace

GeodesicTerm::GeodesicTerm(const lattice::Lattice& L, int family,
                           const std::vector<const lattice::Polyline*>& polylines, double e,
                           std::string label)
    : family_(family), invE_(inverseEdge(e)), name_(std::move(label)) {
  if (family < 1 || family > 3)
    throw std::invalid_argument("geodesic term: family must be 1, 2 or 3");
  if (name_.empty()) name_ = "geodesic L" + std::to_string(family);
  for (const lattice::Polyline* pl : polylines) {
    if (pl->family != family)
      throw std::invalid_argument("geodesic term: polyline of family " +
                                  std::to_string(pl->family) + " given for family " +
                                  std::to_string(family));
    // A vertex lies on one polyline per family, so no vertex is counted twice.
    for (int v : pl->vertices)
      if (L.isInterior(v)) addBlock(1, ringColumns(L, v));
  }
}

void GeodesicTerm::evaluateBlock(int b, const double* x, double* r, double* J) const {
  const RingAngles a = ringAngles(x, cols(b));
  // Angles r..r+2 (1-based, mod 6) on one side of e_r, e_{r+3}; r+3..r+5 on the other.
  std::array<double, 6> coef;
  for (int k = 0; k < 6; ++k) coef[(family_ - 1 + k) % 6] = k < 3 ? 1.0 : -1.0;
  r[0] = combine(a, coef, invE_, J);
}

GeodesicAllTerm::GeodesicAllTerm(const lattice::Lattice& L, double e, std::string label)
    : invE_(inverseEdge(e)), name_(std::move(label)) {
  for (int v = 0; v < L.numVertices(); ++v)
    if (L.isInterior(v)) addBlock(3, ringColumns(L, v));
}

void GeodesicAllTerm::evaluateBlock(int b, const double* x, double* r, double* J) const {
  const RingAngles a = ringAngles(x, cols(b));
  for (int i = 0; i < 3; ++i) {
    std::array<double, 6> coef{};
    coef[i] = 1.0;
    coef[i + 3] = -1.0;
    r[i] = combine(a, coef, invE_, J ? J + 21 * i : nullptr);
  }
}

}  // namespace hexweb::terms
