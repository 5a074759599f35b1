#include "kernel/terms/circular.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "kernel/lattice/plane_fit.h"
#include "kernel/terms/quaternion.h"

namespace hexweb::terms {

namespace {

constexpr int kVars = 9;  // b0 b1 b2 b3 qw qx qy qz u

double pratt(const Eigen::Vector4d& b) { return b[1] * b[1] + b[2] * b[2] - 4.0 * b[0] * b[3]; }

}  // namespace

CircleFit fitCircle(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) throw std::invalid_argument("circle fit: needs at least 3 points");
  CircleFit f;
  const double n = static_cast<double>(points.size());
  // e3: normal (smallest eigenvalue), e1: principal direction, e2 = e3 × e1 (det +1).
  const lattice::PcaFit pca = lattice::fitPca(points);
  f.origin = pca.mean;
  f.frame.col(0) = pca.e1;
  f.frame.col(1) = pca.e2;
  f.frame.col(2) = pca.e3;

  std::vector<Eigen::Vector3d> xi;
  double rho = 0.0;
  for (const auto& p : points) {
    xi.push_back(f.frame.transpose() * (p - f.origin));
    f.u += xi.back().z();
    rho = std::max(rho, xi.back().head<2>().norm());
    f.extent = std::max(f.extent, (p - f.origin).norm());
  }
  f.u /= n;
  if (!(rho > 0.0)) return f;  // all points coincide: any circle through them

  // Pratt [Pra87, Che10]: minimize bᵀMb subject to bᵀBb = 1, M = Σ w wᵀ with
  // w = (ξ1² + ξ2², ξ1, ξ2, 1) in coordinates scaled by 1/ρ (conditioning). Stationary points
  // solve M b = η B b; the minimum is the eigenvector with bᵀBb > 0 and the smallest η ≥ 0.
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  for (const auto& p : xi) {
    const Eigen::Vector2d s = p.head<2>() / rho;
    const Eigen::Vector4d w(s.squaredNorm(), s.x(), s.y(), 1.0);
    M += w * w.transpose();
  }
  Eigen::Matrix4d B = Eigen::Matrix4d::Zero();
  B(0, 3) = B(3, 0) = -2.0;
  B(1, 1) = B(2, 2) = 1.0;
  Eigen::Matrix4d Binv = Eigen::Matrix4d::Zero();
  Binv(0, 3) = Binv(3, 0) = -0.5;
  Binv(1, 1) = Binv(2, 2) = 1.0;
  const Eigen::EigenSolver<Eigen::Matrix4d> eig(Binv * M);
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector4d bs(0.0, 1.0, 0.0, 0.0);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector4d v = eig.eigenvectors().col(k).real();
    const double s = v.dot(B * v);
    if (!(s > 1e-12 * v.squaredNorm())) continue;
    const double eta = v.dot(M * v) / s;
    if (eta < best) {
      best = eta;
      bs = v / std::sqrt(s);
    }
  }
  // Undo the scaling: f_b(ξ) = ρ · f_bs(ξ/ρ) keeps the Pratt invariant.
  f.b = Eigen::Vector4d(bs[0] / rho, bs[1], bs[2], bs[3] * rho);
  return f;
}

lattice::Circle toCircle(const CircleFit& f) {
  lattice::Circle c;
  const Eigen::Vector4d& b = f.b;
  const double P = std::max(pratt(b), 0.0);
  const double radius =
      b[0] != 0.0 ? std::sqrt(P) / (2.0 * std::abs(b[0])) : std::numeric_limits<double>::infinity();
  if (radius > 1e6 * std::max(f.extent, std::numeric_limits<double>::min())) {
    // b1ξ1 + b2ξ2 + b3 = 0: nearest point to the frame origin and direction (−b2, b1).
    const double nn = std::max(b[1] * b[1] + b[2] * b[2], 1e-300);
    const Eigen::Vector3d foot(-b[3] * b[1] / nn, -b[3] * b[2] / nn, f.u);
    c.center = f.origin + f.frame * foot;
    c.axis = (f.frame * Eigen::Vector3d(-b[2], b[1], 0.0)).normalized();
    c.radius = 0.0;
    return c;
  }
  const Eigen::Vector3d centre(-b[1] / (2.0 * b[0]), -b[2] / (2.0 * b[0]), f.u);
  c.center = f.origin + f.frame * centre;
  c.axis = f.frame.col(2);
  c.radius = radius;
  return c;
}

CircularTerm::CircularTerm(solve::Problem& problem,
                           const std::vector<const lattice::Polyline*>& polylines, double scale,
                           std::string label)
    : scale_(scale), name_(std::move(label)) {
  if (!(scale > 0.0)) throw std::invalid_argument("circular term: scale must be positive");
  const Eigen::VectorXd& x0 = problem.x();
  for (const lattice::Polyline* pl : polylines)
    if (pl->vertices.size() < 4)
      throw std::invalid_argument("circular property needs polylines of at least 4 vertices; L" +
                                  std::to_string(pl->family) + " polyline " +
                                  std::to_string(pl->index) + " has " +
                                  std::to_string(pl->vertices.size()));
  for (const lattice::Polyline* pl : polylines) {
    std::vector<Eigen::Vector3d> pts;
    for (int v : pl->vertices) pts.push_back(x0.segment<3>(3 * v));
    const CircleFit f = fitCircle(pts);
    const Eigen::Quaterniond q(f.frame);
    const int k = numCircles();
    const int first =
        problem.addVariables({f.b[0], f.b[1], f.b[2], f.b[3], q.w(), q.x(), q.y(), q.z(), f.u});
    first_.push_back(first);
    origin_.push_back(f.origin);
    extent_.push_back(f.extent);
    std::vector<int> cols(3 + kVars);
    for (int j = 0; j < kVars; ++j) cols[3 + j] = first + j;
    for (int v : pl->vertices) {
      for (int c = 0; c < 3; ++c) cols[c] = 3 * v + c;
      addBlock(2, cols);
      circleOfBlock_.push_back(k);
      ++numVertexBlocks_;
    }
  }
  // Normalization blocks after all vertex blocks, one per circle.
  for (int first : first_) {
    std::vector<int> cols;
    for (int j = 0; j < 8; ++j) cols.push_back(first + j);
    addBlock(2, cols);
  }
}

void CircularTerm::evaluateBlock(int blk, const double* x, double* r, double* J) const {
  const int* c = cols(blk);
  if (blk >= numVertexBlocks_) {  // scale·(b1² + b2² − 4b0b3 − 1), scale·(‖q‖² − 1)
    const double b0 = x[c[0]], b1 = x[c[1]], b2 = x[c[2]], b3 = x[c[3]];
    double qq = 0.0;
    for (int j = 4; j < 8; ++j) qq += x[c[j]] * x[c[j]];
    r[0] = scale_ * (b1 * b1 + b2 * b2 - 4.0 * b0 * b3 - 1.0);
    r[1] = scale_ * (qq - 1.0);
    if (J) {
      std::fill(J, J + 16, 0.0);
      J[0] = -4.0 * scale_ * b3, J[1] = 2.0 * scale_ * b1, J[2] = 2.0 * scale_ * b2;
      J[3] = -4.0 * scale_ * b0;
      for (int j = 4; j < 8; ++j) J[8 + j] = 2.0 * scale_ * x[c[j]];
    }
    return;
  }
  const Eigen::Vector3d& o = origin_[circleOfBlock_[blk]];
  const Eigen::Vector3d d = Eigen::Vector3d(x[c[0]], x[c[1]], x[c[2]]) - o;
  const double b0 = x[c[3]], b1 = x[c[4]], b2 = x[c[5]], b3 = x[c[6]];
  const double qw = x[c[7]], qx = x[c[8]], qy = x[c[9]], qz = x[c[10]], u = x[c[11]];
  // R(q) = P(q)/‖q‖²: an exact rotation for any q ≠ 0, ‖q‖ is fixed by the normalization block.
  const double s = std::max(qw * qw + qx * qx + qy * qy + qz * qz, 1e-300);
  const Eigen::Matrix3d R = quadraticRotation(qw, qx, qy, qz) / s;
  const Eigen::Vector3d xi = R.transpose() * d;
  const double g1 = 2.0 * b0 * xi[0] + b1, g2 = 2.0 * b0 * xi[1] + b2;
  r[0] = b0 * (xi[0] * xi[0] + xi[1] * xi[1]) + b1 * xi[0] + b2 * xi[1] + b3;
  r[1] = xi[2] - u;
  if (!J) return;
  constexpr int m = 3 + kVars;
  std::fill(J, J + 2 * m, 0.0);
  const Eigen::Vector3d dp0 = g1 * R.col(0) + g2 * R.col(1);
  for (int k = 0; k < 3; ++k) {
    J[k] = dp0[k];
    J[m + k] = R(k, 2);
  }
  J[3] = xi[0] * xi[0] + xi[1] * xi[1], J[4] = xi[0], J[5] = xi[1], J[6] = 1.0;
  const auto dP = quadraticRotationDerivatives(qw, qx, qy, qz);
  const double q[4] = {qw, qx, qy, qz};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Matrix3d dR = dP[k] / s - R * (2.0 * q[k] / s);
    const Eigen::Vector3d dxi = dR.transpose() * d;
    J[7 + k] = g1 * dxi[0] + g2 * dxi[1];
    J[m + 7 + k] = dxi[2];
  }
  J[m + 11] = -1.0;
}

void CircularTerm::project(double* x) const {
  for (int first : first_) {
    Eigen::Map<Eigen::Vector4d> q(x + first + 4);
    const double len = q.norm();
    if (len > 0.0) q /= len;
    Eigen::Map<Eigen::Vector4d> b(x + first);
    const double P = pratt(b);
    if (P > 0.0) b /= std::sqrt(P);
  }
}

CircleFit CircularTerm::fit(int k, const double* x) const {
  const int f = first_[k];
  CircleFit c;
  c.origin = origin_[k];
  c.extent = extent_[k];
  c.b = Eigen::Vector4d(x[f], x[f + 1], x[f + 2], x[f + 3]);
  Eigen::Quaterniond q(x[f + 4], x[f + 5], x[f + 6], x[f + 7]);
  q.normalize();
  c.frame = q.toRotationMatrix();
  c.u = x[f + 8];
  return c;
}

lattice::Circle CircularTerm::circle(int k, const double* x) const { return toCircle(fit(k, x)); }

}  // namespace hexweb::terms
