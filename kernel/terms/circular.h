// f_circular, paper Sec. 3.3: every vertex v of polyline L lies on the circle
// f_b(e1ᵀv, e2ᵀv) = b0(ξ1² + ξ2²) + b1ξ1 + b2ξ2 + b3 = 0 in the plane e3ᵀv = u, with Pratt's
// normalization b1² + b2² − 4b0b3 = 1 (eq. 11, [Pra87]) so that straight lines (b0 = 0) are
// ordinary circles and |f_b| approximates the distance to the circle. The frame (e1, e2, e3)
// is the rotation matrix of a unit quaternion q.
// Auxiliary variables per polyline (9): b0 b1 b2 b3, q = (w, x, y, z), u. The frame is attached
// to a fixed point o_L (the polyline's centroid at construction) instead of the origin of R³:
// the same functional, better conditioned for webs far from the origin.
// Blocks: one per (vertex, polyline), 2 residuals f_b and e3ᵀ(v − o) − u, columns v (3), b (4),
// q (4), u (1); then one per polyline, 2 residuals scale·(b1² + b2² − 4b0b3 − 1) and
// scale·(‖q‖² − 1), columns b (4) and q (4), scaled by the edge length like planar's.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "kernel/lattice/lattice.h"
#include "kernel/lattice/web.h"
#include "kernel/solve/problem.h"

namespace hexweb::terms {

// Algebraic circle fit of points in space: PCA plane, projection, Pratt fit in the plane
// (minimize Σ f_b² subject to b1² + b2² − 4b0b3 = 1, a 4×4 generalized eigenproblem [Che10]).
struct CircleFit {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();         // centroid of the points
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();      // columns e1, e2, e3 (e3 = normal)
  Eigen::Vector4d b = Eigen::Vector4d(0.0, 1.0, 0.0, 0.0);  // Pratt-normalized
  double u = 0.0;                                           // mean e3ᵀ(p − origin)
  double extent = 0.0;                                      // max |p − origin|
};
// Needs at least 3 points; throws std::invalid_argument otherwise.
CircleFit fitCircle(const std::vector<Eigen::Vector3d>& points);
// The circle of a fit: centre, axis e3 and radius; a straight line (radius above 10⁶ extents,
// b0 = 0 included) gives radius 0, centre the line's point nearest the origin and axis the
// line's direction.
lattice::Circle toCircle(const CircleFit& fit);

class CircularTerm : public solve::Term {
 public:
  // Adds the auxiliary variables to `problem`, initialized by fitCircle of each polyline at the
  // problem's current positions. `scale` > 0 is a typical edge length. Throws
  // std::invalid_argument when a polyline has fewer than 4 vertices.
  CircularTerm(solve::Problem& problem, const std::vector<const lattice::Polyline*>& polylines,
               double scale, std::string label);
  std::string name() const override { return name_; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override;
  // Renormalizes q and rescales b to the Pratt constraint (same circle).
  void project(double* x) const override;
  // The (vertex, polyline) pairs; normalization blocks are not summands of w.
  int summands() const override { return numVertexBlocks_; }
  int numCircles() const { return static_cast<int>(first_.size()); }
  // First auxiliary variable of circle k (b0 b1 b2 b3 qw qx qy qz u follow).
  int firstVariable(int k) const { return first_[k]; }
  // Circle of polyline k at x (see toCircle for straight lines).
  lattice::Circle circle(int k, const double* x) const;
  // The fit of polyline k at x: frame from q, b and u as they are.
  CircleFit fit(int k, const double* x) const;

 private:
  std::vector<int> first_;
  std::vector<Eigen::Vector3d> origin_;
  std::vector<double> extent_;
  std::vector<int> circleOfBlock_;
  int numVertexBlocks_ = 0;
  double scale_ = 1.0;
  std::string name_;
};

}  // namespace hexweb::terms
