// The best rigid motion of a point sequence onto part of a curve (paper Sec. 3.3, the remark
// after Example 7: a polyline congruent to part of a master curve C), from scratch: no start
// motion is needed. Used to start the congruence term's motions and, independently of the
// optimizer's variables, for the quality report's per-polyline deviation from C.
//
// Method: the points' arc-length stations (cumulative chord lengths) are laid onto C at every
// start station s0 (steps of 1/16 of the shorter length; both directions; a closed C wraps
// around), each such correspondence is fitted by Kabsch (proper rotations only, no mirroring),
// and the best few are refined by point-to-point ICP (closest points on C, Kabsch, until the
// RMS stops decreasing), then by Gauss-Newton on the distances to C's tangent lines at the
// closest points (which converges where point-to-point ICP crawls along C). The result is the
// least-squares fit, Σ dist(R p + t, C)² minimal; its max distance is reported.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "kernel/reference/surface.h"

namespace hexweb::reference {

// The one vertex-count rule of congruence: a polyline takes part (is optimized, measured and
// counted by the DOF count) with at least 3 vertices, and "each other" takes the first such
// polyline (in the family's order) as its master: CongruentTerm, analysis::measureQuality and
// analysis::countDof all apply this.
inline constexpr size_t kCongruentMinVertices = 3;
inline bool congruentEligible(size_t numVertices) { return numVertices >= kCongruentMinVertices; }
struct RigidFit {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // points p map to R p + t
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double rms = 0.0;           // RMS distance of the moved points to the curve
  double maxDeviation = 0.0;  // max distance of the moved points to the curve
  int icpIterations = 0;
};

// Least-squares rotation and translation with R a + t ≈ b (Kabsch, det R = +1). Needs as many
// a as b, at least 1.
void kabsch(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
            Eigen::Matrix3d& R, Eigen::Vector3d& t);

// The best rigid motion of `points` (at least 1) onto `curve` as described above.
RigidFit fitRigidToCurve(const std::vector<Eigen::Vector3d>& points, const BoundaryCurve& curve,
                         int maxIcpIterations = 100);

}  // namespace hexweb::reference
