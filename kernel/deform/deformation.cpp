#include "kernel/deform/deformation.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <nlopt.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "kernel/deform/dual_qp.h"
#include "kernel/lattice/lattice.h"

namespace hexweb::deform {

using planar::BasisAt;
using planar::CurvePoint;
using planar::NormalPlaneFamily;

const char* toString(WeightMode mode) {
  return mode == WeightMode::kParametric ? "parametric" : "euclidean";
}

const char* toString(Algorithm algorithm) {
  return algorithm == Algorithm::kSlsqp ? "slsqp" : "gauss-newton";
}

bool Options::isValid(std::string* error) const {
  auto bad = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(alpha >= 0.0 && alpha <= 1.0)) return bad("alpha must lie in [0, 1]");
  if (!(beta >= 0.0 && beta <= alpha)) return bad("beta must lie in [0, alpha]");
  if (alpha == 0.0) return bad("alpha must be > 0 (else no auxiliary target has weight)");
  if (auxiliary[0] < 0 || auxiliary[1] < 0 || (auxiliary[0] == 0) != (auxiliary[1] == 0))
    return bad("auxiliary grid must be [0, 0] or two positive counts");
  if (auxiliary[0] == 1 || auxiliary[1] == 1) return bad("auxiliary grid counts must be >= 2");
  if (fairingOrder != 2 && fairingOrder != 3) return bad("fairing order must be 2 or 3");
  if (!(fairingWeight >= 0.0) || !std::isfinite(fairingWeight))
    return bad("fairing weight must be finite and >= 0");
  if (fairingWeight > 0.0 &&
      (fairingSamples[0] < fairingOrder + 1 || fairingSamples[1] < fairingOrder + 1))
    return bad("fairing samples must be >= order+1 in each direction");
  if (fairingSamples[0] > 2000 || fairingSamples[1] > 2000)
    return bad("fairing samples must be <= 2000 in each direction");
  if (!(epsilon >= 0.0) || !std::isfinite(epsilon)) return bad("epsilon must be finite and >= 0");
  if (maxEvaluations < 1) return bad("maxEvaluations must be >= 1");
  if (hessianStride < 1 || hessianStride > 100) return bad("hessianStride must lie in [1, 100]");
  if (hessianRefresh < 1) return bad("hessianRefresh must be >= 1");
  if (!(nullSpaceTolerance >= 0.0 && nullSpaceTolerance < 1.0))
    return bad("nullSpaceTolerance must lie in [0, 1)");
  if (algorithm != Algorithm::kGaussNewton && algorithm != Algorithm::kSlsqp)
    return bad("unknown algorithm");
  if (stallEvaluations < 1) return bad("stallEvaluations must be >= 1");
  if (!(screening == 0.0 || screening >= 1.0)) return bad("screening must be 0 or >= 1");
  if (!(timeLimitS > 0.0)) return bad("timeLimitS must be > 0");
  if (!(relativeTolerance > 0.0 && relativeTolerance < 1.0))
    return bad("relativeTolerance must lie in (0, 1)");
  return true;
}

struct Deformation::Impl {
  planar::PlanarWebSurface initial;
  planar::ParameterDomain domain;
  Options options;
  planar::Cor4Constraints cor4;
  double eps = 0.0;
  Eigen::VectorXd x0;
  std::array<int, 3> offsets;
  // Distinct parameters per curve with their bases (they do not change with the poles).
  std::array<std::vector<BasisAt>, 3> bases;
  std::array<std::map<double, int>, 3> paramIndex;
  // Every evaluated point: indices into bases[0..2].
  std::vector<std::array<int, 3>> samples;
  // Fairing stencils: sample indices (order+1 used).
  std::vector<std::array<int, 4>> stencils;
  int numFairingSamples = 0;
  double lambdaFair = 0.0;
  // The Gauss-Newton model's fairing: stencils on the sub-lattice of every k-th sample, their
  // weight, and the samples whose Jacobians the model needs (targets and those stencils).
  std::vector<std::array<int, 4>> modelStencils;
  double modelLambda = 0.0;
  std::vector<int> modelSamples, exactSamples, targetSamples;
  std::vector<Target> targets;  // M dragged then N auxiliary
  std::vector<int> targetSample;
  std::vector<double> weights;
  std::vector<double> reduced;  // δ_red of auxiliary points
  int numDragged = 0;
  mutable int evaluations = 0;
  // SQP variables y with x = x0 + T y, T = L^{-T} for the Gauss-Newton Hessian H = L Lᵀ of
  // eq. 12 at x0, so that SLSQP's quasi-Newton model starts well conditioned.
  Eigen::MatrixXd T;
  // Best feasible iterate seen (SLSQP may end on a worse or infeasible trial point) and the
  // evaluation at which f last dropped by more than the relative tolerance.
  mutable double bestF = 0.0;
  mutable Eigen::VectorXd bestX;
  mutable int lastImprovement = 0;
  mutable bool stalled = false;
  // Start of the current SQP round (x = xs + T y) and the Cor. 4 rows passed to SLSQP.
  mutable Eigen::VectorXd xs;
  mutable std::vector<int> active;
  // Records x if it satisfies Cor. 4 and improves on the best; stops SLSQP when stalled.
  void track(const Eigen::VectorXd& x, double f) const;

  Impl(const planar::PlanarWebSurface& web, const planar::ParameterDomain& D)
      : initial(web), domain(D), cor4(web, D) {}

  int param(int r, double t) {
    const auto& C = initial.curve(r);
    const double tol = 1e-13 * (C.last() - C.first());
    auto& m = paramIndex[r];
    auto it = m.lower_bound(t - tol);
    if (it != m.end() && it->first <= t + tol) return it->second;
    const int id = static_cast<int>(bases[r].size());
    bases[r].push_back(C.basis(t));
    m.emplace(t, id);
    return id;
  }
  int addSample(double u, double v) {
    samples.push_back({param(0, u), param(1, v), param(2, domain.c - u - v)});
    return static_cast<int>(samples.size()) - 1;
  }

  // Eq. 12 and its gradient; `fair` gets the fairing part.
  double evaluate(const double* x, double* grad, double* fair = nullptr) const;
  // 2 (Σ_i w_i J_iᵀJ_i + lambda Σ_st K_stᵀK_st) over the targets and stencils `st` (J_s the
  // 3 by n Jacobian of sample s, K_st = Σ_k coef_k J_{st_k}); `need` lists the samples used.
  Eigen::MatrixXd hessian(const double* x, const std::vector<std::array<int, 4>>& st, double lambda,
                          const std::vector<int>& need, bool withTargets = true) const;
  Eigen::MatrixXd gaussNewtonHessian(const double* x) const {
    return hessian(x, stencils, lambdaFair, exactSamples);
  }
  // Σ_i u_i ∇²c_i(x) over the triples (c_i = ε − sign·det_i, trilinear in the poles).
  Eigen::MatrixXd constraintCurvature(const Eigen::VectorXd& x, const Eigen::VectorXd& u) const;
  // Constraint values ε − sign·det (<= 0 feasible) and their Jacobian, all triples.
  void constraints(const Eigen::VectorXd& x, Eigen::VectorXd* c, Eigen::MatrixXd* J) const;
  // The Gauss-Newton SQP from the feasible `start`; fills the termination and counts of S.
  Eigen::VectorXd gaussNewtonSqp(const Eigen::VectorXd& start,
                                 std::chrono::steady_clock::time_point t0, Summary* S) const;
  Eigen::VectorXd slsqp(const Eigen::VectorXd& start, std::chrono::steady_clock::time_point t0,
                        Summary* S) const;
};

namespace {

// Fairing coefficients of second / third differences (paper Sec. 3, f_fair,II / III).
const double kCoefII[3] = {1.0, -2.0, 1.0};
const double kCoefIII[4] = {1.0, -3.0, 3.0, -1.0};

}  // namespace

double Deformation::Impl::evaluate(const double* x, double* grad, double* fair) const {
  ++evaluations;
  std::array<std::vector<CurvePoint>, 3> cp;
  for (int r = 0; r < 3; ++r) {
    cp[r].resize(bases[r].size());
    for (size_t p = 0; p < bases[r].size(); ++p)
      cp[r][p] = NormalPlaneFamily::evaluate(bases[r][p], x + 3 * offsets[r]);
  }
  const size_t ns = samples.size();
  std::vector<Eigen::Vector3d> X(ns);
  std::vector<Eigen::Matrix3d> Ainv(ns);
  for (size_t s = 0; s < ns; ++s) {
    const auto& S = samples[s];
    const planar::PlaneIntersection I =
        planar::intersectNormalPlanes({cp[0][S[0]], cp[1][S[1]], cp[2][S[2]]});
    // An infeasible SQP trial step can put a sample at infinity: report a huge energy there.
    if (!I.finite) {
      if (grad) std::fill(grad, grad + initial.numVariables(), 0.0);
      if (fair) *fair = 1e30;
      return 1e30;
    }
    X[s] = I.x;
    Ainv[s] = I.A.inverse();
  }
  double E = 0.0;
  std::vector<Eigen::Vector3d> adj(ns, Eigen::Vector3d::Zero());
  const int order = options.fairingOrder;
  const double* coef = order == 2 ? kCoefII : kCoefIII;
  for (const auto& st : stencils) {
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    for (int k = 0; k <= order; ++k) r += coef[k] * X[st[k]];
    E += lambdaFair * r.squaredNorm();
    for (int k = 0; k <= order; ++k) adj[st[k]] += 2.0 * lambdaFair * coef[k] * r;
  }
  if (fair) *fair = E;
  for (size_t i = 0; i < targets.size(); ++i) {
    const int s = targetSample[i];
    const Eigen::Vector3d d = X[s] - targets[i].point;
    E += weights[i] * d.squaredNorm();
    adj[s] += 2.0 * weights[i] * d;
  }
  if (!grad) return E;
  // ∂f/∂p_i^r = Σ_s y_{s,r} (N_i'(c_r − x_s) + N_i ċ_r) with y_s = A_s^{-T} a_s: summed per
  // distinct parameter first (Y = Σ y, YX = Σ y x_s).
  std::array<std::vector<double>, 3> Y;
  std::array<std::vector<Eigen::Vector3d>, 3> YX;
  for (int r = 0; r < 3; ++r) {
    Y[r].assign(bases[r].size(), 0.0);
    YX[r].assign(bases[r].size(), Eigen::Vector3d::Zero());
  }
  for (size_t s = 0; s < ns; ++s) {
    const Eigen::Vector3d y = Ainv[s].transpose() * adj[s];
    for (int r = 0; r < 3; ++r) {
      Y[r][samples[s][r]] += y[r];
      YX[r][samples[s][r]] += y[r] * X[s];
    }
  }
  std::fill(grad, grad + initial.numVariables(), 0.0);
  for (int r = 0; r < 3; ++r)
    for (size_t p = 0; p < bases[r].size(); ++p) {
      if (Y[r][p] == 0.0 && YX[r][p].isZero()) continue;
      const BasisAt& B = bases[r][p];
      const Eigen::Vector3d a = Y[r][p] * cp[r][p].c - YX[r][p];
      const Eigen::Vector3d b = Y[r][p] * cp[r][p].dc;
      for (int k = 0; k < B.N.size(); ++k) {
        const Eigen::Vector3d g = B.dN[k] * a + B.N[k] * b;
        double* out = grad + 3 * (offsets[r] + B.first + k);
        out[0] += g.x();
        out[1] += g.y();
        out[2] += g.z();
      }
    }
  return E;
}

void Deformation::Impl::track(const Eigen::VectorXd& x, double f) const {
  if (!(f < bestF)) {
    if (evaluations - lastImprovement > options.stallEvaluations) {
      stalled = true;
      throw nlopt::forced_stop();
    }
    return;
  }
  std::vector<double> det(cor4.size());
  cor4.evaluate(x.data(), det.data(), nullptr);
  for (double d : det)
    if (cor4.sign() * d < eps * (1 - 1e-6)) return;
  if (f < bestF * (1 - options.relativeTolerance)) lastImprovement = evaluations;
  bestF = f;
  bestX = x;
}

Eigen::MatrixXd Deformation::Impl::hessian(const double* x,
                                           const std::vector<std::array<int, 4>>& st, double lambda,
                                           const std::vector<int>& need, bool withTargets) const {
  const int n = initial.numVariables();
  std::array<std::vector<CurvePoint>, 3> cp;
  for (int r = 0; r < 3; ++r)
    for (const auto& B : bases[r])
      cp[r].push_back(NormalPlaneFamily::evaluate(B, x + 3 * offsets[r]));
  // ∂x_s/∂p_i^r = A_s^{-1} e_r (N_i'(c_r − x_s) + N_i ċ_r)ᵀ (see planar::addPoleGradient).
  std::vector<int> slot(samples.size(), -1);
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> J(need.size());
  for (size_t q = 0; q < need.size(); ++q) {
    const int s = need[q];
    slot[s] = static_cast<int>(q);
    const auto& S = samples[s];
    const planar::PlaneIntersection I =
        planar::intersectNormalPlanes({cp[0][S[0]], cp[1][S[1]], cp[2][S[2]]});
    const Eigen::Matrix3d Ai = I.A.inverse();
    J[q].setZero(3, n);
    for (int r = 0; r < 3; ++r) {
      const BasisAt& B = bases[r][S[r]];
      const CurvePoint& P = cp[r][S[r]];
      for (int k = 0; k < B.N.size(); ++k)
        J[q].middleCols<3>(3 * (offsets[r] + B.first + k)) +=
            Ai.col(r) * (B.dN[k] * (P.c - I.x) + B.N[k] * P.dc).transpose();
    }
  }
  // The weighted residual Jacobian, 3 rows per target and per stencil, then one rank update.
  const size_t numTargets = withTargets ? targets.size() : 0;
  const size_t rows = 3 * (numTargets + st.size());
  Eigen::MatrixXd R(rows, n);
  size_t at = 0;
  for (size_t i = 0; i < numTargets; ++i, at += 3)
    R.middleRows<3>(at) = std::sqrt(weights[i]) * J[slot[targetSample[i]]];
  const int order = options.fairingOrder;
  const double* coef = order == 2 ? kCoefII : kCoefIII;
  const double sl = std::sqrt(lambda);
  for (const auto& stencil : st) {
    auto block = R.middleRows<3>(at);
    block = (sl * coef[0]) * J[slot[stencil[0]]];
    for (int k = 1; k <= order; ++k) block += (sl * coef[k]) * J[slot[stencil[k]]];
    at += 3;
  }
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  H.selfadjointView<Eigen::Lower>().rankUpdate(R.transpose(), 2.0);  // f = Σ w‖r‖²: 2 JᵀWJ
  H.triangularView<Eigen::StrictlyUpper>() = H.transpose();
  return H;
}

Eigen::MatrixXd Deformation::Impl::constraintCurvature(const Eigen::VectorXd& x,
                                                       const Eigen::VectorXd& u) const {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  auto pole = [&](int r, int i) { return x.segment<3>(3 * (offsets[r] + i)); };
  auto skew = [](const Eigen::Vector3d& v) {
    Eigen::Matrix3d S;
    S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return S;
  };
  const auto& T = cor4.triples();
  for (size_t m = 0; m < T.size(); ++m) {
    if (u[m] == 0.0) continue;
    const int idx[3] = {T[m].j, T[m].k, T[m].l};
    Eigen::Vector3d d[3];
    for (int r = 0; r < 3; ++r) d[r] = pole(r, idx[r] + 1) - pole(r, idx[r]);
    // det = Δ1·(Δ2×Δ3): ∂²det/∂Δ_r∂Δ_q = −[Δ_o]_× for (r, q, o) cyclic; c = ε − sign·det.
    for (int r = 0; r < 3; ++r) {
      const int q = (r + 1) % 3, o = (r + 2) % 3;
      const Eigen::Matrix3d M = (u[m] * cor4.sign()) * skew(d[o]);  // u·∂²c/∂Δ_r∂Δ_q
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          const double sg = (a == 1 ? 1.0 : -1.0) * (b == 1 ? 1.0 : -1.0);
          const int pr = 3 * (offsets[r] + idx[r] + a), pq = 3 * (offsets[q] + idx[q] + b);
          C.block<3, 3>(pr, pq) += sg * M;
          C.block<3, 3>(pq, pr) += sg * M.transpose();
        }
    }
  }
  return C;
}

void Deformation::Impl::constraints(const Eigen::VectorXd& x, Eigen::VectorXd* c,
                                    Eigen::MatrixXd* J) const {
  const int m = cor4.size(), n = static_cast<int>(x.size());
  Eigen::VectorXd det(m);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Jr;
  if (J) Jr.resize(m, n);
  cor4.evaluate(x.data(), det.data(), J ? Jr.data() : nullptr);
  if (J) *J = -cor4.sign() * Jr;
  *c = Eigen::VectorXd::Constant(m, eps) - cor4.sign() * det;
}

Deformation::Deformation(const planar::PlanarWebSurface& initial,
                         const planar::ParameterDomain& domain, std::vector<Target> targets,
                         const Options& options) {
  std::string why;
  if (!options.isValid(&why)) throw std::invalid_argument("deformation options: " + why);
  if (targets.empty()) throw std::invalid_argument("deformation needs at least one dragged target");
  for (size_t i = 0; i < targets.size(); ++i) {
    const auto& t = targets[i];
    if (!t.point.allFinite()) {
      std::ostringstream s;
      s << "target " << i << ": point is not finite";
      throw std::invalid_argument(s.str());
    }
    if (!domain.contains(t.uv[0], t.uv[1], 1e-12)) {
      std::ostringstream s;
      s << "target " << i << ": (u, v) = (" << t.uv[0] << ", " << t.uv[1]
        << ") lies outside the domain (u in [" << domain.u[0] << ", " << domain.u[1] << "], v in ["
        << domain.v[0] << ", " << domain.v[1] << "], w = c-u-v in [" << domain.w[0] << ", "
        << domain.w[1] << "])";
      throw std::invalid_argument(s.str());
    }
  }
  impl_ = std::make_unique<Impl>(initial, domain);
  Impl& I = *impl_;
  I.options = options;
  I.x0 = initial.poleVector();
  I.offsets = initial.poleOffsets();

  const planar::Cor4Report rep = I.cor4.report(I.x0);
  if (!rep.satisfied) {
    std::ostringstream s;
    s << "the initial web violates Cor. 4: triple (j, k, l) = (" << rep.firstOffending->j << ", "
      << rep.firstOffending->k << ", " << rep.firstOffending->l << ") has det " << rep.offendingDet
      << " against the web's sign " << rep.sign;
    throw std::invalid_argument(s.str());
  }
  I.eps = options.epsilon > 0.0 ? options.epsilon : 0.1 * rep.minSignedDet;

  // Fairing sample: a regular grid over the domain box as a lattice (families i, j, i+j).
  if (options.fairingWeight > 0.0) {
    const int nu = options.fairingSamples[0], nv = options.fairingSamples[1];
    std::vector<lattice::IJ> pts;
    std::map<std::pair<int, int>, int> sampleOf;
    for (int a = 0; a < nu; ++a)
      for (int b = 0; b < nv; ++b) {
        const double u = domain.u[0] + (domain.u[1] - domain.u[0]) * a / (nu - 1);
        const double v = domain.v[0] + (domain.v[1] - domain.v[0]) * b / (nv - 1);
        if (!domain.contains(u, v, 1e-9)) continue;
        pts.push_back({a, b});
        sampleOf[{a, b}] = I.addSample(u, v);
      }
    I.numFairingSamples = static_cast<int>(pts.size());
    // Stencils of `order`+1 consecutive points along the three families of the lattice of
    // `points`, each point (i, j) standing for the sample (stride·i, stride·j).
    auto stencilsOf = [&](const std::vector<lattice::IJ>& points, int stride) {
      std::vector<std::array<int, 4>> out;
      if (points.size() < 3) return out;
      const lattice::Lattice L = lattice::Lattice::fromPoints(points);
      const int order = options.fairingOrder;
      for (int r = 1; r <= 3; ++r)
        for (const auto& line : L.polylines(r)) {
          const auto& vs = line.vertices;
          for (size_t k = 0; k + order < vs.size(); ++k) {
            std::array<int, 4> st{0, 0, 0, 0};
            for (int q = 0; q <= order; ++q) {
              const auto ij = L.ij(vs[k + q]);
              st[q] = sampleOf.at({stride * ij.i, stride * ij.j});
            }
            out.push_back(st);
          }
        }
      return out;
    };
    I.stencils = stencilsOf(pts, 1);
    if (!I.stencils.empty()) I.lambdaFair = options.fairingWeight / I.stencils.size();
    // The model's fairing on every k-th sample: differences over k times the spacing are about
    // k^order times larger, so the weight is divided by k^(2 order) (and normalized by the
    // sub-lattice's own count of summands).
    const int k = options.hessianStride;
    std::vector<lattice::IJ> coarse;
    for (const auto& p : pts)
      if (p.i % k == 0 && p.j % k == 0) coarse.push_back({p.i / k, p.j / k});
    I.modelStencils = k > 1 ? stencilsOf(coarse, k) : std::vector<std::array<int, 4>>();
    if (!I.modelStencils.empty()) {
      I.modelLambda = options.fairingWeight / I.modelStencils.size() /
                      std::pow(static_cast<double>(k), 2.0 * options.fairingOrder);
    } else {  // stride 1, or too few samples for a sub-lattice: the exact fairing
      I.modelStencils = I.stencils;
      I.modelLambda = I.lambdaFair;
    }
  }

  // Targets: M dragged (w = 1), then N auxiliary t_i = x*(u_i, v_i) with w_i = ω(δ_i).
  I.numDragged = static_cast<int>(targets.size());
  I.targets = targets;
  I.weights.assign(targets.size(), 1.0);
  for (const auto& t : targets) I.targetSample.push_back(I.addSample(t.uv[0], t.uv[1]));
  std::vector<Eigen::Vector3d> draggedX;
  for (const auto& t : targets) draggedX.push_back(initial.point(t.uv[0], t.uv[1]));
  std::vector<double> delta;
  if (options.auxiliary[0] > 0) {
    const int nu = options.auxiliary[0], nv = options.auxiliary[1];
    for (int a = 0; a < nu; ++a)
      for (int b = 0; b < nv; ++b) {
        const double u = domain.u[0] + (domain.u[1] - domain.u[0]) * a / (nu - 1);
        const double v = domain.v[0] + (domain.v[1] - domain.v[0]) * b / (nv - 1);
        if (!domain.contains(u, v, 1e-9)) continue;
        Target t;
        t.uv = {u, v};
        t.point = initial.point(u, v);
        double d = std::numeric_limits<double>::infinity();
        for (size_t j = 0; j < targets.size(); ++j) {
          const double dj = options.weightMode == WeightMode::kParametric
                                ? std::hypot(u - targets[j].uv[0], v - targets[j].uv[1])
                                : (t.point - draggedX[j]).norm();
          d = std::min(d, dj);
        }
        delta.push_back(d);
        I.targets.push_back(t);
        I.targetSample.push_back(I.addSample(u, v));
      }
  }
  if (!delta.empty()) {
    const double lo = *std::min_element(delta.begin(), delta.end());
    const double hi = *std::max_element(delta.begin(), delta.end());
    for (double d : delta) {
      const double red = hi > lo ? (d - lo) / (hi - lo) : 1.0;
      I.reduced.push_back(red);
      const double w = options.alpha * red + options.beta * (1.0 - red);
      I.weights.push_back(w * w);
    }
  }
  // The samples whose Jacobians the exact and the model Hessian need.
  auto samplesOf = [&](const std::vector<std::array<int, 4>>& st) {
    std::vector<char> used(I.samples.size(), 0);
    for (int s : I.targetSample) used[s] = 1;
    for (const auto& a : st)
      for (int q = 0; q <= options.fairingOrder; ++q) used[a[q]] = 1;
    std::vector<int> out;
    for (size_t s = 0; s < used.size(); ++s)
      if (used[s]) out.push_back(static_cast<int>(s));
    return out;
  };
  I.exactSamples = samplesOf(I.stencils);
  I.targetSamples = samplesOf({});
  I.modelSamples = samplesOf(I.modelStencils);
  const int n = initial.numVariables();
  I.T = Eigen::MatrixXd::Identity(n, n);
  if (options.precondition && options.algorithm == Algorithm::kSlsqp) {
    Eigen::MatrixXd H = I.gaussNewtonHessian(I.x0.data());
    // A small ridge keeps directions the energy does not see (if any) bounded.
    H.diagonal().array() += 1e-5 * H.trace() / n;
    const Eigen::LLT<Eigen::MatrixXd> llt(H);
    if (llt.info() == Eigen::Success)
      I.T = llt.matrixU().solve(Eigen::MatrixXd::Identity(n, n));  // L^{-T}
  }
}

Deformation::~Deformation() = default;
Deformation::Deformation(Deformation&&) noexcept = default;

const planar::Cor4Constraints& Deformation::constraints() const { return impl_->cor4; }
double Deformation::epsilon() const { return impl_->eps; }
const std::vector<double>& Deformation::weights() const { return impl_->weights; }
const std::vector<Target>& Deformation::allTargets() const { return impl_->targets; }
int Deformation::numDragged() const { return impl_->numDragged; }
int Deformation::numFairingSamples() const { return impl_->numFairingSamples; }
int Deformation::numFairingSummands() const { return static_cast<int>(impl_->stencils.size()); }
const std::vector<double>& Deformation::reducedDistances() const { return impl_->reduced; }

double Deformation::energy(const Eigen::VectorXd& x, Eigen::VectorXd* grad) const {
  if (x.size() != impl_->initial.numVariables()) throw std::invalid_argument("wrong x size");
  if (grad) grad->resize(x.size());
  return impl_->evaluate(x.data(), grad ? grad->data() : nullptr);
}

Eigen::MatrixXd Deformation::gaussNewtonHessian(const Eigen::VectorXd& x) const {
  if (x.size() != impl_->initial.numVariables()) throw std::invalid_argument("wrong x size");
  return impl_->gaussNewtonHessian(x.data());
}

Eigen::MatrixXd Deformation::modelHessian(const Eigen::VectorXd& x) const {
  if (x.size() != impl_->initial.numVariables()) throw std::invalid_argument("wrong x size");
  const Impl& I = *impl_;
  return I.hessian(x.data(), I.modelStencils, I.modelLambda, I.modelSamples);
}

double Deformation::fairingEnergy(const Eigen::VectorXd& x) const {
  if (x.size() != impl_->initial.numVariables()) throw std::invalid_argument("wrong x size");
  double fair = 0.0;
  impl_->evaluate(x.data(), nullptr, &fair);
  return fair;
}

void Deformation::setDraggedPoints(const std::vector<Eigen::Vector3d>& points) {
  Impl& I = *impl_;
  if (static_cast<int>(points.size()) != I.numDragged) {
    std::ostringstream s;
    s << "expected " << I.numDragged << " dragged point" << (I.numDragged == 1 ? "" : "s")
      << ", got " << points.size();
    throw std::invalid_argument(s.str());
  }
  for (size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite()) {
      std::ostringstream s;
      s << "target " << i << ": point is not finite";
      throw std::invalid_argument(s.str());
    }
  for (size_t i = 0; i < points.size(); ++i) I.targets[i].point = points[i];
}

Eigen::MatrixXd Deformation::constraintCurvature(const Eigen::VectorXd& x,
                                                 const Eigen::VectorXd& u) const {
  if (x.size() != impl_->initial.numVariables() || u.size() != impl_->cor4.size())
    throw std::invalid_argument("wrong x or u size");
  return impl_->constraintCurvature(x, u);
}

Eigen::VectorXd Deformation::constraintValues(const Eigen::VectorXd& x,
                                              Eigen::MatrixXd* jacobian) const {
  Eigen::VectorXd c;
  impl_->constraints(x, &c, jacobian);
  return c;
}

namespace {

const char* resultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval_reached";
    case nlopt::FTOL_REACHED:
      return "ftol_reached";
    case nlopt::XTOL_REACHED:
      return "xtol_reached";
    case nlopt::MAXEVAL_REACHED:
      return "maxeval_reached";
    case nlopt::MAXTIME_REACHED:
      return "maxtime_reached";
    case nlopt::ROUNDOFF_LIMITED:
      return "roundoff_limited";
    case nlopt::FORCED_STOP:
      return "forced_stop";
    case nlopt::INVALID_ARGS:
      return "invalid_args";
    case nlopt::OUT_OF_MEMORY:
      return "out_of_memory";
    default:
      return "failure";
  }
}

}  // namespace

// Gauss-Newton SQP. Each iteration: the model Hessian H at the feasible x (Gauss-Newton, see
// modelHessian; with Options::constraintCurvature plus Σ u_i ∇²c_i for the last multipliers),
// the gradient g, the Cor. 4 constraints linearized, c + J d <= 0, and the QP
// min ½dᵀ(H + μ·tr(H)/n·I)d + gᵀd over them (dual active set, solveDualQp). A trial point x + αd
// (α = 1, ½, ¼, ⅛) is corrected back onto the constraints that are active in the QP or violated
// (Newton steps of minimal H-norm on c_V = −τ, τ a tiny interior margin: the second-order
// correction) and accepted when it is feasible and lowers f by the Armijo fraction of αgᵀd.
// The Levenberg-Marquardt damping μ follows the model's quality: after a full step Nielsen's
// rule on the ratio of actual to predicted decrease scales it (down to a tenth when the model
// was right, up to twice when it was far off), a step shortened to α multiplies it by 2/α, a
// failed one by 10: the pole directions the energy hardly sees would otherwise give huge
// steps. It changes the path, not the KKT point. Every iterate is feasible, so the result is
// the last one.
Eigen::VectorXd Deformation::Impl::gaussNewtonSqp(const Eigen::VectorXd& start,
                                                  std::chrono::steady_clock::time_point t0,
                                                  Summary* summary) const {
  Summary& S = *summary;
  const int n = initial.numVariables();
  const double feasTol = 1e-9 * eps;  // accepted violation of ε − sign·det
  const double interior = 0.5 * feasTol;
  const double muMin = 1e-12, muMax = 1e12;
  const int lineSearchSteps = 4;
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  Eigen::VectorXd x = start, g(n), gt(n), c, ct, xt;
  Eigen::MatrixXd Jc, Jt;
  double f = evaluate(x.data(), g.data());
  double mu = 1e-8;
  const int fairingRefresh = options.hessianRefresh;
  int fairAge = 0;
  Eigen::MatrixXd Hfair;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(cor4.size());  // multipliers of the last QP
  // Z: a basis of the directions the SQP moves in. Those the energy hardly sees (eigenvalues of
  // the model Hessian at the start below nullSpaceTolerance × the largest, e.g. translating a
  // nearly planar curve along its plane's normal) are held fixed, as SLSQP's preconditioned
  // quasi-Newton model does in effect: along them the minimum lies far away (poles moved by
  // 100 times the web's size for a 0.01% lower energy) and takes hundreds of iterations.
  Eigen::MatrixXd Z = Eigen::MatrixXd::Identity(n, n);
  if (options.nullSpaceTolerance > 0.0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(
        hessian(x.data(), modelStencils, modelLambda, modelSamples));
    if (es.info() == Eigen::Success) {
      const Eigen::VectorXd& ev = es.eigenvalues();  // ascending
      int frozen = 0;
      while (frozen < n - 1 && ev[frozen] <= options.nullSpaceTolerance * ev[n - 1]) ++frozen;
      if (frozen > 0) Z = es.eigenvectors().rightCols(n - frozen);
      S.frozenDirections = frozen;
    }
  }
  S.termination.clear();
  while (S.termination.empty()) {
    if (evaluations >= options.maxEvaluations) {
      S.termination = "maxeval_reached";
      break;
    }
    if (elapsed() >= options.timeLimitS) {
      S.termination = "maxtime_reached";
      break;
    }
    // The fairing part (the costly one: hundreds of stencils) is refreshed every few
    // iterations; the targets' part every iteration.
    if (fairAge++ % fairingRefresh == 0)
      Hfair = hessian(x.data(), modelStencils, modelLambda, modelSamples, false);
    Eigen::MatrixXd H = Hfair + hessian(x.data(), {}, 0.0, targetSamples, true);
    if (options.constraintCurvature && u.any()) H += constraintCurvature(x, u);
    constraints(x, &c, &Jc);
    // The model in the free directions y, d = Z y.
    const Eigen::MatrixXd Hr = Z.transpose() * H * Z;
    const Eigen::VectorXd gr = Z.transpose() * g;
    const Eigen::MatrixXd Ar = Jc * Z;
    const double ridgeR = Hr.trace() / Hr.rows() + 1e-300;
    // QPs at this x with growing damping until a step is accepted.
    while (S.termination.empty()) {
      if (evaluations >= options.maxEvaluations) {
        S.termination = "maxeval_reached";
        break;
      }
      Eigen::MatrixXd Hm = Hr;
      Hm.diagonal().array() += mu * ridgeR;
      const QpResult qp = solveDualQp(Hm, gr, Ar, -c, 1e-13 * std::max(1.0, x.norm()));
      ++S.iterations;
      if (!qp.ok && qp.notPositiveDefinite && mu < muMax) {
        mu = std::max(10.0 * mu, 1e-6);  // the constraint curvature made H indefinite
        continue;
      }
      if (!qp.ok) {
        S.termination = "failure";
        S.message = "the SQP subproblem failed: " + qp.message;
        break;
      }
      const Eigen::VectorXd d = Z * qp.d;
      const double slope = g.dot(d);
      const double predicted = -(slope + 0.5 * qp.d.dot(Hr * qp.d));
      const double scale = std::abs(f) + 1e-300;
      if (predicted <= 0.1 * options.relativeTolerance * scale || slope >= 0.0) {
        S.termination = "ftol_reached";  // no model decrease left: a KKT point
        break;
      }
      const Eigen::LLT<Eigen::MatrixXd> llt(Hm);
      auto feasibleTrial = [&](double alpha) {
        xt = x + alpha * d;
        for (int it = 0; it < 6; ++it) {
          constraints(xt, &ct, &Jt);
          std::vector<int> V;
          for (int i = 0; i < ct.size(); ++i)
            if (ct[i] > 0.0 || (it == 0 && alpha == 1.0 && qp.u[i] > 0.0)) V.push_back(i);
          if (ct.maxCoeff() <= feasTol && (it > 0 || V.empty())) return true;
          Eigen::MatrixXd JV(V.size(), n);
          Eigen::VectorXd cV(V.size());
          for (size_t k = 0; k < V.size(); ++k)
            JV.row(k) = Jt.row(V[k]), cV[k] = ct[V[k]] + interior;
          const Eigen::MatrixXd JVr = JV * Z;
          const Eigen::MatrixXd HiJt = llt.solve(JVr.transpose());
          const Eigen::VectorXd y = (JVr * HiJt).ldlt().solve(cV);
          if (!y.allFinite()) return false;
          xt -= Z * (HiJt * y);
        }
        return false;
      };
      double ft = 0.0, alpha = 1.0;
      bool accepted = false;
      for (int ls = 0; ls < lineSearchSteps && evaluations < options.maxEvaluations;
           ++ls, alpha *= 0.5) {
        if (!feasibleTrial(alpha)) continue;
        ft = evaluate(xt.data(), gt.data());
        if (std::isfinite(ft) && ft < f && ft <= f + 1e-4 * alpha * slope) {
          accepted = true;
          break;
        }
      }
      if (!accepted) {
        mu = std::max(10.0 * mu, 1e-8);
        if (mu > muMax) S.termination = "roundoff_limited";
        continue;
      }
      // Damping after an accepted step. A full one: by how well the model predicted it,
      // Nielsen's rule on ρ = actual / predicted decrease (μ falls for ρ > ½, to a tenth at
      // most, and rises for ρ < ½, to twice at most). ρ also carries the second-order
      // correction and a fairing Hessian up to hessianRefresh iterations old. A shortened one
      // (α < 1): twice the factor it was too long, from at least 1e-8 (μ may have fallen to
      // muMin).
      if (alpha == 1.0) {
        const double rho = (f - ft) / predicted;
        mu = std::max(muMin, mu * std::max(0.1, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
      } else {
        mu = std::min(muMax, std::max(mu, 1e-8) * 2.0 / alpha);
      }
      u = qp.u;
      const double decrease = f - ft;
      x = xt;
      g = gt;
      f = ft;
      S.energyHistory.push_back(f);
      S.timeHistory.push_back(elapsed());
      if (decrease <= options.relativeTolerance * scale) S.termination = "ftol_reached";
      break;  // a new model at the new x
    }
  }
  S.rounds = 1;
  S.activeConstraints = S.numConstraints;
  return x;
}

Eigen::VectorXd Deformation::Impl::slsqp(const Eigen::VectorXd& start,
                                         std::chrono::steady_clock::time_point t0,
                                         Summary* summary) const {
  const Impl& I = *this;
  Summary& S = *summary;
  const int n = I.initial.numVariables();
  const int m = I.cor4.size();
  auto cv = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd c;
    constraints(x, &c, nullptr);
    return c;
  };
  // Screening: SLSQP's QP costs grow with the number of constraints, and most Cor. 4 triples
  // stay far from active. Start with those whose margin sign·det is within `screening` times
  // the smallest; if the result violates a left-out one, add all that are violated or close and
  // solve again from the best fully feasible iterate (track() checks every triple).
  const Eigen::VectorXd d0 = I.cor4.determinants(start) * static_cast<double>(I.cor4.sign());
  std::vector<char> isActive(m, 0);
  for (int k = 0; k < m; ++k)
    isActive[k] = I.options.screening <= 0.0 || d0[k] <= I.options.screening * d0.minCoeff();
  I.bestF = I.evaluate(start.data(), nullptr);
  I.bestX = start;
  Eigen::VectorXd X = start;
  for (int round = 0;; ++round) {
    I.active.clear();
    for (int k = 0; k < m; ++k)
      if (isActive[k]) I.active.push_back(k);
    I.xs = I.bestX;
    I.lastImprovement = I.evaluations;
    I.stalled = false;
    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(n));
    opt.set_min_objective(
        [](unsigned nn, const double* y, double* g, void* data) {
          const Impl& D = *static_cast<const Impl*>(data);
          const Eigen::VectorXd x = D.xs + D.T * Eigen::Map<const Eigen::VectorXd>(y, nn);
          Eigen::VectorXd gx(g ? nn : 0);
          const double f = D.evaluate(x.data(), g ? gx.data() : nullptr);
          if (g) Eigen::Map<Eigen::VectorXd>(g, nn) = D.T.transpose() * gx;
          D.track(x, f);
          return f;
        },
        const_cast<Impl*>(&I));
    // Constraint values ε − sign·det <= 0 (Cor. 4) of the active triples, gradients row-major.
    opt.add_inequality_mconstraint(
        [](unsigned mm, double* result, unsigned nn, const double* y, double* g, void* data) {
          const Impl& D = *static_cast<const Impl*>(data);
          const Eigen::VectorXd x = D.xs + D.T * Eigen::Map<const Eigen::VectorXd>(y, nn);
          using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
          const int all = D.cor4.size();
          std::vector<double> det(all);
          RowMajor Jx;
          if (g) Jx.resize(all, nn);
          D.cor4.evaluate(x.data(), det.data(), g ? Jx.data() : nullptr);
          const double s = D.cor4.sign();
          if (g) Eigen::Map<RowMajor>(g, mm, nn).setZero();
          for (unsigned k = 0; k < mm; ++k) {
            const int row = D.active[k];
            result[k] = D.eps - s * det[row];
            if (!g) continue;
            // Each row of Jx has 18 non-zeros (two poles per difference): multiply sparsely.
            Eigen::Map<RowMajor> G(g, mm, nn);
            for (unsigned c = 0; c < nn; ++c)
              if (Jx(row, c) != 0.0) G.row(k) -= s * Jx(row, c) * D.T.row(c);
          }
        },
        const_cast<Impl*>(&I), std::vector<double>(I.active.size(), 1e-9 * I.eps));
    opt.set_ftol_rel(I.options.relativeTolerance);
    opt.set_xtol_rel(1e-12);
    opt.set_maxeval(std::max(1, I.options.maxEvaluations - I.evaluations));
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    opt.set_maxtime(std::max(1e-3, I.options.timeLimitS - elapsed));

    std::vector<double> y(n, 0.0);  // y = 0 is the round's start
    double f = I.bestF;
    try {
      S.termination = resultName(opt.optimize(y, f));
    } catch (const nlopt::roundoff_limited&) {
      S.termination = "roundoff_limited";  // y holds the last iterate
    } catch (const nlopt::forced_stop&) {
      S.termination = I.stalled ? "stalled" : "forced_stop";
    } catch (const std::exception& e) {
      S.termination = "failure";
      S.message = e.what();
    }
    X = I.xs + I.T * Eigen::Map<Eigen::VectorXd>(y.data(), n);
    // Prefer the best feasible iterate over SLSQP's last point when that is worse or infeasible.
    const bool finite = X.allFinite();
    const Eigen::VectorXd c = finite ? cv(X) : Eigen::VectorXd();
    const bool feasible = finite && c.maxCoeff() <= 1e-6 * I.eps;
    if (!feasible || I.evaluate(X.data(), nullptr) > I.bestF) X = I.bestX;
    ++S.rounds;
    if (feasible || !finite || !S.message.empty() || I.evaluations >= I.options.maxEvaluations)
      break;
    // Add the left-out triples that the last point violated or came close to.
    bool added = false;
    for (int k = 0; k < m; ++k)
      if (!isActive[k] && c[k] > -I.eps) isActive[k] = 1, added = true;
    if (!added) break;
  }
  S.activeConstraints = static_cast<int>(I.active.size());
  return X;
}

planar::PlanarWebSurface Deformation::solve(Summary* summary,
                                            const planar::PlanarWebSurface* start) const {
  const Impl& I = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  I.evaluations = 0;
  Summary S;
  S.algorithm = toString(I.options.algorithm);
  S.epsilon = I.eps;
  S.numConstraints = I.cor4.size();
  Eigen::VectorXd x0 = I.x0;
  if (start) {
    // A warm start must have the same pole layout and keep every Cor. 4 margin.
    Eigen::VectorXd xs = start->poleVector();
    if (xs.size() == x0.size() && start->poleOffsets() == I.offsets && xs.allFinite()) {
      Eigen::VectorXd c;
      I.constraints(xs, &c, nullptr);
      if (c.maxCoeff() <= 1e-6 * I.eps) x0 = xs, S.warmStart = true;
    }
  }
  S.initialEnergy = I.evaluate(x0.data(), nullptr);
  Eigen::VectorXd X =
      I.options.algorithm == Algorithm::kSlsqp ? I.slsqp(x0, t0, &S) : I.gaussNewtonSqp(x0, t0, &S);
  S.evaluations = I.evaluations;
  S.finalEnergy = I.evaluate(X.data(), nullptr, &S.fairingEnergy);

  const Eigen::VectorXd c = constraintValues(X, nullptr);
  S.minConstraintMargin = -c.maxCoeff();
  S.constraintsSatisfied = S.minConstraintMargin >= -1e-6 * I.eps;

  std::optional<planar::PlanarWebSurface> result;
  try {
    result = I.initial.withPoleVector(X);
  } catch (const std::invalid_argument& e) {
    S.message =
        std::string("the result is a degenerate web (") + e.what() + "); kept the initial web";
    result = I.initial;
    S.constraintsSatisfied = true;
    X = I.x0;
  }
  for (int i = 0; i < I.numDragged; ++i) {
    const auto& t = I.targets[i];
    S.targetDistances.push_back((result->point(t.uv[0], t.uv[1]) - t.point).norm());
  }
  for (size_t i = I.numDragged; i < I.targets.size(); ++i) {
    const auto& t = I.targets[i];
    const double d = (result->point(t.uv[0], t.uv[1]) - t.point).norm();
    S.maxAuxiliaryDisplacement = std::max(S.maxAuxiliaryDisplacement, d);
    if (I.reduced[i - I.numDragged] >= 0.5)
      S.maxFarDisplacement = std::max(S.maxFarDisplacement, d);
  }
  const bool stopped = S.termination != "failure" && S.termination != "invalid_args" &&
                       S.termination != "out_of_memory" && S.termination != "forced_stop";
  S.success = stopped && S.constraintsSatisfied && S.message.empty();
  if (S.message.empty()) {
    std::ostringstream s;
    s << (I.options.algorithm == Algorithm::kSlsqp ? "SLSQP " : "Gauss-Newton SQP ")
      << S.termination << " after " << S.evaluations << " evaluations";
    if (S.iterations > 0) s << " (" << S.iterations << " iterations)";
    s << ", energy " << S.initialEnergy << " -> " << S.finalEnergy
      << (S.constraintsSatisfied ? ", Cor. 4 satisfied" : ", Cor. 4 VIOLATED");
    S.message = s.str();
  }
  S.timeS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (summary) *summary = S;
  return *result;
}

}  // namespace hexweb::deform
