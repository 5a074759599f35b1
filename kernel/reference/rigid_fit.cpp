#include "kernel/reference/rigid_fit.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hexweb::reference {

void kabsch(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
            Eigen::Matrix3d& R, Eigen::Vector3d& t) {
  if (a.empty() || a.size() != b.size())
    throw std::invalid_argument("kabsch: needs as many points a as b, at least 1");
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < a.size(); ++k) ca += a[k], cb += b[k];
  ca /= static_cast<double>(a.size());
  cb /= static_cast<double>(b.size());
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < a.size(); ++k) H += (a[k] - ca) * (b[k] - cb).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if ((V * U.transpose()).determinant() < 0.0) S(2, 2) = -1.0;
  R = V * S * U.transpose();
  t = cb - R * ca;
}

namespace {

struct Scored {
  double rms;
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
};

double rmsToCurve(const std::vector<Eigen::Vector3d>& p, const BoundaryCurve& c,
                  const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double* maxDist = nullptr) {
  double sum = 0.0, worst = 0.0;
  for (const auto& q : p) {
    const double d = (R * q + t - c.closest(R * q + t).point).norm();
    sum += d * d;
    worst = std::max(worst, d);
  }
  if (maxDist) *maxDist = worst;
  return std::sqrt(sum / static_cast<double>(p.size()));
}

// Gauss-Newton on Σ |A_i (R p_i + t − f_i)|² with the closest points f_i and A_i = I − T_i T_iᵀ
// (the distance to the tangent line; I past an end of an open curve) recomputed every step: the
// motion updated by a small rotation ω about the centroid c of the moved points and a
// translation δ. Converges where point-to-point ICP crawls (a polyline sliding along C).
void refineTangentLines(const std::vector<Eigen::Vector3d>& p, const BoundaryCurve& curve,
                        Eigen::Matrix3d& R, Eigen::Vector3d& t, int maxIterations) {
  const double length = curve.length();
  double rms = rmsToCurve(p, curve, R, t);
  for (int it = 0; it < maxIterations && rms > 0.0; ++it) {
    std::vector<Eigen::Vector3d> y(p.size());
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < p.size(); ++i) c += (y[i] = R * p[i] + t);
    c /= static_cast<double>(p.size());
    Eigen::Matrix<double, 6, 6> N = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t i = 0; i < p.size(); ++i) {
      const CurvePoint cp = curve.closest(y[i]);
      Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
      const bool end =
          !curve.closed() && (cp.s <= 1e-12 * length || cp.s >= (1.0 - 1e-12) * length);
      if (!end && cp.tangent.allFinite()) A -= cp.tangent * cp.tangent.transpose();
      Eigen::Matrix<double, 3, 6> J;
      const Eigen::Vector3d d = y[i] - c;
      Eigen::Matrix3d cross;
      cross << 0, -d.z(), d.y(), d.z(), 0, -d.x(), -d.y(), d.x(), 0;
      J.leftCols<3>() = -A * cross;  // ω × d = −[d]× ω
      J.rightCols<3>() = A;
      const Eigen::Vector3d e = A * (y[i] - cp.point);
      N += J.transpose() * J;
      g += J.transpose() * e;
    }
    N.diagonal().array() += 1e-12 * N.trace() + 1e-300;
    const Eigen::Matrix<double, 6, 1> step = -N.ldlt().solve(g);
    if (!step.allFinite()) return;
    const Eigen::Vector3d w = step.head<3>();
    const Eigen::Matrix3d Q = w.norm() > 0.0
                                  ? Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix()
                                  : Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d R2 = Q * R;
    const Eigen::Vector3d t2 = Q * (t - c) + c + step.tail<3>();
    const double rms2 = rmsToCurve(p, curve, R2, t2);
    if (!(rms2 < rms)) return;
    const bool small = rms - rms2 <= 1e-12 * rms;
    R = R2, t = t2, rms = rms2;
    if (small) return;
  }
}

}  // namespace

RigidFit fitRigidToCurve(const std::vector<Eigen::Vector3d>& points, const BoundaryCurve& curve,
                         int maxIcpIterations) {
  if (points.empty()) throw std::invalid_argument("fitRigidToCurve: no points");
  const int n = static_cast<int>(points.size());
  std::vector<double> station(n, 0.0);
  for (int k = 1; k < n; ++k) station[k] = station[k - 1] + (points[k] - points[k - 1]).norm();
  const double ell = station.back(), Lambda = curve.length();
  const double step = std::max(std::min(ell, Lambda) / 16.0, 1e-12 * std::max(Lambda, 1.0));
  const double range = curve.closed() ? Lambda : std::max(Lambda - ell, 0.0);
  const int starts = std::min(
      4000, std::max(1, static_cast<int>(std::ceil(range / step)) + (curve.closed() ? 0 : 1)));
  std::vector<Scored> scored;
  std::vector<Eigen::Vector3d> target(n);
  for (int dir = 0; dir < 2; ++dir)
    for (int k = 0; k < starts; ++k) {
      const double s0 =
          curve.closed() ? range * k / starts : (starts > 1 ? range * k / (starts - 1) : 0.0);
      for (int i = 0; i < n; ++i)
        target[i] = curve.at(s0 + (dir == 0 ? station[i] : ell - station[i])).point;
      Scored s;
      kabsch(points, target, s.R, s.t);
      double e = 0.0;
      for (int i = 0; i < n; ++i) e += (s.R * points[i] + s.t - target[i]).squaredNorm();
      s.rms = std::sqrt(e / n);
      scored.push_back(s);
    }
  // Refine the best few correspondences by ICP.
  const size_t keep = std::min<size_t>(4, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + static_cast<long>(keep), scored.end(),
                    [](const Scored& a, const Scored& b) { return a.rms < b.rms; });
  RigidFit best;
  best.rms = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector3d> foot(n);
  for (size_t c = 0; c < keep; ++c) {
    Eigen::Matrix3d R = scored[c].R;
    Eigen::Vector3d t = scored[c].t;
    double rms = rmsToCurve(points, curve, R, t);
    int it = 0;
    for (; it < maxIcpIterations; ++it) {
      for (int i = 0; i < n; ++i) foot[i] = curve.closest(R * points[i] + t).point;
      Eigen::Matrix3d R2;
      Eigen::Vector3d t2;
      kabsch(points, foot, R2, t2);
      const double rms2 = rmsToCurve(points, curve, R2, t2);
      if (!(rms2 < rms)) break;
      const bool small = rms - rms2 <= 1e-10 * rms + 1e-300;
      R = R2, t = t2, rms = rms2;
      if (small) break;
    }
    refineTangentLines(points, curve, R, t, maxIcpIterations);
    rms = rmsToCurve(points, curve, R, t);
    if (rms < best.rms) {
      best.R = R, best.t = t, best.rms = rms, best.icpIterations = it;
    }
  }
  rmsToCurve(points, curve, best.R, best.t, &best.maxDeviation);
  return best;
}

}  // namespace hexweb::reference
