// Test oracles for the quality figures (docs/ARCHITECTURE.md, "Definitions of the reported
// quality"), written to share nothing with kernel/analysis/quality.cpp, kernel/lattice or any
// other hexweb code: only Eigen's fixed-size arithmetic, no Eigen decompositions. Where the
// definition fixes a computation (a PCA plane, a Pratt circle) the oracle reaches it by another
// method than production:
//  - angles: Kahan's half-angle formula 2·atan2(|â − b̂|, |â + b̂|) (production: atan2 of the
//    cross and dot products);
//  - PCA plane and line: cyclic Jacobi rotations on the 3x3 scatter matrix (production: Eigen's
//    tridiagonal QL solver);
//  - vertical planes: the 2x2 principal axis in closed form, θ = atan2(2b, a − c)/2;
//  - Pratt circle: Chernov's Newton iteration on Pratt's characteristic polynomial (production:
//    a 4x4 generalized eigenproblem);
//  - fairness: iterated first differences (production: the binomial stencil);
//  - distances: Ericson's point-triangle closest point by Voronoi regions, brute force.
// tests/kernel/analysis/oracle_test.cpp checks these against closed forms.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace hexweb::oracle {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// ---- angles and κg -----------------------------------------------------------------------------

// The angle between a and b in [0, π] (Kahan).
inline double angle(const Vector3d& a, const Vector3d& b) {
  const Vector3d ua = a / a.norm(), ub = b / b.norm();
  return 2.0 * std::atan2((ua - ub).norm(), (ua + ub).norm());
}

// κg at a vertex from its ring edges e[k] = p_k − v, k = 0..5 in the order e1..e6, for family
// r = 1..3: |θ₊ − θ₋| / (|e_r| + |e_{r+3}|), θ₊ = ω_r + ω_{r+1} + ω_{r+2}, ω_k = ∠(e_k, e_{k+1}).
inline double kappaG(const std::array<Vector3d, 6>& e, int r) {
  std::array<double, 6> w;
  for (int k = 0; k < 6; ++k) w[k] = angle(e[k], e[(k + 1) % 6]);
  const int a = r - 1;
  double plus = 0.0, minus = 0.0;
  for (int k = 0; k < 3; ++k) plus += w[(a + k) % 6], minus += w[(a + 3 + k) % 6];
  return std::abs(plus - minus) / (e[a].norm() + e[(a + 3) % 6].norm());
}

// ---- symmetric 3x3 eigenproblem by Jacobi rotations --------------------------------------------

struct Eigen3 {
  Vector3d values;   // ascending
  Matrix3d vectors;  // columns, matching values
};

inline Eigen3 jacobiEigen(Matrix3d A) {
  Matrix3d Q = Matrix3d::Identity();
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = A(0, 1) * A(0, 1) + A(0, 2) * A(0, 2) + A(1, 2) * A(1, 2);
    const double diag = A(0, 0) * A(0, 0) + A(1, 1) * A(1, 1) + A(2, 2) * A(2, 2);
    if (off <= 1e-34 * diag || off == 0.0) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (A(p, q) == 0.0) continue;
        // The rotation that zeroes A(p, q) (Golub & Van Loan, Alg. 8.4.1).
        const double tau = (A(q, q) - A(p, p)) / (2.0 * A(p, q));
        const double t = (tau >= 0 ? 1.0 : -1.0) / (std::abs(tau) + std::sqrt(1.0 + tau * tau));
        const double c = 1.0 / std::sqrt(1.0 + t * t), s = t * c;
        Matrix3d J = Matrix3d::Identity();
        J(p, p) = c, J(q, q) = c, J(p, q) = s, J(q, p) = -s;
        A = J.transpose() * A * J;
        A(p, q) = A(q, p) = 0.0;
        Q = Q * J;
      }
  }
  std::array<int, 3> order = {0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return A(a, a) < A(b, b); });
  Eigen3 e;
  for (int k = 0; k < 3; ++k) {
    e.values[k] = A(order[k], order[k]);
    e.vectors.col(k) = Q.col(order[k]);
  }
  return e;
}

// Principal axes of points: the centroid, the normal of the least-squares plane (smallest
// spread) and the direction of the least-squares line (largest spread).
struct Axes {
  Vector3d mean = Vector3d::Zero(), normal = Vector3d::UnitZ(), line = Vector3d::UnitX(),
           middle = Vector3d::UnitY();
  Vector3d spread = Vector3d::Zero();  // eigenvalues of the scatter matrix, ascending
};

inline Axes principalAxes(const std::vector<Vector3d>& P) {
  Axes ax;
  if (P.empty()) return ax;
  for (const auto& p : P) ax.mean += p;
  ax.mean /= static_cast<double>(P.size());
  Matrix3d C = Matrix3d::Zero();
  for (const auto& p : P) {
    const Vector3d d = p - ax.mean;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) C(i, j) += d[i] * d[j];
  }
  const Eigen3 e = jacobiEigen(C);
  ax.normal = e.vectors.col(0).normalized();
  ax.middle = e.vectors.col(1).normalized();
  ax.line = e.vectors.col(2).normalized();
  ax.spread = e.values;
  return ax;
}

// ---- the figures of one polyline ---------------------------------------------------------------

// Max distance of the points to their least-squares plane; 0 below 4 points.
inline double planarity(const std::vector<Vector3d>& P) {
  if (P.size() < 4) return 0.0;
  const Axes ax = principalAxes(P);
  double m = 0.0;
  for (const auto& p : P) m = std::max(m, std::abs(ax.normal.dot(p - ax.mean)));
  return m;
}

// Max |z − mean z|.
inline double horizontality(const std::vector<Vector3d>& P) {
  if (P.empty()) return 0.0;
  double z = 0.0;
  for (const auto& p : P) z += p.z();
  z /= static_cast<double>(P.size());
  double m = 0.0;
  for (const auto& p : P) m = std::max(m, std::abs(p.z() - z));
  return m;
}

// Max xy distance to the least-squares line of the xy projections; 0 below 3 points.
inline double verticality(const std::vector<Vector3d>& P) {
  if (P.size() < 3) return 0.0;
  Vector2d mean = Vector2d::Zero();
  for (const auto& p : P) mean += p.head<2>();
  mean /= static_cast<double>(P.size());
  double a = 0, b = 0, c = 0;
  for (const auto& p : P) {
    const Vector2d d = p.head<2>() - mean;
    a += d.x() * d.x(), b += d.x() * d.y(), c += d.y() * d.y();
  }
  const double theta = 0.5 * std::atan2(2.0 * b, a - c);  // direction of the largest spread
  const Vector2d n(-std::sin(theta), std::cos(theta));
  double m = 0.0;
  for (const auto& p : P) m = std::max(m, std::abs(n.dot(p.head<2>() - mean)));
  return m;
}

// Pratt's circle [Pra87] of planar points by Chernov's Newton iteration ("CircleFitByPratt",
// N. Chernov, Circular and linear regression, 2010): the root of the characteristic
// polynomial nearest 0 from the right, then the centre in closed form.
struct Circle2 {
  Vector2d centre = Vector2d::Zero();
  double radius = 0.0;
  bool ok = false;
};

inline Circle2 prattCircle(const std::vector<Vector2d>& q) {
  Circle2 c;
  const double n = static_cast<double>(q.size());
  if (q.size() < 3) return c;
  Vector2d mean = Vector2d::Zero();
  for (const auto& p : q) mean += p;
  mean /= n;
  double Mxx = 0, Myy = 0, Mxy = 0, Mxz = 0, Myz = 0, Mzz = 0;
  for (const auto& p : q) {
    const double x = p.x() - mean.x(), y = p.y() - mean.y(), z = x * x + y * y;
    Mxx += x * x, Myy += y * y, Mxy += x * y, Mxz += x * z, Myz += y * z, Mzz += z * z;
  }
  Mxx /= n, Myy /= n, Mxy /= n, Mxz /= n, Myz /= n, Mzz /= n;
  const double Mz = Mxx + Myy, Cov = Mxx * Myy - Mxy * Mxy;
  const double A2 = 4 * Cov - 3 * Mz * Mz - Mzz;
  const double A1 = Mzz * Mz + 4 * Cov * Mz - Mxz * Mxz - Myz * Myz - Mz * Mz * Mz;
  const double A0 =
      Mxz * Mxz * Myy + Myz * Myz * Mxx - Mzz * Cov - 2 * Mxz * Myz * Mxy + Mz * Mz * Cov;
  // Newton from 0 descends monotonically to the root (Chernov); stop at convergence or where
  // round-off no longer lets |P| decrease.
  const auto P = [&](double t) { return A0 + t * (A1 + t * (A2 + 4 * t * t)); };
  double x = 0.0, y = P(0.0);
  for (int it = 0; it < 100 && y != 0.0; ++it) {
    const double dy = A1 + x * (2 * A2 + 16 * x * x);
    const double xNew = x - y / dy;
    if (!std::isfinite(xNew) || xNew < 0) break;
    const double yNew = P(xNew);
    if (std::abs(yNew) > std::abs(y)) break;
    const bool done = std::abs(xNew - x) <= 1e-15 * std::abs(xNew);
    x = xNew, y = yNew;
    if (done) break;
  }
  const double det = x * x - x * Mz + Cov;
  if (!(std::abs(det) > 0)) return c;
  const Vector2d centre((Mxz * (Myy - x) - Myz * Mxy) / det / 2,
                        (Myz * (Mxx - x) - Mxz * Mxy) / det / 2);
  c.centre = centre + mean;
  c.radius = std::sqrt(centre.squaredNorm() + Mz + 2 * x);
  c.ok = std::isfinite(c.radius);
  return c;
}

// Circularity: the max of the distance to the least-squares plane and of | |p' − c| − r | for
// the Pratt circle of the projections p'; at most the max distance to the least-squares line (a
// line is a circle too). 0 below 4 points.
inline double circularity(const std::vector<Vector3d>& P) {
  if (P.size() < 4) return 0.0;
  const Axes ax = principalAxes(P);
  const Vector3d u = ax.line, v = ax.normal.cross(ax.line).normalized();
  std::vector<Vector2d> q;
  double plane = 0.0, line = 0.0;
  for (const auto& p : P) {
    const Vector3d d = p - ax.mean;
    plane = std::max(plane, std::abs(ax.normal.dot(d)));
    line = std::max(line, (d - u.dot(d) * u).norm());
    q.emplace_back(u.dot(d), v.dot(d));
  }
  const Circle2 c = prattCircle(q);
  if (!c.ok) return line;
  double m = plane;
  for (const auto& p : q) m = std::max(m, std::abs((p - c.centre).norm() - c.radius));
  return std::min(m, line);
}

// Max norm of the order-th differences (2 or 3) of consecutive points, by repeated first
// differences; closed polylines wrap around (order 3 needs 4 points).
inline double fairness(const std::vector<Vector3d>& P, bool closed, int order) {
  const int n = static_cast<int>(P.size());
  if (closed && n < order + 1) return 0.0;
  std::vector<Vector3d> d = P;
  if (closed)  // the first `order` points again at the end: each start gets its stencil
    for (int k = 0; k < order; ++k) d.push_back(P[k]);
  for (int k = 0; k < order; ++k) {
    std::vector<Vector3d> next;
    for (size_t s = 0; s + 1 < d.size(); ++s) next.push_back(d[s + 1] - d[s]);
    d = next;
  }
  double m = 0.0;
  for (const auto& x : d) m = std::max(m, x.norm());
  return m;
}

// ---- distances ---------------------------------------------------------------------------------

inline double pointSegmentDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Exact point-triangle distance (closest point by Voronoi regions, Ericson, RTCD 5.1.5).
inline double pointTriangleDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                                    const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

// n points of the polygon `points` at equal arc-length spacing, as the quality figures sample a
// boundary curve (reference::BoundaryCurve::sampleUniform, documented there): closed polygons
// from the first point at spacing L/n without repeating it, open ones from the first to the last
// point at spacing L/(n − 1). Consecutive duplicates and a closing repeat are dropped first.
inline std::vector<Vector3d> arcLengthSamples(std::vector<Vector3d> points, bool closed, int n) {
  std::vector<Vector3d> P;
  for (const auto& p : points)
    if (P.empty() || (p - P.back()).norm() > 0) P.push_back(p);
  if (closed && P.size() > 1 && (P.back() - P.front()).norm() == 0) P.pop_back();
  const size_t segs = closed ? P.size() : P.size() - 1;
  std::vector<double> at(segs + 1, 0.0);
  for (size_t k = 0; k < segs; ++k) at[k + 1] = at[k] + (P[(k + 1) % P.size()] - P[k]).norm();
  const double L = at[segs];
  std::vector<Vector3d> out;
  size_t k = 0;
  for (int m = 0; m < n; ++m) {
    const double s = closed ? L * m / n : (n > 1 ? L * m / (n - 1) : 0.0);
    while (k + 1 < segs && at[k + 1] <= s) ++k;
    const double len = at[k + 1] - at[k];
    const double t = len > 0 ? std::clamp((s - at[k]) / len, 0.0, 1.0) : 0.0;
    out.push_back(P[k] + t * (P[(k + 1) % P.size()] - P[k]));
  }
  return out;
}

// A triangle mesh.
struct Mesh {
  std::vector<Vector3d> V;
  std::vector<std::array<int, 3>> F;
};

// Max over the points of the distance to the nearest triangle: brute force, with a
// bounding-sphere test to skip triangles that cannot be nearer than the best so far.
inline double maxDistanceToMesh(const std::vector<Vector3d>& pts, const Mesh& m) {
  std::vector<Vector3d> centre(m.F.size());
  std::vector<double> radius(m.F.size());
  for (size_t t = 0; t < m.F.size(); ++t) {
    const auto& f = m.F[t];
    centre[t] = (m.V[f[0]] + m.V[f[1]] + m.V[f[2]]) / 3.0;
    radius[t] = 0;
    for (int k = 0; k < 3; ++k) radius[t] = std::max(radius[t], (m.V[f[k]] - centre[t]).norm());
  }
  double worst = 0;
  size_t hint = 0;
  for (const auto& p : pts) {
    const auto dist = [&](size_t t) {
      const auto& f = m.F[t];
      return pointTriangleDistance(p, m.V[f[0]], m.V[f[1]], m.V[f[2]]);
    };
    double best = dist(hint);
    for (size_t t = 0; t < m.F.size(); ++t) {
      if ((p - centre[t]).norm() - radius[t] >= best) continue;
      const double d = dist(t);
      if (d < best) best = d, hint = t;
    }
    worst = std::max(worst, best);
  }
  return worst;
}

// An upper bound of the distance from any point of the surface `from` to the mesh `to`: the
// distance to one triangle t of `to` is convex (t is convex), so on a triangle T of `from` it is
// at most its largest value at T's corners, and sup over T of the distance to `to` is at most
// min over t of max over T's corners of dist(corner, t). Each triangle of `from` is first split
// into `split`² pieces, which tightens the bound where T's nearest points span several t.
inline double maxDistanceUpperBound(const Mesh& from, const Mesh& to, int split = 2) {
  std::vector<Vector3d> centre(to.F.size());
  std::vector<double> radius(to.F.size());
  for (size_t t = 0; t < to.F.size(); ++t) {
    const auto& f = to.F[t];
    centre[t] = (to.V[f[0]] + to.V[f[1]] + to.V[f[2]]) / 3.0;
    radius[t] = 0;
    for (int k = 0; k < 3; ++k) radius[t] = std::max(radius[t], (to.V[f[k]] - centre[t]).norm());
  }
  double worst = 0;
  size_t hint = 0;
  const auto bound = [&](const std::array<Vector3d, 3>& T) {
    const auto cornerMax = [&](size_t t, double cap) {
      const auto& f = to.F[t];
      double m = 0;
      for (const auto& p : T) {
        if ((p - centre[t]).norm() - radius[t] >= cap) return cap;  // cannot beat cap
        m = std::max(m, pointTriangleDistance(p, to.V[f[0]], to.V[f[1]], to.V[f[2]]));
        if (m >= cap) return cap;
      }
      return m;
    };
    double best = cornerMax(hint, HUGE_VAL);
    for (size_t t = 0; t < to.F.size(); ++t) {
      const double m = cornerMax(t, best);
      if (m < best) best = m, hint = t;
    }
    return best;
  };
  for (const auto& f : from.F) {
    const Vector3d a = from.V[f[0]], b = from.V[f[1]], c = from.V[f[2]];
    const auto at = [&](int i, int j) {
      return Vector3d(a + (b - a) * (double(i) / split) + (c - a) * (double(j) / split));
    };
    for (int i = 0; i < split; ++i)
      for (int j = 0; i + j < split; ++j) {
        worst = std::max(worst, bound({at(i, j), at(i + 1, j), at(i, j + 1)}));
        if (i + j + 2 <= split)
          worst = std::max(worst, bound({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)}));
      }
  }
  return worst;
}

// ---- a web as web.json describes it ------------------------------------------------------------

struct Web {
  struct Polyline {
    int family = 1;
    std::vector<int> vertices;
    bool closed = false;
    std::vector<std::string> properties;
    bool has(const std::string& p) const {
      return std::find(properties.begin(), properties.end(), p) != properties.end();
    }
  };
  std::vector<Vector3d> V;
  std::map<std::pair<int, int>, int> ij;  // (i, j) -> vertex
  int period = 0;                         // j period of a cylinder, 0 otherwise
  std::vector<std::array<int, 3>> T;
  std::vector<Polyline> polylines;

  double diagonal() const {
    Vector3d lo = V.at(0), hi = V.at(0);
    for (const auto& v : V) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    return (hi - lo).norm();
  }
  std::vector<Vector3d> points(const Polyline& pl) const {
    std::vector<Vector3d> P;
    for (int v : pl.vertices) P.push_back(V.at(v));
    return P;
  }
  int vertexAt(int i, int j) const {
    if (period > 0) j = ((j % period) + period) % period;
    const auto it = ij.find({i, j});
    return it == ij.end() ? -1 : it->second;
  }
  Mesh mesh() const { return {V, T}; }
};

// Per family (index r − 1): the max of a figure over the polylines with `property`, or −1
// where no polyline has it.
struct PerFamily {
  std::array<double, 3> family = {-1, -1, -1};
  double overall() const { return std::max({family[0], family[1], family[2]}); }
  void raise(int r, double v) { family[r - 1] = std::max(family[r - 1], v); }
};

// max κg over the interior vertices of the polylines asked to be geodesic.
inline PerFamily maxKappaG(const Web& w) {
  PerFamily f;
  std::vector<std::pair<int, int>> ijOf(w.V.size());
  for (const auto& [q, id] : w.ij) ijOf[id] = q;
  static const int step[6][2] = {{0, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, 0}, {-1, 1}};
  for (const auto& pl : w.polylines) {
    if (!pl.has("geodesic")) continue;
    f.family[pl.family - 1] = std::max(0.0, f.family[pl.family - 1]);  // asked for: present
    for (int v : pl.vertices) {
      std::array<Vector3d, 6> e;
      bool full = true;
      for (int k = 0; k < 6 && full; ++k) {
        const int u = w.vertexAt(ijOf[v].first + step[k][0], ijOf[v].second + step[k][1]);
        if (u < 0)
          full = false;
        else
          e[k] = w.V[u] - w.V[v];
      }
      if (full) f.raise(pl.family, kappaG(e, pl.family));
    }
  }
  return f;
}

// Planarity per family: planar polylines by their PCA plane, horizontal ones by max |z − mean|,
// vertical ones by the xy line.
inline PerFamily planarity(const Web& w) {
  PerFamily f;
  for (const auto& pl : w.polylines) {
    const auto P = w.points(pl);
    if (pl.has("planar")) f.raise(pl.family, planarity(P));
    if (pl.has("horizontal")) f.raise(pl.family, horizontality(P));
    if (pl.has("vertical")) f.raise(pl.family, verticality(P));
  }
  return f;
}

inline PerFamily circularity(const Web& w) {
  PerFamily f;
  for (const auto& pl : w.polylines)
    if (pl.has("circular")) f.raise(pl.family, circularity(w.points(pl)));
  return f;
}

// Fairness of the given order over every polyline of the families in `families` (1..3).
inline PerFamily fairness(const Web& w, const std::vector<int>& families, int order) {
  PerFamily f;
  for (const auto& pl : w.polylines)
    if (std::find(families.begin(), families.end(), pl.family) != families.end())
      f.raise(pl.family, fairness(w.points(pl), pl.closed, order));
  return f;
}

}  // namespace hexweb::oracle
