// Interactive deformation of a continuous planar web (paper Sec. 4): minimize eq. 12,
//   f = λ_fair f_fair + Σ_{i=1}^{M+N} w_i ‖x(u_i,v_i) − t_i‖²,
// over the control points of the three curves, subject to the Cor. 4 constraints
// sign·det(Δp_j¹, Δp_k², Δp_l³) >= ε, by SQP with analytic gradients: by default a Gauss-Newton
// SQP of its own (the Gauss-Newton Hessian of the least-squares energy, the Cor. 4 constraints
// linearized as an active set in a dual QP, second-order correction back onto them, a line
// search on feasible iterates), or NLopt LD_SLSQP.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "kernel/planar/cor4_constraints.h"
#include "kernel/planar/planar_web_surface.h"

namespace hexweb::deform {

// A dragged point: x(uv) should move to `point`.
struct Target {
  std::array<double, 2> uv{0.0, 0.0};
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

// δ of the auxiliary weights w_i = ω(δ_i) (paper Sec. 4).
enum class WeightMode {
  kParametric,  // δ_i = min_j ‖(u_i,v_i) − (u_j,v_j)‖ over the dragged points
  kEuclidean,   // δ_i = min_j ‖x*(u_i,v_i) − x*(u_j,v_j)‖ on the initial web
};

// The SQP of Deformation::solve.
enum class Algorithm {
  kGaussNewton,  // Gauss-Newton SQP with an active set (the default, see solve())
  kSlsqp,        // NLopt LD_SLSQP (quasi-Newton; does not use the least-squares structure)
};

struct Options {
  Algorithm algorithm = Algorithm::kGaussNewton;
  // Gauss-Newton: the fairing part of the model Hessian is taken on the sub-lattice of every
  // k-th fairing sample in u and v (k times the spacing, its weight scaled by k^(−2·order) so
  // that it approximates the same energy). The energy and its gradient always use every sample,
  // so k changes the iterations, not the minimizer; 1 = the exact Gauss-Newton Hessian.
  int hessianStride = 3;
  // Gauss-Newton: the fairing part of the model Hessian (the costly one, hundreds of stencils)
  // is recomputed every this many iterations, the targets' part every iteration. On the Fig. 12
  // setups 10 gives the same iterations as 1 (the fairing curvature changes little).
  int hessianRefresh = 10;
  // Gauss-Newton: add the curvature of the Cor. 4 constraints (Σ u_i ∇²c_i, the last QP's
  // multipliers) to the model Hessian, the full Lagrangian Hessian of an SQP. Off by default:
  // measured on the Fig. 12 setups it does not lower the iterations (row 2 needs more).
  bool constraintCurvature = false;
  // Gauss-Newton: pole directions whose curvature in the model Hessian at the start is at most
  // this fraction of the largest are held fixed (the energy hardly sees them: on Fig. 12 row 2
  // five directions at 1e-11, e.g. moving a nearly planar curve along its plane's normal, where
  // the exact minimum lies 100 web sizes away for a 0.01% lower energy); 0 = none.
  double nullSpaceTolerance = 1e-9;
  // How δ is measured for the auxiliary weights.
  WeightMode weightMode = WeightMode::kEuclidean;
  // ω(δ) = (α δ_red + β (1 − δ_red))², δ_red in [0,1]: the farthest auxiliary points get α²,
  // the nearest β² (0 <= β <= α <= 1; the paper uses β << α).
  double alpha = 0.5;
  double beta = 0.02;
  // N auxiliary targets t_i = x*(u_i,v_i): an nu by nv grid over the (u,v) box of the
  // domain, kept inside the domain.
  std::array<int, 2> auxiliary{7, 7};
  // Fine regular sample for f_fair: an n by n grid over the domain box (kept inside).
  std::array<int, 2> fairingSamples{49, 49};
  // 2: f_fair,II, 3: f_fair,III (paper Sec. 3), over the three families of the sample.
  int fairingOrder = 3;
  // Normalized fairing weight: λ_fair = fairingWeight / (number of fairing summands).
  double fairingWeight = 1.0;
  // Cor. 4 margin ε (length³); 0 = automatic, 0.1 × the smallest sign·det of the initial web.
  double epsilon = 0.0;
  // Limits of the SQP: objective evaluations, wall time, relative decrease of f (both
  // algorithms stop when an accepted step lowers f by less than relativeTolerance·f).
  int maxEvaluations = 500;
  double timeLimitS = 30.0;
  double relativeTolerance = 1e-6;
  // SLSQP only: stop ("stalled") when the best feasible energy has not dropped by relativeTolerance
  // for this many evaluations; the best feasible iterate is returned in any case.
  int stallEvaluations = 60;
  // SLSQP only: run SQP in coordinates where the Gauss-Newton Hessian of eq. 12 at the start is the
  // identity (a linear change of the pole variables; halves the SLSQP evaluations of the
  // Fig. 12 row-1 setup).
  bool precondition = true;
  // SLSQP only. Constraint screening: SLSQP starts with the Cor. 4 triples whose initial sign·det
  // is at most screening × the smallest; triples the result violates are added and the solve is
  // repeated, so the result satisfies every triple. 0 = pass all triples from the start (the
  // default: each restart loses SLSQP's quasi-Newton model, which costs more than it saves
  // unless many triples are far from active).
  double screening = 0.0;

  // False with a reason for out-of-range values.
  bool isValid(std::string* error) const;
};

struct Summary {
  // NLopt result ("ftol_reached", "xtol_reached", "maxeval_reached", "maxtime_reached",
  // "roundoff_limited", ...) or "stalled" (see Options::stallEvaluations). Gauss-Newton uses the
  // same names: "ftol_reached" (converged), "maxeval_reached", "maxtime_reached",
  // "roundoff_limited" (no step along the SQP direction lowers f: converged to rounding),
  // "failure" (the QP failed; the best feasible iterate is returned).
  std::string termination;
  std::string algorithm;     // "gauss-newton" or "slsqp"
  std::string message;       // one line for humans
  bool success = false;      // converged or stopped by a limit, result satisfies Cor. 4
  int evaluations = 0;       // objective evaluations (SQP iterations incl. line search)
  int iterations = 0;        // Gauss-Newton SQP iterations (QPs solved); 0 for SLSQP
  bool warmStart = false;    // solve() started from a given web rather than the initial one
  int frozenDirections = 0;  // Gauss-Newton: directions held fixed (Options::nullSpaceTolerance)
  double timeS = 0.0;
  double setupTimeS = 0.0;
  double initialEnergy = 0.0;
  double finalEnergy = 0.0;
  double fairingEnergy = 0.0;  // the λ_fair f_fair part of finalEnergy
  // Gauss-Newton: f and the time since the start of solve() after each accepted step (the
  // progress a front end or a benchmark can look at; empty for SLSQP).
  std::vector<double> energyHistory, timeHistory;
  double epsilon = 0.0;
  int numConstraints = 0;               // Cor. 4 triples
  int activeConstraints = 0;            // of them passed to SLSQP in the last round (screening)
  int rounds = 0;                       // SLSQP runs (more than 1 when screening added triples)
  double minConstraintMargin = 0.0;     // min over triples of sign·det − ε at the result
  bool constraintsSatisfied = false;    // sign·det >= ε·(1 − 1e-6) for every triple
  std::vector<double> targetDistances;  // ‖x(u_i,v_i) − t_i‖, dragged targets, at the result
  double maxAuxiliaryDisplacement = 0.0;  // over all auxiliary points
  double maxFarDisplacement = 0.0;        // over auxiliary points with δ_red >= 0.5
};

// Prepared once (bases at every sample, weights, constraints); solve() can run repeatedly.
class Deformation {
 public:
  // Throws std::invalid_argument for invalid options, no dragged targets, a target outside the
  // domain, or an initial web that violates Cor. 4 (no feasible start).
  Deformation(const planar::PlanarWebSurface& initial, const planar::ParameterDomain& domain,
              std::vector<Target> targets, const Options& options);
  ~Deformation();
  Deformation(Deformation&&) noexcept;

  // Runs the SQP from the initial poles, or from `start` (a warm start, e.g. the result of the
  // previous drag: a web of the same curve structure; it is used only if it satisfies Cor. 4
  // with the margin ε, else the solve starts from the initial web). Returns the deformed web.
  planar::PlanarWebSurface solve(Summary* summary,
                                 const planar::PlanarWebSurface* start = nullptr) const;

  // Moves the M dragged targets to new points (their (u,v) and so every weight stay): the
  // drag loop of an interactive front end. Throws std::invalid_argument for a wrong count or a
  // non-finite point.
  void setDraggedPoints(const std::vector<Eigen::Vector3d>& points);

  // Eq. 12 at pole vector x (PlanarWebSurface::poleVector layout); fills `grad` if non-null.
  double energy(const Eigen::VectorXd& x, Eigen::VectorXd* grad) const;
  // Gauss-Newton Hessian 2 Σ (∂r/∂x)ᵀ W (∂r/∂x) of eq. 12 at x (the preconditioner's H).
  Eigen::MatrixXd gaussNewtonHessian(const Eigen::VectorXd& x) const;
  // The Gauss-Newton SQP's model Hessian at x: the dragged and auxiliary targets exactly, the
  // fairing on the sub-lattice of Options::hessianStride (equal to gaussNewtonHessian for 1).
  Eigen::MatrixXd modelHessian(const Eigen::VectorXd& x) const;
  // The fairing part λ_fair f_fair of eq. 12 at x.
  double fairingEnergy(const Eigen::VectorXd& x) const;
  // Constraint values ε − sign·det (<= 0 is feasible) and their m by n Jacobian.
  Eigen::VectorXd constraintValues(const Eigen::VectorXd& x, Eigen::MatrixXd* jacobian) const;
  // Σ_i u_i ∇²c_i(x) for multipliers u of the constraint values above (the curvature of the
  // Cor. 4 constraints in the SQP's Lagrangian Hessian).
  Eigen::MatrixXd constraintCurvature(const Eigen::VectorXd& x, const Eigen::VectorXd& u) const;

  const planar::Cor4Constraints& constraints() const;
  double epsilon() const;
  // w_i of the M dragged then N auxiliary targets.
  const std::vector<double>& weights() const;
  // All M+N target (u,v) and points.
  const std::vector<Target>& allTargets() const;
  int numDragged() const;
  int numFairingSamples() const;
  int numFairingSummands() const;
  // Reduced distances δ_red of the auxiliary points.
  const std::vector<double>& reducedDistances() const;

  // Implementation state (public only so that the NLopt callbacks can name it).
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

const char* toString(WeightMode mode);
const char* toString(Algorithm algorithm);

}  // namespace hexweb::deform
