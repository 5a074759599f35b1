#include "kernel/deform/dual_qp.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace hexweb::deform {

QpResult solveDualQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A,
                     const Eigen::VectorXd& b, double tolerance, int maxSteps) {
  const int n = static_cast<int>(g.size());
  const int m = static_cast<int>(b.size());
  QpResult R;
  R.u = Eigen::VectorXd::Zero(m);
  const Eigen::LLT<Eigen::MatrixXd> llt(H);
  if (llt.info() != Eigen::Success) {
    R.d = Eigen::VectorXd::Zero(n);
    R.message = "the QP matrix is not positive definite";
    R.notPositiveDefinite = true;
    return R;
  }
  const Eigen::MatrixXd Hinv = llt.solve(Eigen::MatrixXd::Identity(n, n));
  // Rows scaled to unit length, so that violations and tolerances are distances in d.
  Eigen::VectorXd norm(m);
  for (int i = 0; i < m; ++i) norm[i] = A.row(i).norm();
  for (int i = 0; i < m; ++i)
    if (norm[i] == 0.0 && b[i] < 0.0) {
      R.d = -Hinv * g;
      R.message = "a zero constraint row with negative right-hand side (infeasible)";
      return R;
    }
  auto row = [&](int i) -> Eigen::VectorXd { return A.row(i).transpose() / norm[i]; };
  auto rhs = [&](int i) { return b[i] / norm[i]; };

  Eigen::VectorXd d = -Hinv * g;
  std::vector<int> act;            // active constraints (scaled rows)
  std::vector<double> ua;          // their multipliers (scaled)
  Eigen::MatrixXd HiNt(n, 0);      // H⁻¹ Nᵀ
  Eigen::LDLT<Eigen::MatrixXd> S;  // of N H⁻¹ Nᵀ
  auto refactor = [&] {
    const int k = static_cast<int>(act.size());
    Eigen::MatrixXd N(k, n);
    for (int a = 0; a < k; ++a) N.row(a) = row(act[a]).transpose();
    HiNt = Hinv * N.transpose();
    if (k > 0) S.compute(N * HiNt);
  };
  if (maxSteps <= 0) maxSteps = 10 * (m + n) + 10;
  auto finish = [&](bool ok, const char* why) {
    R.ok = ok;
    if (why) R.message = why;
    R.d = d;
    for (size_t a = 0; a < act.size(); ++a) R.u[act[a]] = ua[a] / norm[act[a]];
    R.active = act;
    return R;
  };
  while (true) {
    // The most violated inactive constraint.
    int p = -1;
    double worst = tolerance;
    for (int i = 0; i < m; ++i) {
      if (norm[i] == 0.0 || std::find(act.begin(), act.end(), i) != act.end()) continue;
      const double v = row(i).dot(d) - rhs(i);
      if (v > worst) worst = v, p = i;
    }
    if (p < 0) return finish(true, nullptr);
    const Eigen::VectorXd ap = row(p);
    double up = 0.0;
    // Partial steps until p is active (or the QP is found infeasible).
    while (true) {
      if (++R.steps > maxSteps) return finish(false, "step limit of the QP reached");
      const int k = static_cast<int>(act.size());
      const Eigen::VectorXd Hap = Hinv * ap;
      Eigen::VectorXd r(k);
      if (k > 0) r = S.solve(HiNt.transpose() * ap);
      const Eigen::VectorXd z = k > 0 ? Eigen::VectorXd(-(Hap - HiNt * r)) : Eigen::VectorXd(-Hap);
      // Dual step length: the first active multiplier to reach 0.
      double t1 = std::numeric_limits<double>::infinity();
      int drop = -1;
      for (int a = 0; a < k; ++a)
        if (r[a] > 0.0 && ua[a] / r[a] < t1) t1 = ua[a] / r[a], drop = a;
      const double rate = ap.dot(z);  // <= 0: the change of a_pᵀd per unit of u_p
      const bool dependent = -rate <= 1e-13 * ap.dot(Hap);
      const double violation = ap.dot(d) - rhs(p);
      const double t2 = dependent ? std::numeric_limits<double>::infinity() : violation / -rate;
      if (dependent && drop < 0) return finish(false, "the linearized constraints are infeasible");
      const double t = std::min(t1, t2);
      if (!dependent) d += t * z;
      for (int a = 0; a < k; ++a) ua[a] -= t * r[a];
      up += t;
      if (t2 <= t1) {
        act.push_back(p);
        ua.push_back(up);
        refactor();
        break;
      }
      act.erase(act.begin() + drop);
      ua.erase(ua.begin() + drop);
      refactor();
    }
  }
}

}  // namespace hexweb::deform
