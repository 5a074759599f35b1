// Gauss-Newton with Levenberg-Marquardt regularization (paper Sec. 3.4, [MNT04]) over a
// Problem: sparse normal equations JᵀJ + μ·D, factored by CHOLMOD (supernodal), with the
// sparsity pattern analyzed once and refactored each iteration.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "kernel/solve/problem.h"

namespace hexweb::solve {

// A callback's answer. FinishExactly: the caller's own stop test fired (its figures stalled);
// stop, or, while IterationInfo::inexact, start the exact finish (Options::exactFinish).
enum class Verdict { Continue, Stop, FinishExactly };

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
  // gradients with pcgPreconditioner (falling back to the next method when they do not
  // converge). Auto: Pcg when the problem has auxiliary variables (planes, circles), else
  // Direct. Default Auto.
  enum class LinearSolver { Auto, Direct, Pcg };
  LinearSolver linearSolver = LinearSolver::Auto;
  // PCG's preconditioner. VertexDecoupled: CHOLMOD on JᵀJ + μD without vertex-vertex
  // couplings (falls back to Direct when PCG does not converge within pcgMaxIterations); its
  // factor grows with the square of the number of polylines. BlockJacobi: the diagonal blocks
  // of JᵀJ + μD (a vertex, a plane), O(#V); when PCG does not converge within
  // pcgJacobiMaxIterations the solve moves on to VertexDecoupled. Cheap per step, but at a
  // given pcgTolerance its steps are far less exact; it pays with pcgModelTolerance. Default
  // BlockJacobi (with the model test and the exact finish below).
  enum class Preconditioner { VertexDecoupled, BlockJacobi };
  Preconditioner pcgPreconditioner = Preconditioner::BlockJacobi;
  // PCG stops at |residual| <= pcgTolerance·|rhs| (an inexact Gauss-Newton step; the energy
  // model's decrease is computed from the step taken). Default 1e-3.
  double pcgTolerance = 1e-3;
  // When > 0: PCG also stops by Nash and Sofer's truncated-Newton test at this η, when an
  // iteration lowers the quadratic model by less than η times the mean decrease so far (Ceres'
  // LM uses it with η = 0.1). A test on the model, so it means the same under any
  // preconditioner, unlike the residual tolerance; truncated steps regularize the step
  // themselves, as in a Steihaug trust region. With BlockJacobi and 0.01, the planar dome web
  // (closest start, one level) reaches planarity 1e-5 in 12 iterations and 0.75 s of solve at
  // 20k vertices (VertexDecoupled at η 0: 53 iterations, 29 s), and 100 iterations take 5.9 s
  // (54 s; Ceres with CGNR + Jacobi: 11.7 s to its convergence, at a higher energy). η 0.1 is
  // too loose (the steep bump of tests/apps/minimal ends at 8 times the energy). Default 0.01.
  double pcgModelTolerance = 0.01;
  // PCG iterations before falling back, VertexDecoupled and BlockJacobi. Defaults 300, 1000.
  int pcgMaxIterations = 300;
  int pcgJacobiMaxIterations = 1000;
  // While the steps are inexact (block Jacobi, or truncated by pcgModelTolerance), a stop
  // test (relative decrease, stall, step size, rejected steps, the caller's FinishExactly)
  // does not end the solve: it starts the exact finish, VertexDecoupled PCG at pcgTolerance
  // without the model test, whose own stop tests end it. Truncated steps stop gaining before
  // the minimum on some webs: the untuned 4k-vertex steep bump of tests/apps/minimal stopped
  // at planarity 2.1e-5 and edge ratio 2.28 without the finish (or with it on the fine level
  // only: its coarse level had set the basin), and at 5.5e-6 and 1.86 with it on every level
  // (VertexDecoupled alone: 3.0e-6, 1.76). Default true.
  bool exactFinish = true;
  // Called after each iteration (progress, cancellation, the caller's own stop tests).
  std::function<Verdict(const struct IterationInfo&)> callback;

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
  // The steps are truncated or block-Jacobi ones and the exact finish is still to come
  // (Options::exactFinish): a stop test now starts it instead of ending the solve.
  bool inexact = false;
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
  int exactFinishAt = 0;        // the iteration after which the exact finish began (0: it did not)
  bool usable() const { return termination != Termination::Failure; }
};

// Minimizes Σ weight·‖r‖² over problem.x() in place. Never leaves NaN in x: a non-finite
// evaluation is a Failure and x keeps its last finite accepted value.
Summary solveLevenbergMarquardt(Problem& problem, const Options& options);

}  // namespace hexweb::solve
