// hexweb-ceres-peer: the functional of a hexweb job written directly on Ceres Solver, the
// measuring instrument of issues 15 and 18 (a benchmark program, not part of the library).
//
// It reads the job and a start web (hexweb's own start, `hexweb run` with no iteration), builds
// the job's functional from the paper's formulas with its own residuals and analytic Jacobians
// (nothing of kernel/terms or kernel/solve), solves it with Ceres' Levenberg-Marquardt and
// writes the web. What it takes from hexweb is data: the job file, the lattice (polylines,
// 6-rings, triangles), the reference surface's and the curve's closest points, and the quality
// figures for the stop at a planarity target.
//
// The functional, E = Σ_terms λ Σ r², λ = w / #summands (paper Fig. 11 caption), in job units
// (the solve runs on the start scaled about its centroid to bounding-box diagonal 1, the scale
// of the paper's weights; every term's energy scales with the diagonal squared):
//   planar (family r)   v·n_L − u_L per (vertex, polyline with >= 4 vertices); (n_L, u_L) one
//                       block of 4 on the unit-normal manifold (projective retraction)
//   geodesic (3 families, every polyline)   (ω_i − ω_{i+3}) · D²/e per interior vertex, i = 1..3,
//                       paper eq. (10) in its all-families form; D the start's bounding-box
//                       diagonal, e its mean edge (hexweb's scaling of the paper's 1/e²)
//   fairing II / III    v0 − 2v1 + v2, v0 − 3v1 + 3v2 − v3 per stencil (3 rows, one summand)
//   proximity           dist(v, Φ) per vertex (web-to-reference); in a solve by default the
//                       distance to the tangent plane at the closest point, held per step
//   boundary (on-web)   dist(x, Ψ) per curve sample x (max(64, 4·length/e) samples, paper
//                       f_bdry): the closest point of the web within a patch around the sample's
//                       foot triangle (its 2-ring); when a foot reaches the patch's rim the solve
//                       stops, the patch is rebuilt and the solve goes on with the trust region
//                       it had
//
//   hexweb-ceres-peer JOB START_WEB [-o WEB] [--report FILE] [--linear cgnr|sparse]
//                     [--proximity tangent|distance]
//                     [--max-iterations N] [--target-planarity P] [--threads N] [--time-limit S]
//   hexweb-ceres-peer JOB START_WEB --measure WEB...   E of each web (planes fitted), JSON
//   hexweb-ceres-peer JOB START_WEB --self-test        central differences of every Jacobian
#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "io/output_dir.h"
#include "io/pipeline/run.h"
#include "io/web_io.h"
#include "kernel/analysis/quality.h"
#include "kernel/lattice/web.h"
#include "kernel/reference/surface.h"

namespace {

using hexweb::lattice::Web;
using Vec3 = Eigen::Vector3d;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// ---- unit normal manifold of a plane (n, u): the projective retraction (n + Bδ, u + δ₃)/|n + Bδ|,
// B a basis of n's normal plane. The plane is the homogeneous 4-vector (n, u), so v·n − u is
// linear in δ up to the one factor 1/|n + Bδ| (renormalizing n alone and keeping u is not: at
// the dome's first step the model's ratio ρ is 0.96 against 0.9997, and it takes 77 iterations
// to planarity 1e-5 against 9). It is hexweb's projection step, (n, u)/|n|. ------------------
void tangentBasis(const double* n, Vec3& b1, Vec3& b2) {
  const Vec3 nn(n[0], n[1], n[2]);
  int k = 0;  // the axis least aligned with n
  for (int i = 1; i < 3; ++i)
    if (std::abs(nn[i]) < std::abs(nn[k])) k = i;
  b1 = nn.cross(Vec3::Unit(k)).normalized();
  b2 = nn.cross(b1).normalized();
}

class PlaneManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 4; }
  int TangentSize() const override { return 3; }
  bool Plus(const double* x, const double* d, double* y) const override {
    Vec3 b1, b2;
    tangentBasis(x, b1, b2);
    const Vec3 m = Vec3(x[0], x[1], x[2]) + d[0] * b1 + d[1] * b2;
    const double len = m.norm();
    if (!(len > 0.0)) return false;
    for (int i = 0; i < 3; ++i) y[i] = m[i] / len;
    y[3] = (x[3] + d[2]) / len;
    return true;
  }
  bool PlusJacobian(const double* x, double* J) const override {  // 4 x 3, row-major
    Vec3 b1, b2;
    tangentBasis(x, b1, b2);
    for (int i = 0; i < 3; ++i) {
      J[3 * i] = b1[i];
      J[3 * i + 1] = b2[i];
      J[3 * i + 2] = 0.0;
    }
    J[9] = J[10] = 0.0;
    J[11] = 1.0;
    return true;
  }
  bool Minus(const double* y, const double* x, double* d) const override {
    Vec3 b1, b2;
    tangentBasis(x, b1, b2);
    const Vec3 n(x[0], x[1], x[2]), yn(y[0], y[1], y[2]);
    const double c = n.dot(yn);
    if (!(c > 0.0)) return false;
    const Vec3 m = yn / c - n;  // n + Bδ = yn/c; then |n + Bδ| = 1/c when |yn| = 1
    d[0] = b1.dot(m);
    d[1] = b2.dot(m);
    d[2] = y[3] / c - x[3];
    return true;
  }
  bool MinusJacobian(const double* x, double* J) const override {  // 3 x 4, row-major
    Vec3 b1, b2;
    tangentBasis(x, b1, b2);
    for (int i = 0; i < 3; ++i) {
      J[i] = b1[i];
      J[4 + i] = b2[i];
      J[8 + i] = -x[3] * x[i];  // ∂(y_u / (n·y_n))/∂y_n at y = x
    }
    J[3] = J[7] = 0.0;
    J[11] = 1.0;
    return true;
  }
};

// ---- residuals ------------------------------------------------------------------------------
// √λ (v·n − u); blocks v (3), plane (4).
class PlanarCost : public ceres::SizedCostFunction<1, 3, 4> {
 public:
  explicit PlanarCost(double s) : s_(s) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const double *v = p[0], *q = p[1];
    r[0] = s_ * (v[0] * q[0] + v[1] * q[1] + v[2] * q[2] - q[3]);
    if (J && J[0])
      for (int i = 0; i < 3; ++i) J[0][i] = s_ * q[i];
    if (J && J[1]) {
      for (int i = 0; i < 3; ++i) J[1][i] = s_ * v[i];
      J[1][3] = -s_;
    }
    return true;
  }

 private:
  double s_;
};

// √λ Σ c_k v_k (3 rows) over order+1 consecutive vertices.
template <int N>
class FairCost;
template <>
class FairCost<3> : public ceres::SizedCostFunction<3, 3, 3, 3> {
 public:
  explicit FairCost(double s) : s_(s) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    static constexpr double c[3] = {1, -2, 1};
    return eval(c, 3, s_, p, r, J);
  }
  static bool eval(const double* c, int n, double s, double const* const* p, double* r,
                   double** J) {
    for (int i = 0; i < 3; ++i) {
      r[i] = 0.0;
      for (int k = 0; k < n; ++k) r[i] += s * c[k] * p[k][i];
    }
    if (J)
      for (int k = 0; k < n; ++k)
        if (J[k])
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) J[k][3 * i + j] = i == j ? s * c[k] : 0.0;
    return true;
  }

 private:
  double s_;
};
template <>
class FairCost<4> : public ceres::SizedCostFunction<3, 3, 3, 3, 3> {
 public:
  explicit FairCost(double s) : s_(s) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    static constexpr double c[4] = {1, -3, 3, -1};
    return FairCost<3>::eval(c, 4, s_, p, r, J);
  }

 private:
  double s_;
};

// √λ times the signed distance of v to Φ (the sign: the side of the surface normal at the
// closest point): smooth through Φ; gradient the unit direction from the closest point.
// Held (`--proximity tangent`, the default of a solve): the distance to the tangent plane at the
// closest point p' with the surface normal n' there, n'·(x − p'), p' and n' updated after each
// accepted step (hexweb's formulation inside a face; where p' is on the border hexweb also
// holds the offset across the border's line, which the peer does not). The exact distance has
// creases at the reference mesh's edges, which stall Gauss-Newton once the web is finer than the
// mesh (80k vertices on the 121 x 93 dome: E stuck at 6e-10, planarity 2e-5 after 100 iterations;
// held: planarity 1e-5 in 12 iterations). Ceres' stored cost of the current point is the one before
// the update. The variables are the solve's coordinates x = (v - c)/D.
class ProximityCost : public ceres::SizedCostFunction<1, 3> {
 public:
  ProximityCost(const hexweb::reference::Surface& s, double w, const Vec3& c, double D)
      : surface_(s), s_(w), c_(c), D_(D) {}
  bool held = false;
  Vec3 hp, hn;
  // Holds the closest point and the normal at x.
  void hold(const double* p) {
    const Vec3 x(p[0], p[1], p[2]);
    const auto cp = surface_.closest(c_ + D_ * x);
    hp = (cp.point - c_) / D_;
    hn = cp.normal;
    held = true;
  }
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const Vec3 x(p[0][0], p[0][1], p[0][2]);
    if (held) {
      r[0] = s_ * hn.dot(x - hp);
      if (J && J[0])
        for (int i = 0; i < 3; ++i) J[0][i] = s_ * hn[i];
      return true;
    }
    const auto cp = surface_.closest(c_ + D_ * x);
    const Vec3 d = x - (cp.point - c_) / D_;
    const double len = d.norm();
    const double sign = d.dot(cp.normal) < 0.0 ? -1.0 : 1.0;
    const Vec3 u = len > 1e-14 ? Vec3(sign * d / len) : cp.normal;
    r[0] = s_ * sign * len;
    if (J && J[0])
      for (int i = 0; i < 3; ++i) J[0][i] = s_ * u[i];
    return true;
  }

 private:
  const hexweb::reference::Surface& surface_;
  double s_;
  Vec3 c_;
  double D_;
};

// The angle ∠(a, b) and its gradients: ∂ω/∂a = −t_a/|a|, t_a the unit vector normal to a in
// the plane of a and b, towards b (and the same with a and b swapped).
double angle(const Vec3& a, const Vec3& b, Vec3& ga, Vec3& gb) {
  const double la = a.norm(), lb = b.norm();
  const Vec3 ah = a / la, bh = b / lb;
  const double c = ah.dot(bh), s = ah.cross(bh).norm();
  ga.setZero();
  gb.setZero();
  if (s > 1e-12) {
    ga = -(bh - c * ah) / (s * la);
    gb = -(ah - c * bh) / (s * lb);
  }
  return std::atan2(s, c);
}

// √λ/ε (ω_i − ω_{i+3}), i = 1..3, at an interior vertex: blocks v, ring e1..e6.
class GeodesicAllCost : public ceres::SizedCostFunction<3, 3, 3, 3, 3, 3, 3, 3> {
 public:
  explicit GeodesicAllCost(double s) : s_(s) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const Vec3 v(p[0][0], p[0][1], p[0][2]);
    std::array<Vec3, 6> e;
    for (int k = 0; k < 6; ++k) e[k] = Vec3(p[k + 1][0], p[k + 1][1], p[k + 1][2]) - v;
    std::array<double, 6> w;
    std::array<Vec3, 6> ga, gb;  // ω_k = ∠(e_k, e_k+1)
    for (int k = 0; k < 6; ++k) w[k] = angle(e[k], e[(k + 1) % 6], ga[k], gb[k]);
    for (int i = 0; i < 3; ++i) r[i] = s_ * (w[i] - w[i + 3]);
    if (!J) return true;
    // ∂r_i/∂(ring k) = s (∂ω_i − ∂ω_{i+3}) wrt e_k; e_k enters ω_k (as a) and ω_k−1 (as b).
    for (int i = 0; i < 3; ++i) {
      std::array<Vec3, 6> g;
      for (auto& x : g) x.setZero();
      for (const auto& [k, sign] : {std::pair{i, 1.0}, std::pair{i + 3, -1.0}}) {
        g[k] += sign * ga[k];
        g[(k + 1) % 6] += sign * gb[k];
      }
      Vec3 gv = Vec3::Zero();
      for (int k = 0; k < 6; ++k) {
        gv -= g[k];
        if (J[k + 1])
          for (int j = 0; j < 3; ++j) J[k + 1][3 * i + j] = s_ * g[k][j];
      }
      if (J[0])
        for (int j = 0; j < 3; ++j) J[0][3 * i + j] = s_ * gv[j];
    }
    return true;
  }

 private:
  double s_;
};

// Closest point of triangle (a, b, c) to x with its barycentric coordinates (region by region:
// the vertices, the edges, the face).
Vec3 closestOnTriangle(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c, Vec3& bary) {
  const Vec3 ab = b - a, ac = c - a, ax = x - a;
  const double d1 = ab.dot(ax), d2 = ac.dot(ax);
  if (d1 <= 0 && d2 <= 0) return bary = {1, 0, 0}, a;
  const Vec3 bx = x - b;
  const double d3 = ab.dot(bx), d4 = ac.dot(bx);
  if (d3 >= 0 && d4 <= d3) return bary = {0, 1, 0}, b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    return bary = {1 - t, t, 0}, a + t * ab;
  }
  const Vec3 cx = x - c;
  const double d5 = ab.dot(cx), d6 = ac.dot(cx);
  if (d6 >= 0 && d5 <= d6) return bary = {0, 0, 1}, c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    return bary = {1 - t, 0, t}, a + t * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return bary = {0, 1 - t, t}, b + t * (c - b);
  }
  const double den = 1.0 / (va + vb + vc);
  const double v = vb * den, w = vc * den;
  bary = {1 - v - w, v, w};
  return a + v * ab + w * ac;
}

// A curve sample and the patch of the web it is measured against.
struct Patch {
  Vec3 x;
  std::vector<int> vertices;             // web vertex ids: the parameter blocks
  std::vector<std::array<int, 3>> tris;  // local indices into `vertices`
  std::vector<int> webTris;              // per triangle: its web triangle id
  std::vector<char> rim;                 // per local vertex: on the patch's outer ring
};

struct Foot {
  int tri = -1;
  Vec3 point, bary;
  double dist = 0.0;
};

Foot footOnPatch(const Patch& P, double const* const* p) {
  Foot f;
  f.dist = std::numeric_limits<double>::infinity();
  for (size_t t = 0; t < P.tris.size(); ++t) {
    const auto& T = P.tris[t];
    Vec3 bary;
    const Vec3 q =
        closestOnTriangle(P.x, Eigen::Map<const Vec3>(p[T[0]]), Eigen::Map<const Vec3>(p[T[1]]),
                          Eigen::Map<const Vec3>(p[T[2]]), bary);
    const double d = (q - P.x).norm();
    if (d < f.dist) f = {static_cast<int>(t), q, bary, d};
  }
  return f;
}

// The foot of the patch's sample at the current vertex positions X (row-major #V x 3).
Foot footAt(const Patch& P, const double* X) {
  std::vector<const double*> ps;
  for (int v : P.vertices) ps.push_back(X + 3 * v);
  return footOnPatch(P, ps.data());
}

// The foot's triangle touches the patch's outer ring: the foot may be leaving the patch.
bool atRim(const Patch& P, const Foot& f) {
  const auto& T = P.tris[f.tri];
  return P.rim[T[0]] || P.rim[T[1]] || P.rim[T[2]];
}

// √λ dist(x, Ψ) over the patch, signed by the side of the foot triangle's normal (smooth through
// the web): gradient bary_k · u per vertex of the foot triangle, u the signed unit direction
// from x to the foot (the triangle normal when x is on it).
class CurveOnWebCost : public ceres::CostFunction {
 public:
  CurveOnWebCost(const Patch& P, double s) : P_(P), s_(s) {
    set_num_residuals(1);
    for (size_t k = 0; k < P.vertices.size(); ++k) mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const Foot f = footOnPatch(P_, p);
    const auto& T = P_.tris[f.tri];
    const Vec3 a = Eigen::Map<const Vec3>(p[T[0]]);
    const Vec3 n = (Eigen::Map<const Vec3>(p[T[1]]) - a).cross(Eigen::Map<const Vec3>(p[T[2]]) - a);
    Vec3 u = f.point - P_.x;
    const double sign = u.dot(n) < 0.0 ? -1.0 : 1.0;
    u = f.dist > 1e-14 ? Vec3(sign * u / f.dist) : n.normalized();
    r[0] = s_ * sign * f.dist;
    if (!J) return true;
    for (size_t k = 0; k < P_.vertices.size(); ++k)
      if (J[k]) std::fill(J[k], J[k] + 3, 0.0);
    for (int c = 0; c < 3; ++c)
      if (J[T[c]])
        for (int j = 0; j < 3; ++j) J[T[c]][j] += s_ * f.bary[c] * u[j];
    return true;
  }

 private:
  const Patch& P_;
  double s_;
};

// ---- the problem ----------------------------------------------------------------------------
struct PlaneOf {
  std::vector<int> vertices;
  std::array<double, 4> q;
};

// PCA plane of the points: the normal of least variance through the centroid.
template <class Matrix>
std::array<double, 4> fitPlane(const Matrix& V, const std::vector<int>& ids) {
  Vec3 c = Vec3::Zero();
  for (int v : ids) c += V.row(v).transpose();
  c /= static_cast<double>(ids.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int v : ids) {
    const Vec3 d = V.row(v).transpose() - c;
    C += d * d.transpose();
  }
  const Vec3 n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvectors().col(0);
  return {n[0], n[1], n[2], n.dot(c)};
}

struct Block {  // what the self-test needs of a residual block
  std::string term;
  const ceres::CostFunction* cost;
  std::vector<double*> params;
};

struct PeerProblem {
  const hexweb::pipeline::LoadedJob& lj;
  Web web;
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> X;  // vertex blocks
  std::deque<PlaneOf> planes;  // Ceres holds pointers into it: no reallocation
  std::vector<std::unique_ptr<Patch>> patches;
  std::vector<ceres::ResidualBlockId> patchBlocks;
  double boundaryS = 0.0;
  std::vector<std::vector<int>> vertexTris;  // per web vertex, its triangles
  Eigen::MatrixX3i F;
  std::vector<Block> blocks;
  std::vector<std::pair<ProximityCost*, int>> prox;
  std::map<std::string, std::vector<ceres::ResidualBlockId>> termBlocks;
  std::unique_ptr<PlaneManifold> manifold = std::make_unique<PlaneManifold>();  // outlives problem
  ceres::Problem problem;

  static ceres::Problem::Options problemOptions() {
    ceres::Problem::Options o;
    o.enable_fast_removal = true;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }

  // `w` is the web the variables start from; the constants (the mean edge e, the diagonal D,
  // the number of curve samples) are always the start web's, so that every web is measured by
  // the same functional.
  // The solve's coordinates are the start scaled about its centroid c to bounding-box diagonal
  // D = 1 (the scale of the paper's weights): x = (v - c)/D; energies are reported in job units
  // (every term's energy scales with D²).
  PeerProblem(const hexweb::pipeline::LoadedJob& job, Web w, const Web& startWeb)
      : lj(job), web(std::move(w)), problem(problemOptions()) {
    hexweb::analysis::QualityRequest bare;
    bare.measureTriviality = false;
    const auto start = hexweb::analysis::measureQuality(startWeb, bare);
    meanEdge = start.meanEdge > 0 ? start.meanEdge : 1.0;
    D = start.bboxDiagonal > 0 ? start.bboxDiagonal : 1.0;
    c = startWeb.V.colwise().mean().transpose();
    X = (web.V.rowwise() - c.transpose()) / D;
    build();
  }
  double meanEdge = 1.0;  // the start's
  Vec3 c;
  double D = 1.0;
  ~PeerProblem() = default;
  PeerProblem(const PeerProblem&) = delete;
  PeerProblem& operator=(const PeerProblem&) = delete;

  double* vx(int v) { return X.data() + 3 * v; }

  void add(const std::string& term, ceres::CostFunction* cost, std::vector<double*> params) {
    const ceres::ResidualBlockId id = problem.AddResidualBlock(cost, nullptr, params);
    termBlocks[term].push_back(id);
    blocks.push_back({term, cost, std::move(params)});
  }

  [[noreturn]] void refuse(const std::string& field, const std::string& what) const {
    throw std::runtime_error(lj.job.file.string() + ": " + field + ": " + what +
                             " is not built by the Ceres peer");
  }

  void build() {
    const auto& job = lj.job;
    const auto& L = web.lattice;
    for (int v = 0; v < L.numVertices(); ++v) problem.AddParameterBlock(vx(v), 3);

    // Geodesic: the three families on every polyline (the all-families form) or refused.
    int geodesicFamilies = 0;
    double geodesicW = 0.0;
    for (size_t k = 0; k < job.properties.size(); ++k) {
      const auto& p = job.properties[k];
      const std::string field = "properties[" + std::to_string(k) + "]";
      if (p.property == "geodesic") {
        if (p.every != 1) refuse(field + ".every", "geodesic on every k-th polyline");
        ++geodesicFamilies;
        geodesicW += p.weight;
      } else if (p.property != "planar") {
        refuse(field + ".property", "\"" + p.property + "\" (planar and geodesic are)");
      } else if (p.form == "local") {
        refuse(field + ".form", "\"local\"");
      }
    }
    if (geodesicFamilies != 0 && geodesicFamilies != 3)
      refuse("properties", "geodesic in fewer than three families");
    if (!lj.guides.empty()) refuse("reference.guides", "guide curves");
    if (geodesicFamilies == 3) {
      std::vector<int> interior;
      for (int v = 0; v < L.numVertices(); ++v)
        if (L.isInterior(v)) interior.push_back(v);
      const double lambda = geodesicW / 3.0 / (3.0 * static_cast<double>(interior.size()));
      // Δω·D²/e in job units is Δω·D/e at diagonal 1 (the energy's D² is added in energies()).
      const double s = std::sqrt(lambda) * D / meanEdge;
      for (int v : interior) {
        const auto ring = L.ring(v);
        std::vector<double*> ps = {vx(v)};
        for (int k = 0; k < 6; ++k) ps.push_back(vx(ring[k]));
        add("geodesic", new GeodesicAllCost(s), ps);
      }
    }
    for (const auto& p : job.properties) {
      if (p.property != "planar") continue;
      std::vector<const hexweb::lattice::Polyline*> pls;
      int pairs = 0;
      for (const auto& pl : L.polylines(p.family))
        if (hexweb::lattice::selectsIndex(pl.index, p.every, p.offset) && pl.vertices.size() >= 4) {
          pls.push_back(&pl);
          pairs += static_cast<int>(pl.vertices.size());
        }
      if (pls.empty()) refuse("properties", "a planar property that selects no polyline");
      const double s = std::sqrt(p.weight / pairs);
      const std::string term = "planar L" + std::to_string(p.family);
      for (const auto* pl : pls) {
        planes.push_back({pl->vertices, fitPlane(X, pl->vertices)});
      }
      for (size_t k = planes.size() - pls.size(); k < planes.size(); ++k) {
        double* q = planes[k].q.data();
        problem.AddParameterBlock(q, 4, manifold.get());
        for (int v : planes[k].vertices) add(term, new PlanarCost(s), {vx(v), q});
      }
    }
    for (const auto& f : job.fairing) {
      std::vector<std::vector<int>> stencils;
      for (int r : f.families)
        for (const auto& pl : L.polylines(r)) {
          const int n = static_cast<int>(pl.vertices.size());
          // Closed polylines wrap around when they are long enough for a stencil (as hexweb).
          const int count = pl.closed ? (n > f.order ? n : 0) : n - f.order;
          for (int a = 0; a < count; ++a) {
            std::vector<int> st;
            for (int k = 0; k <= f.order; ++k) st.push_back(pl.vertices[(a + k) % n]);
            stencils.push_back(st);
          }
        }
      if (stencils.empty()) continue;
      const double s = std::sqrt(f.weight / static_cast<double>(stencils.size()));
      const std::string term = f.order == 2 ? "fair II" : "fair III";
      for (const auto& st : stencils) {
        std::vector<double*> ps;
        for (int v : st) ps.push_back(vx(v));
        ceres::CostFunction* c = f.order == 2
                                     ? static_cast<ceres::CostFunction*>(new FairCost<3>(s))
                                     : new FairCost<4>(s);
        add(term, c, ps);
      }
    }
    if (job.proximity.enabled) {
      if (job.proximity.mode != "web-to-reference")
        refuse("proximity.mode", "\"" + job.proximity.mode + "\" (\"web-to-reference\" is)");
      const double s = std::sqrt(job.proximity.weight / L.numVertices());
      for (int v = 0; v < L.numVertices(); ++v) {
        auto* pc = new ProximityCost(*lj.surface, s, c, D);
        add("proximity", pc, {vx(v)});
        prox.push_back({pc, v});
      }
    }
    if (job.boundary.enabled) {
      if (job.boundary.mode != "on-web")
        refuse("boundary.mode", "\"" + job.boundary.mode + "\" (\"on-web\" is)");
      const int n = job.boundary.samples > 0
                        ? job.boundary.samples
                        : std::max(64, static_cast<int>(4.0 * lj.boundary->length() / meanEdge));
      boundaryS = std::sqrt(job.boundary.weight / n);
      F = hexweb::lattice::triangleMatrix(L);
      vertexTris.assign(L.numVertices(), {});
      for (int t = 0; t < F.rows(); ++t)
        for (int c = 0; c < 3; ++c) vertexTris[F(t, c)].push_back(t);
      hexweb::reference::TriangleMeshIndex index;
      index.build(Eigen::MatrixX3d(X), F);
      for (const Vec3& sample : lj.boundary->sampleUniform(n)) {
        const Vec3 x = (sample - c) / D;
        patches.push_back(std::make_unique<Patch>());
        makePatch(*patches.back(), x, index.closest(x).triangle);
        patchBlocks.push_back(addPatch(*patches.back()));
      }
    }
  }

  // The foot triangle's vertices, their neighbours and theirs (the outer ring: `rim`), and every
  // web triangle on them.
  void makePatch(Patch& P, const Vec3& x, int tri) {
    P.x = x;
    P.vertices.clear();
    P.tris.clear();
    P.webTris.clear();
    P.rim.clear();
    std::map<int, int> local;
    std::vector<int> ring = {F(tri, 0), F(tri, 1), F(tri, 2)};
    for (int depth = 0; depth < 3; ++depth) {
      std::vector<int> next;
      for (int v : ring) {
        if (local.count(v)) continue;
        local[v] = static_cast<int>(P.vertices.size());
        P.vertices.push_back(v);
        P.rim.push_back(depth == 2);
        for (int t : vertexTris[v])
          for (int c = 0; c < 3; ++c) next.push_back(F(t, c));
      }
      ring = next;
    }
    std::set<int> tris;
    for (int v : P.vertices)
      for (int t : vertexTris[v])
        if (local.count(F(t, 0)) && local.count(F(t, 1)) && local.count(F(t, 2))) tris.insert(t);
    for (int t : tris) {
      P.tris.push_back({local[F(t, 0)], local[F(t, 1)], local[F(t, 2)]});
      P.webTris.push_back(t);
    }
  }

  ceres::ResidualBlockId addPatch(const Patch& P) {
    std::vector<double*> ps;
    for (int v : P.vertices) ps.push_back(vx(v));
    return problem.AddResidualBlock(new CurveOnWebCost(P, boundaryS), nullptr, ps);
  }

  // Patches whose foot reached their rim, rebuilt around the foot. Returns how many.
  int rebuildPatches() {
    int rebuilt = 0;
    for (size_t k = 0; k < patches.size(); ++k) {
      const Patch& P = *patches[k];
      const Foot f = footAt(P, X.data());
      if (!atRim(P, f)) continue;
      const int webTri = P.webTris[f.tri];
      problem.RemoveResidualBlock(patchBlocks[k]);  // deletes its cost, which refers to P
      auto fresh = std::make_unique<Patch>();
      makePatch(*fresh, P.x, webTri);
      patches[k] = std::move(fresh);
      patchBlocks[k] = addPatch(*patches[k]);
      ++rebuilt;
    }
    return rebuilt;
  }

  // E = Σ λ r² per term at the current variables.
  std::map<std::string, double> energies() {
    std::map<std::string, double> e;
    ceres::Problem::EvaluateOptions o;
    o.num_threads = 2;
    for (auto& [term, ids] : termBlocks) {
      o.residual_blocks = ids;
      double cost = 0.0;
      problem.Evaluate(o, &cost, nullptr, nullptr, nullptr);
      e[term] = 2.0 * cost * D * D;
    }
    if (!patchBlocks.empty()) {
      o.residual_blocks = patchBlocks;
      double cost = 0.0;
      problem.Evaluate(o, &cost, nullptr, nullptr, nullptr);
      e["boundary"] = 2.0 * cost * D * D;
    }
    return e;
  }

  Web result() const {
    Web w = web;
    w.V = (D * X).rowwise() + c.transpose();
    for (auto& fam : w.info)
      for (auto& i : fam) i.plane.reset(), i.circle.reset();
    return w;
  }
};

// E of the positions V on the start web's lattice: planes fitted, distances exact (closest
// points on the whole web), the start's constants. Every reported energy is this one.
std::map<std::string, double> measureAt(const hexweb::pipeline::LoadedJob& lj, const Web& start,
                                        const Eigen::MatrixX3d& V) {
  Web w = start;
  w.V = V;
  PeerProblem P(lj, w, start);
  return P.energies();
}

double total(const std::map<std::string, double>& e) {
  double s = 0.0;
  for (const auto& [k, v] : e) s += v;
  return s;
}

nlohmann::json energiesJson(const std::map<std::string, double>& e) {
  nlohmann::json j = {{"total", total(e)}};
  for (const auto& [k, v] : e) j["terms"][k] = v;
  return j;
}

// e = max(e, d), NaN winning (std::max would drop it): a NaN fails the self-test.
void worse(double& e, double d) {
  if (!(d <= e)) e = d;
}

// Central differences of every residual block's Jacobian (in the ambient coordinates; the
// plane manifold's Plus against its PlusJacobian): returns the worst relative error.
double selfTest(PeerProblem& P) {
  double worst = 0.0;
  std::map<std::string, double> worstOf;
  std::map<std::string, int> seen;
  std::vector<Block> all = P.blocks;
  for (auto id : P.patchBlocks) {
    std::vector<double*> ps;
    P.problem.GetParameterBlocksForResidualBlock(id, &ps);
    all.push_back({"boundary", P.problem.GetCostFunctionForResidualBlock(id), ps});
  }
  for (const Block& b : all) {
    if (seen[b.term]++ >= 200) continue;
    const int m = b.cost->num_residuals();
    const auto& sizes = b.cost->parameter_block_sizes();
    std::vector<double> r(m), rp(m), rm(m);
    std::vector<std::vector<double>> J(sizes.size());
    std::vector<double*> Jp(sizes.size());
    for (size_t k = 0; k < sizes.size(); ++k) {
      J[k].resize(m * sizes[k]);
      Jp[k] = J[k].data();
    }
    b.cost->Evaluate(b.params.data(), r.data(), Jp.data());
    double err = 0.0, mag = 1e-30;
    for (size_t k = 0; k < sizes.size(); ++k)
      for (int j = 0; j < sizes[k]; ++j) {
        double* x = b.params[k] + j;
        const double x0 = *x, h = 1e-6 * std::max(1.0, std::abs(x0));
        *x = x0 + h;
        b.cost->Evaluate(b.params.data(), rp.data(), nullptr);
        *x = x0 - h;
        b.cost->Evaluate(b.params.data(), rm.data(), nullptr);
        *x = x0;
        for (int i = 0; i < m; ++i) {
          const double fd = (rp[i] - rm[i]) / (2 * h), an = J[k][i * sizes[k] + j];
          worse(err, std::abs(fd - an));
          mag = std::max(mag, std::abs(an));
        }
      }
    worse(worstOf[b.term], err / mag);
  }
  {  // the manifold
    PlaneManifold M;
    const Vec3 n = Vec3(0.3, -0.5, 0.8).normalized();
    const double x[4] = {n[0], n[1], n[2], 0.7};
    double J[12], err = 0.0;
    M.PlusJacobian(x, J);
    for (int j = 0; j < 3; ++j) {
      double dp[3] = {0, 0, 0}, dm[3] = {0, 0, 0}, yp[4] = {}, ym[4] = {};
      dp[j] = 1e-6;
      dm[j] = -1e-6;
      M.Plus(x, dp, yp);
      M.Plus(x, dm, ym);
      for (int i = 0; i < 4; ++i) worse(err, std::abs((yp[i] - ym[i]) / 2e-6 - J[3 * i + j]));
      double back[3] = {};
      M.Minus(yp, x, back);  // Minus inverts Plus
      for (int i = 0; i < 3; ++i) worse(err, std::abs(back[i] - dp[i]) / 1e-6);
    }
    double JM[12];  // MinusJacobian: ∂Minus(y, x)/∂y at y = x
    M.MinusJacobian(x, JM);
    for (int j = 0; j < 4; ++j) {
      double yp[4], ym[4], dp[3] = {}, dm[3] = {};
      std::copy(x, x + 4, yp);
      std::copy(x, x + 4, ym);
      yp[j] += 1e-6;
      ym[j] -= 1e-6;
      M.Minus(yp, x, dp);
      M.Minus(ym, x, dm);
      for (int i = 0; i < 3; ++i) worse(err, std::abs((dp[i] - dm[i]) / 2e-6 - JM[4 * i + j]));
    }
    worstOf["plane manifold"] = err;
  }
  for (const auto& [term, e] : worstOf) {
    std::printf("self-test %-16s worst relative error %.2e\n", term.c_str(), e);
    worse(worst, e);
  }
  return worst;
}

struct Trace : public ceres::IterationCallback {
  PeerProblem& P;
  std::optional<double> target;
  const hexweb::analysis::QualityRequest& request;
  Clock::time_point t0;
  double callbackS = 0.0;  // time spent here, not counted as solve time
  double offsetS = 0.0;    // solve time of the earlier Solve calls (patch rebuilds)
  int offsetIt = 0;
  std::optional<double> targetS;
  std::optional<int> targetIt;
  double targetPlanarity = 0.0;
  bool rim = false;
  bool heldProximity = true;
  double radius = 1e4;
  nlohmann::json rows = nlohmann::json::array();
  Trace(PeerProblem& p, std::optional<double> t, const hexweb::analysis::QualityRequest& q)
      : P(p), target(t), request(q) {}
  // t0: the start of this Solve; callbackS: this Solve's time in here so far.
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    const auto c0 = Clock::now();
    const double t = offsetS + seconds(t0, c0) - callbackS;
    radius = s.trust_region_radius;
    if (s.iteration > 0 || offsetIt == 0)
      rows.push_back({{"iteration", offsetIt + s.iteration},
                      {"time_s", t},
                      {"energy", 2.0 * s.cost * P.D * P.D},
                      {"accepted", s.step_is_successful},
                      {"rho", s.relative_decrease},
                      {"radius", s.trust_region_radius},
                      {"step_norm", s.step_norm},
                      {"linear_iterations", s.linear_solver_iterations}});
    auto out = ceres::SOLVER_CONTINUE;
    if (target && !targetS && s.step_is_successful) {  // the probe: not solve time
      hexweb::lattice::Web w = P.result();
      const auto q = hexweb::analysis::measureQuality(w, request);
      if (q.planarity.relative() && *q.planarity.relative() <= *target) {
        targetS = t;
        targetIt = offsetIt + s.iteration;
        targetPlanarity = *q.planarity.relative();
        out = ceres::SOLVER_TERMINATE_SUCCESSFULLY;
      }
    }
    callbackS += seconds(c0, Clock::now());
    if (heldProximity && (s.step_is_successful || s.iteration == 0))  // solve time
      for (auto& [pc, v] : P.prox) pc->hold(P.vx(v));
    // The feet against the patches' rims: the peer's closest-point update, solve time.
    if (out == ceres::SOLVER_CONTINUE && !P.patches.empty() && s.step_is_successful &&
        s.iteration > 0) {
      for (const auto& patch : P.patches)
        if (atRim(*patch, footAt(*patch, P.X.data()))) rim = true;
      if (rim) out = ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return out;
  }
};

int usage() {
  std::fprintf(stderr,
               "usage: hexweb-ceres-peer JOB START_WEB [-o WEB] [--report FILE] [--linear "
               "cgnr|sparse] [--proximity tangent|distance] [--max-iterations N] "
               "[--target-planarity P] [--threads N] [--time-limit S]\n"
               "       hexweb-ceres-peer JOB START_WEB --measure WEB...\n"
               "       hexweb-ceres-peer JOB START_WEB --self-test\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) try {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() < 2) return usage();
  const std::string jobFile = args[0], startFile = args[1];
  std::string out, report, linear = "cgnr", proximity = "tangent";
  int maxIt = 100, threads = 2;
  double timeLimit = 600.0;
  std::optional<double> target;
  std::vector<std::string> measure;
  bool self = false;
  for (size_t k = 2; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= args.size()) throw std::runtime_error(a + ": needs a value");
      return args[++k];
    };
    auto number = [&](double lo, double hi) {
      const std::string v = value();
      size_t used = 0;
      double x = std::numeric_limits<double>::quiet_NaN();
      try {
        x = std::stod(v, &used);
      } catch (const std::exception&) {
      }
      if (used != v.size() || !(x >= lo && x <= hi))
        throw std::runtime_error(a + ": expected a number in [" + std::to_string(lo) + ", " +
                                 std::to_string(hi) + "], got \"" + v + "\"");
      return x;
    };
    if (a == "-o")
      out = value();
    else if (a == "--report")
      report = value();
    else if (a == "--linear")
      linear = value();
    else if (a == "--proximity")
      proximity = value();
    else if (a == "--max-iterations")
      maxIt = static_cast<int>(number(1, 100000));
    else if (a == "--target-planarity")
      target = number(0, 1);
    else if (a == "--threads")
      threads = static_cast<int>(number(1, 256));
    else if (a == "--time-limit")
      timeLimit = number(0, 1e6);
    else if (a == "--self-test")
      self = true;
    else if (a == "--measure") {
      while (k + 1 < args.size() && args[k + 1].rfind("--", 0) != 0) measure.push_back(args[++k]);
      if (measure.empty()) throw std::runtime_error("--measure: needs at least one web file");
    } else {
      std::fprintf(stderr, "hexweb-ceres-peer: unknown option %s\n", a.c_str());
      return usage();
    }
  }
  if (linear != "cgnr" && linear != "sparse")
    throw std::runtime_error("--linear: expected cgnr or sparse, got " + linear);
  if (proximity != "tangent" && proximity != "distance")
    throw std::runtime_error("--proximity: expected tangent or distance, got " + proximity);
  for (const std::string& f : {out, report}) {  // before the solve, not after it
    if (f.empty()) continue;
    const auto dir = std::filesystem::absolute(f).parent_path();
    if (!std::filesystem::is_directory(dir))
      throw std::runtime_error(f + ": its folder " + dir.string() + " does not exist");
  }
  const auto tw0 = Clock::now();
  const hexweb::pipeline::LoadedJob lj = hexweb::pipeline::loadJob(jobFile);
  Web start = hexweb::io::readWeb(startFile);
  hexweb::pipeline::assignProperties(lj.job, start);

  if (!measure.empty()) {
    nlohmann::json j = nlohmann::json::object();
    for (const std::string& f : measure) {
      Web w = hexweb::io::readWeb(f);
      if (w.V.rows() != start.V.rows())
        throw std::runtime_error(f + ": " + std::to_string(w.V.rows()) +
                                 " vertices, the start web has " + std::to_string(start.V.rows()));
      j[f] = energiesJson(measureAt(lj, start, w.V));
    }
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }

  PeerProblem P(lj, start, start);
  if (self) {
    // Off the reference and the curve by a few percent of an edge (deterministic), where the
    // distances are smooth (on the reference mesh they have creases at its edges).
    const double e = P.meanEdge;
    for (int k = 0; k < P.X.size(); ++k)
      P.X.data()[k] += 0.03 * e / P.D * std::sin(12.9898 * k + 1.0);
    double worst = selfTest(P);
    if (!P.prox.empty()) {  // and the held form, at points off its tangent planes
      for (auto& [pc, v] : P.prox) pc->hold(P.vx(v));
      for (int k = 0; k < P.X.size(); ++k)
        P.X.data()[k] += 0.01 * e / P.D * std::cos(7.233 * k + 2.0);
      std::printf("held proximity:\n");
      worse(worst, selfTest(P));
    }
    return worst < 1e-5 ? 0 : 1;
  }
  const auto e0 = measureAt(lj, start, start.V);
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  if (linear == "cgnr") {
    o.linear_solver_type = ceres::CGNR;
    o.preconditioner_type = ceres::JACOBI;
  } else {
    o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  }
  o.function_tolerance = 1e-10;
  o.gradient_tolerance = 1e-30;
  o.parameter_tolerance = 1e-10;
  o.num_threads = threads;
  o.update_state_every_iteration = true;
  o.logging_type = ceres::SILENT;
  hexweb::analysis::QualityRequest planarOnly;  // the planarity figure alone
  planarOnly.measureTriviality = false;
  Trace trace(P, target, planarOnly);
  trace.heldProximity = proximity == "tangent";
  o.callbacks.push_back(&trace);

  ceres::Solver::Summary sum;
  int iterations = 0, solves = 0, rebuilt = 0;
  std::string message;
  while (iterations < maxIt) {
    o.max_num_iterations = maxIt - iterations;
    o.max_solver_time_in_seconds = timeLimit - trace.offsetS;
    if (o.max_solver_time_in_seconds <= 0.0) {
      message = "time limit reached";
      break;
    }
    trace.rim = false;
    trace.offsetIt = iterations;
    trace.callbackS = 0.0;
    trace.t0 = Clock::now();
    ceres::Solve(o, &P.problem, &sum);
    trace.offsetS += seconds(trace.t0, Clock::now()) - trace.callbackS;
    ++solves;
    iterations += static_cast<int>(sum.iterations.size()) - 1;
    message = sum.message;
    if (!sum.IsSolutionUsable() || sum.termination_type == ceres::FAILURE)
      throw std::runtime_error("Ceres failed: " + sum.message);
    if (!trace.rim || trace.targetS) break;
    const auto r0 = Clock::now();  // rebuilding patches is solve time
    rebuilt += P.rebuildPatches();
    trace.offsetS += seconds(r0, Clock::now());
    o.initial_trust_region_radius = trace.radius;
  }
  if (iterations >= maxIt && !trace.targetS)
    message = "iteration limit reached (" + std::to_string(maxIt) + ")";
  Web result = P.result();
  const auto e1 = measureAt(lj, start, result.V);
  nlohmann::json j = {{"program", "hexweb-ceres-peer"},
                      {"ceres", CERES_VERSION_STRING},
                      {"job", jobFile},
                      {"start", startFile},
                      {"vertices", start.V.rows()},
                      {"linear_solver", linear},
                      {"proximity", proximity},
                      {"planes", P.planes.size()},
                      {"residuals", P.problem.NumResiduals()},
                      {"parameters", P.problem.NumParameters()},
                      {"threads", threads},
                      {"iterations", iterations},
                      {"solves", solves},
                      {"patches_rebuilt", rebuilt},
                      {"message", message},
                      {"solve_s", trace.offsetS},
                      {"wall_s", seconds(tw0, Clock::now())},
                      {"initial", energiesJson(e0)},
                      {"final", energiesJson(e1)},
                      {"trace", trace.rows}};
  if (target) {
    j["target_planarity"] = *target;
    if (trace.targetS) {
      j["target_reached"] = {{"time_s", *trace.targetS},
                             {"iteration", *trace.targetIt},
                             {"planarity", trace.targetPlanarity}};
    }
  }
  // Both files or neither (each written to a temporary file and renamed).
  if (!report.empty()) hexweb::io::writeFileAtomic(report, j.dump(2) + "\n");
  if (!out.empty()) hexweb::io::writeFileAtomic(out, hexweb::io::webToJson(result));
  std::printf("hexweb-ceres-peer: %d iterations (%s) in %.3f s of solve; E %.6e -> %.6e\n",
              iterations, message.c_str(), trace.offsetS, total(e0), total(e1));
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "hexweb-ceres-peer: error: %s\n", e.what());
  return 1;
}
