// A small dense convex QP, min ½ dᵀHd + gᵀd subject to A d <= b with H symmetric positive
// definite, by the dual active-set method of Goldfarb and Idnani (1983): start at the
// unconstrained minimum −H⁻¹g, add the most violated constraint, and take partial steps that
// keep the multipliers of the active constraints >= 0 (dropping one when its multiplier reaches
// 0). Needs no feasible start. Sized for the deformation's SQP subproblems (tens of variables,
// hundreds of constraints, a few active); every step refactors the active set's Schur
// complement from scratch.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hexweb::deform {

struct QpResult {
  bool ok = false;      // optimal (false: H not positive definite, infeasible, or limit)
  std::string message;  // why not, when !ok
  bool notPositiveDefinite = false;  // !ok because H is not positive definite
  Eigen::VectorXd d;                 // the minimizer (the last iterate when !ok)
  Eigen::VectorXd u;        // multipliers of the m constraints (>= 0; 0 off the active set)
  std::vector<int> active;  // constraints held as equalities at d
  int steps = 0;            // partial and full steps taken
};

// `tolerance`: a constraint counts as violated when a_iᵀd − b_i > tolerance·‖a_i‖ (a distance in
// d's units). Rows of A that are zero are skipped when b_i >= 0 and make the problem infeasible
// otherwise.
QpResult solveDualQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A,
                     const Eigen::VectorXd& b, double tolerance, int maxSteps = 0);

}  // namespace hexweb::deform
