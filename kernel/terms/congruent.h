// Congruence to a master curve C (paper Sec. 3.3, the remark after Example 7): each polyline L
// is to be congruent to part of C, dist(R_L v + t_L, C) ≈ 0 for every vertex v of L, with a
// rigid motion (R_L, t_L) per polyline as auxiliary variables. The rotation is that of a unit
// quaternion q (R(q) = P(q)/|q|², exact for any q ≠ 0, as in CircularTerm) about a fixed point
// o_L (the polyline's centroid at construction, for conditioning): v ↦ R(q)(v − o_L) + t.
//
// ICP-style like the proximity term: update() takes for every vertex the closest point f of C
// to its moved position y and the unit tangent T of C there, and holds them until the next
// update. The residual is the part of y − f across C, (I − T Tᵀ)(y − f): its square is the
// squared distance to the tangent line (2 conditions per vertex, the paper's 2n), so the
// polyline may slide along C. Where f is an end of an open C and y lies past it, the whole
// y − f counts (the polyline may not slide off the curve).
//
// "Each other" (no C given): C is the first (eligible) polyline's current shape, rebuilt in every
// update(); that master polyline has no blocks of its own (it is congruent to itself), and within
// one iteration its positions are constants of the others' residuals (ICP: the others follow
// it; it moves by the other terms of the job).
//
// Auxiliary variables per (non-master) polyline (7): qw qx qy qz tx ty tz, started by
// reference::fitRigidToCurve. Blocks: one per (vertex, polyline), 3 residuals, columns v (3),
// q (4), t (3); then one per polyline, scale·(|q|² − 1), columns q (4).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "kernel/lattice/lattice.h"
#include "kernel/reference/rigid_fit.h"
#include "kernel/reference/surface.h"
#include "kernel/solve/problem.h"

namespace hexweb::terms {

class CongruentTerm : public solve::Term {
 public:
  // `curve`: the master curve (not owned; it must outlive the term), or nullptr for "each
  // other": the first polyline of at least reference::kCongruentMinVertices (3) vertices is the
  // master). Polylines of fewer vertices take no part (reference::congruentEligible). `scale` >
  // 0: a typical edge length. Throws std::invalid_argument when no polyline (with a curve) or
  // fewer than 2 ("each other") are eligible, or the master's start shape is degenerate
  // (coincident points). A master that collapses later keeps its last valid shape.
  CongruentTerm(solve::Problem& problem, const std::vector<const lattice::Polyline*>& polylines,
                const reference::BoundaryCurve* curve, double scale, std::string label);
  std::string name() const override { return name_; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override;
  void update(const double* x) override;
  // Renormalizes q (same rotation).
  void project(double* x) const override;
  int summands() const override { return numVertexBlocks_; }
  // The polylines with a motion (all, or all but the master).
  int numMotions() const { return static_cast<int>(first_.size()); }
  int firstVariable(int k) const { return first_[k]; }
  // The master curve the residuals use now (the given one, or the master polyline's shape at
  // the last update).
  const reference::BoundaryCurve& curve() const { return *curve_; }
  // "Each other": how many update()s found the master collapsed and kept its last valid shape.
  int collapsedUpdates() const { return collapsedUpdates_; }

 private:
  reference::BoundaryCurve masterShape(const double* x) const;
  const reference::BoundaryCurve* given_ = nullptr;
  std::unique_ptr<reference::BoundaryCurve> own_;  // "each other": the master's shape
  const reference::BoundaryCurve* curve_ = nullptr;
  const lattice::Polyline* master_ = nullptr;
  std::vector<int> first_;               // per motion: qw qx qy qz tx ty tz
  std::vector<Eigen::Vector3d> origin_;  // per motion
  std::vector<int> motionOfBlock_;       // per vertex block
  std::vector<Eigen::Vector3d> foot_;    // per vertex block
  std::vector<Eigen::Matrix3d> across_;  // per vertex block: I − T Tᵀ, or I past an end
  int numVertexBlocks_ = 0;
  int collapsedUpdates_ = 0;
  double scale_ = 1.0;
  std::string name_;
};

}  // namespace hexweb::terms
