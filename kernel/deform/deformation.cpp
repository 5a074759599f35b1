#include "kernel/deform/deformation.h"

#include <Eigen/Cholesky>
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

#include "kernel/lattice/lattice.h"

namespace hexweb::deform {

using planar::BasisAt;
using planar::CurvePoint;
using planar::NormalPlaneFamily;

const char* toString(WeightMode mode) {
  return mode == WeightMode::kParametric ? "parametric" : "euclidean";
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

  double evaluate(const double* x, double* grad) const;
  Eigen::MatrixXd gaussNewtonHessian(const double* x) const;
};

namespace {

// Fairing coefficients of second / third differences (paper Sec. 3, f_fair,II / III).
const double kCoefII[3] = {1.0, -2.0, 1.0};
const double kCoefIII[4] = {1.0, -3.0, 3.0, -1.0};

}  // namespace

double Deformation::Impl::evaluate(const double* x, double* grad) const {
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

Eigen::MatrixXd Deformation::Impl::gaussNewtonHessian(const double* x) const {
  const int n = initial.numVariables();
  std::array<std::vector<CurvePoint>, 3> cp;
  for (int r = 0; r < 3; ++r)
    for (const auto& B : bases[r])
      cp[r].push_back(NormalPlaneFamily::evaluate(B, x + 3 * offsets[r]));
  // ∂x_s/∂p_i^r = A_s^{-1} e_r (N_i'(c_r − x_s) + N_i ċ_r)ᵀ (see planar::addPoleGradient).
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> J(samples.size());
  for (size_t s = 0; s < samples.size(); ++s) {
    const auto& S = samples[s];
    const planar::PlaneIntersection I =
        planar::intersectNormalPlanes({cp[0][S[0]], cp[1][S[1]], cp[2][S[2]]});
    const Eigen::Matrix3d Ai = I.A.inverse();
    J[s].setZero(3, n);
    for (int r = 0; r < 3; ++r) {
      const BasisAt& B = bases[r][S[r]];
      const CurvePoint& P = cp[r][S[r]];
      for (int k = 0; k < B.N.size(); ++k)
        J[s].middleCols<3>(3 * (offsets[r] + B.first + k)) +=
            Ai.col(r) * (B.dN[k] * (P.c - I.x) + B.N[k] * P.dc).transpose();
    }
  }
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (size_t i = 0; i < targets.size(); ++i)
    H.selfadjointView<Eigen::Lower>().rankUpdate(J[targetSample[i]].transpose(), weights[i]);
  const int order = options.fairingOrder;
  const double* coef = order == 2 ? kCoefII : kCoefIII;
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jr(3, n);
  for (const auto& st : stencils) {
    Jr.setZero();
    for (int k = 0; k <= order; ++k) Jr += coef[k] * J[st[k]];
    H.selfadjointView<Eigen::Lower>().rankUpdate(Jr.transpose(), lambdaFair);
  }
  H.triangularView<Eigen::StrictlyUpper>() = H.transpose();
  return 2.0 * H;  // f = Σ w‖r‖²: Hessian 2 JᵀWJ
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
    if (pts.size() >= 3) {
      const lattice::Lattice L = lattice::Lattice::fromPoints(pts);
      const int order = options.fairingOrder;
      for (int r = 1; r <= 3; ++r)
        for (const auto& line : L.polylines(r)) {
          const auto& vs = line.vertices;
          for (size_t k = 0; k + order < vs.size(); ++k) {
            std::array<int, 4> st{0, 0, 0, 0};
            for (int q = 0; q <= order; ++q) {
              const auto ij = L.ij(vs[k + q]);
              st[q] = sampleOf.at({ij.i, ij.j});
            }
            I.stencils.push_back(st);
          }
        }
    }
    if (!I.stencils.empty()) I.lambdaFair = options.fairingWeight / I.stencils.size();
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
  const int n = initial.numVariables();
  I.T = Eigen::MatrixXd::Identity(n, n);
  if (options.precondition) {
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

Eigen::VectorXd Deformation::constraintValues(const Eigen::VectorXd& x,
                                              Eigen::MatrixXd* jacobian) const {
  const Impl& I = *impl_;
  const int m = I.cor4.size(), n = static_cast<int>(x.size());
  Eigen::VectorXd det(m);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J;
  if (jacobian) J.resize(m, n);
  I.cor4.evaluate(x.data(), det.data(), jacobian ? J.data() : nullptr);
  if (jacobian) *jacobian = -I.cor4.sign() * J;
  return Eigen::VectorXd::Constant(m, I.eps) - I.cor4.sign() * det;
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

planar::PlanarWebSurface Deformation::solve(Summary* summary) const {
  const Impl& I = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  const int n = I.initial.numVariables();
  const int m = I.cor4.size();
  I.evaluations = 0;
  Summary S;
  S.epsilon = I.eps;
  S.numConstraints = m;
  S.initialEnergy = I.evaluate(I.x0.data(), nullptr);

  // Screening: SLSQP's QP costs grow with the number of constraints, and most Cor. 4 triples
  // stay far from active. Start with those whose margin sign·det is within `screening` times
  // the smallest; if the result violates a left-out one, add all that are violated or close and
  // solve again from the best fully feasible iterate (track() checks every triple).
  const Eigen::VectorXd d0 = I.cor4.determinants(I.x0) * static_cast<double>(I.cor4.sign());
  std::vector<char> isActive(m, 0);
  for (int k = 0; k < m; ++k)
    isActive[k] = I.options.screening <= 0.0 || d0[k] <= I.options.screening * d0.minCoeff();
  I.bestF = S.initialEnergy;
  I.bestX = I.x0;
  Eigen::VectorXd X = I.x0;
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
    const Eigen::VectorXd c = finite ? constraintValues(X, nullptr) : Eigen::VectorXd();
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
  S.evaluations = I.evaluations;
  S.finalEnergy = I.evaluate(X.data(), nullptr);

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
    s << "SLSQP " << S.termination << " after " << S.evaluations << " evaluations, energy "
      << S.initialEnergy << " -> " << S.finalEnergy
      << (S.constraintsSatisfied ? ", Cor. 4 satisfied" : ", Cor. 4 VIOLATED");
    S.message = s.str();
  }
  S.timeS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (summary) *summary = S;
  return *result;
}

}  // namespace hexweb::deform
