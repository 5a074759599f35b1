// Gauss-Newton with Levenberg-Marquardt regularization (paper Sec. 3.4, [MNT04]) over a
// Problem: sparse normal equations JᵀJ + μ·D, factored by CHOLMOD (supernodal), with the
// sparsity pattern analyzed once and refactored each iteration.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "kernel/solve/problem.h"

namespace hexweb::solve {

struct Options {
  // Iteration limit (>= 1). Default 200.
  int maxIterations = 200;
  // Wall-clock limit in seconds (> 0). Default 120.
  double timeLimitS = 120.0;
  // Stop when an accepted step lowers the energy by less than this fraction. Default 1e-9.
  double functionTolerance = 1e-9;
  // Stop when max |gradient| <= this (in energy units). Default 1e-14.
  double gradientTolerance = 1e-14;
  // Stop when |step| <= this · (|x| + this). Default 1e-10.
  double stepTolerance = 1e-10;
  // Initial μ relative to max diag(JᵀJ). Default 1e-4.
  double initialLambda = 1e-4;
  // Give up after this many consecutive rejected steps. Default 12.
  int maxRejected = 12;
  // Stop when this many accepted steps in a row did not lower the best energy by the
  // function tolerance (closest-point terms make the energy jitter). Default 3.
  int maxStalled = 3;
  // Linear solver for the normal equations. Direct: CHOLMOD on JᵀJ + μD. Pcg: conjugate
  // gradients preconditioned by CHOLMOD on JᵀJ + μD without vertex-vertex couplings
  // (falls back to Direct when it does not converge). Auto: Pcg when the problem has
  // auxiliary variables (planes, circles), else Direct. Default Auto.
  enum class LinearSolver { Auto, Direct, Pcg };
  LinearSolver linearSolver = LinearSolver::Auto;
  // PCG's preconditioner. VertexDecoupled: CHOLMOD on JᵀJ + μD without vertex-vertex
  // couplings (falls back to Direct when PCG does not converge within pcgMaxIterations); its
  // factor grows with the square of the number of polylines. BlockJacobi: the diagonal blocks
  // of JᵀJ + μD (a vertex, a plane), O(#V); when PCG does not converge within
  // pcgJacobiMaxIterations the solve moves on to VertexDecoupled. Cheap per step, but at a
  // given pcgTolerance its steps are far less exact; it pays with pcgModelTolerance. Default
  // VertexDecoupled.
  enum class Preconditioner { VertexDecoupled, BlockJacobi };
  Preconditioner pcgPreconditioner = Preconditioner::VertexDecoupled;
  // PCG stops at |residual| <= pcgTolerance·|rhs| (an inexact Gauss-Newton step; the energy
  // model's decrease is computed from the step taken). Default 1e-3.
  double pcgTolerance = 1e-3;
  // When > 0: PCG also stops by Nash and Sofer's truncated-Newton test at this η, when an
  // iteration lowers the quadratic model by less than η times the mean decrease so far (Ceres'
  // LM uses it with η = 0.1). A test on the model, so it means the same under any
  // preconditioner, unlike the residual tolerance; truncated steps regularize the step
  // themselves, as in a Steihaug trust region. With BlockJacobi and 0.01, the planar dome web
  // (closest start, one level) reaches planarity 1e-5 in 12 iterations and 0.7 s of solve at
  // 20k vertices (the defaults: 53 iterations, 30 s), and 100 iterations take 6.2 s (Ceres
  // with CGNR + Jacobi: 37.5 s). Not the default: untuned 4k-vertex planar webs of the test
  // suite (tests/apps/minimal: the steep bump, the sail vault) and the three-guide evolution
  // end worse. Default 0 (off).
  double pcgModelTolerance = 0.0;
  // PCG iterations before falling back, VertexDecoupled and BlockJacobi. Defaults 300, 1000.
  int pcgMaxIterations = 300;
  int pcgJacobiMaxIterations = 1000;
  // Called after each iteration (progress, cancellation: return false to stop).
  std::function<bool(const struct IterationInfo&)> callback;

  // True when every field is in range; otherwise false and a message naming the field.
  bool isValid(std::string* message) const;
};

enum class Termination { Converged, MaxIterations, TimeLimit, NoProgress, UserStopped, Failure };
const char* toString(Termination t);

struct IterationInfo {
  int iteration = 0;
  double energy = 0.0;
  std::vector<double> termEnergies;  // in Problem::terms() order
  double mu = 0.0;
  double stepNorm = 0.0;
  bool accepted = false;
  double elapsedS = 0.0;
  const double* x = nullptr;  // the current variables (valid during the callback)
};

struct Summary {
  Termination termination = Termination::Failure;
  std::string message;
  int iterations = 0;  // Gauss-Newton iterations (factorizations)
  int acceptedSteps = 0;
  double initialEnergy = 0.0;
  double finalEnergy = 0.0;
  std::vector<std::string> termNames;
  std::vector<double> initialTermEnergies;
  std::vector<double> finalTermEnergies;
  // Seconds per phase.
  double timeUpdate = 0.0;     // closest points (ICP) and other term updates
  double timeEvaluate = 0.0;   // residuals and Jacobian blocks
  double timeAssemble = 0.0;   // JᵀJ and Jᵀr
  double timeAnalyze = 0.0;    // CHOLMOD symbolic analysis
  double timeFactorize = 0.0;  // CHOLMOD numeric factorization (of the preconditioner for pcg)
  double timeSolve = 0.0;      // triangular solves, conjugate gradients
  double timeTotal = 0.0;
  int numVariables = 0;
  int numResiduals = 0;
  long nonZeros = 0;            // in the upper triangle of JᵀJ
  double factorNonZeros = 0.0;  // in the Cholesky factor L (of the preconditioner for pcg)
  std::string linearSolver;     // "pcg-jacobi", "pcg" or "direct" (at the end)
  long pcgIterations = 0;       // conjugate-gradient iterations in all
  int pcgFallbacks = 0;         // times PCG did not converge and the next method took over
  bool usable() const { return termination != Termination::Failure; }
};

// Minimizes Σ weight·‖r‖² over problem.x() in place. Never leaves NaN in x: a non-finite
// evaluation is a Failure and x keeps its last finite accepted value.
Summary solveLevenbergMarquardt(Problem& problem, const Options& options);

}  // namespace hexweb::solve
