#include "kernel/terms/congruent.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kernel/reference/rigid_fit.h"
#include "kernel/terms/quaternion.h"

namespace hexweb::terms {

namespace {

constexpr int kVars = 7;  // qw qx qy qz tx ty tz

Eigen::Matrix3d rotationOf(const double* q) {
  const double s = std::max(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1e-300);
  return quadraticRotation(q[0], q[1], q[2], q[3]) / s;
}

}  // namespace

reference::BoundaryCurve CongruentTerm::masterShape(const double* x) const {
  std::vector<Eigen::Vector3d> pts;
  for (int v : master_->vertices) pts.emplace_back(x[3 * v], x[3 * v + 1], x[3 * v + 2]);
  return reference::BoundaryCurve(std::move(pts), master_->closed);
}

CongruentTerm::CongruentTerm(solve::Problem& problem,
                             const std::vector<const lattice::Polyline*>& polylines,
                             const reference::BoundaryCurve* curve, double scale, std::string label)
    : given_(curve), scale_(scale), name_(std::move(label)) {
  if (!(scale > 0.0)) throw std::invalid_argument("congruent term: scale must be positive");
  // The one rule of congruence (reference::congruentEligible): shorter polylines take no part.
  std::vector<const lattice::Polyline*> moved;
  for (const lattice::Polyline* pl : polylines)
    if (reference::congruentEligible(pl->vertices.size())) moved.push_back(pl);
  if (moved.empty())
    throw std::invalid_argument("congruent property needs a polyline of at least " +
                                std::to_string(reference::kCongruentMinVertices) + " vertices");
  if (!curve && moved.size() < 2)
    throw std::invalid_argument("congruent \"each-other\" needs at least 2 polylines of at least " +
                                std::to_string(reference::kCongruentMinVertices) + " vertices");
  const Eigen::VectorXd& x0 = problem.x();
  if (!curve) {
    master_ = moved.front();  // the first eligible polyline
    moved.erase(moved.begin());
    // Throws std::invalid_argument when the master's points collapse at the start.
    own_ = std::make_unique<reference::BoundaryCurve>(masterShape(x0.data()));
    curve_ = own_.get();
  } else {
    curve_ = curve;
  }
  for (const lattice::Polyline* pl : moved) {
    std::vector<Eigen::Vector3d> pts;
    Eigen::Vector3d o = Eigen::Vector3d::Zero();
    for (int v : pl->vertices) {
      pts.push_back(x0.segment<3>(3 * v));
      o += pts.back();
    }
    o /= static_cast<double>(pts.size());
    const reference::RigidFit fit = reference::fitRigidToCurve(pts, *curve_);
    // p ↦ R p + t = R (p − o) + (R o + t).
    const Eigen::Quaterniond q(fit.R);
    const Eigen::Vector3d t = fit.R * o + fit.t;
    const int k = numMotions();
    first_.push_back(problem.addVariables({q.w(), q.x(), q.y(), q.z(), t.x(), t.y(), t.z()}));
    origin_.push_back(o);
    std::vector<int> cols(3 + kVars);
    for (int j = 0; j < kVars; ++j) cols[3 + j] = first_.back() + j;
    for (int v : pl->vertices) {
      for (int c = 0; c < 3; ++c) cols[c] = 3 * v + c;
      addBlock(3, cols);
      motionOfBlock_.push_back(k);
      ++numVertexBlocks_;
    }
  }
  for (int first : first_) addBlock(1, {first, first + 1, first + 2, first + 3});
  foot_.assign(numVertexBlocks_, Eigen::Vector3d::Zero());
  across_.assign(numVertexBlocks_, Eigen::Matrix3d::Identity());
  update(x0.data());
}

void CongruentTerm::update(const double* x) {
  if (master_) {
    // A master collapsing during the solve (coincident or non-finite points: BoundaryCurve
    // throws) keeps its last valid shape; the other terms of the job move it on.
    try {
      *own_ = masterShape(x);
    } catch (const std::invalid_argument&) {
      ++collapsedUpdates_;
    }
    curve_ = own_.get();
  }
  const double length = curve_->length();
  for (int b = 0; b < numVertexBlocks_; ++b) {
    const int* c = cols(b);
    const int f = first_[motionOfBlock_[b]];
    const Eigen::Vector3d v(x[c[0]], x[c[1]], x[c[2]]);
    const Eigen::Vector3d y =
        rotationOf(x + f) * (v - origin_[motionOfBlock_[b]]) + Eigen::Vector3d(x + f + 4);
    const reference::CurvePoint cp = curve_->closest(y);
    foot_[b] = cp.point;
    const Eigen::Vector3d T = cp.tangent;
    const bool pastEnd = !curve_->closed() &&
                         (cp.s <= 1e-12 * length || cp.s >= (1.0 - 1e-12) * length) &&
                         std::abs((y - cp.point).dot(T)) > 1e-12 * (y - cp.point).norm();
    across_[b] = Eigen::Matrix3d::Identity();
    if (!pastEnd && T.allFinite() && T.norm() > 0.5) across_[b] -= T * T.transpose();
  }
}

void CongruentTerm::evaluateBlock(int blk, const double* x, double* r, double* J) const {
  const int* c = cols(blk);
  if (blk >= numVertexBlocks_) {  // scale·(|q|² − 1)
    double qq = 0.0;
    for (int j = 0; j < 4; ++j) qq += x[c[j]] * x[c[j]];
    r[0] = scale_ * (qq - 1.0);
    if (J)
      for (int j = 0; j < 4; ++j) J[j] = 2.0 * scale_ * x[c[j]];
    return;
  }
  const int m = motionOfBlock_[blk];
  const Eigen::Vector3d d = Eigen::Vector3d(x[c[0]], x[c[1]], x[c[2]]) - origin_[m];
  const double q[4] = {x[c[3]], x[c[4]], x[c[5]], x[c[6]]};
  const Eigen::Vector3d t(x[c[7]], x[c[8]], x[c[9]]);
  const double s = std::max(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1e-300);
  const Eigen::Matrix3d R = quadraticRotation(q[0], q[1], q[2], q[3]) / s;
  const Eigen::Matrix3d& A = across_[blk];
  const Eigen::Vector3d res = A * (R * d + t - foot_[blk]);
  for (int i = 0; i < 3; ++i) r[i] = res[i];
  if (!J) return;
  constexpr int w = 3 + kVars;
  const Eigen::Matrix3d AR = A * R;
  const auto dP = quadraticRotationDerivatives(q[0], q[1], q[2], q[3]);
  std::array<Eigen::Vector3d, 4> dq;
  for (int k = 0; k < 4; ++k) dq[k] = A * ((dP[k] / s - R * (2.0 * q[k] / s)) * d);
  for (int i = 0; i < 3; ++i) {
    double* row = J + i * w;
    for (int k = 0; k < 3; ++k) row[k] = AR(i, k);
    for (int k = 0; k < 4; ++k) row[3 + k] = dq[k][i];
    for (int k = 0; k < 3; ++k) row[7 + k] = A(i, k);
  }
}

void CongruentTerm::project(double* x) const {
  for (int first : first_) {
    Eigen::Map<Eigen::Vector4d> q(x + first);
    const double len = q.norm();
    if (len > 0.0) q /= len;
  }
}

}  // namespace hexweb::terms
