// The continuous planar web surface x(u,v) = P1(u) ∩ P2(v) ∩ P3(c−u−v) of three normal-plane
// families (paper eq. 3, Prop. 2), its derivatives in u, v and in every control point, and
// the Prop. 3 denominator det(ċ1(u), ċ2(v), ċ3(c−u−v)) with a sampled sign check.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "kernel/planar/normal_plane_family.h"

namespace hexweb::planar {

// Parameter domain of a web: u in [u0,u1], v in [v0,v1] and w = c−u−v in [w0,w1] (a convex
// polygon of the (u,v) plane).
struct ParameterDomain {
  double c = 0.0;
  std::array<double, 2> u{0.0, 1.0};
  std::array<double, 2> v{0.0, 1.0};
  std::array<double, 2> w{0.0, 1.0};
  // Relative tolerance for membership tests, times the size of the ranges.
  bool contains(double uu, double vv, double relTol = 1e-12) const;
  // Mean of an n×n sample of the polygon (a point inside it).
  std::array<double, 2> centre() const;
};

// x, its first derivatives and the 3×3 system whose rows are the plane normals ċ_r.
struct SurfacePoint {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Vector3d xu = Eigen::Vector3d::Zero();
  Eigen::Vector3d xv = Eigen::Vector3d::Zero();
  double det = 0.0;  // Prop. 3 denominator
};

// The intersection of the three normal planes through curve points (c_r, ċ_r).
struct PlaneIntersection {
  Eigen::Matrix3d A;  // rows ċ_r^T
  Eigen::Vector3d x;
  double det = 0.0;
  // |det| > 1e-14 |ċ1||ċ2||ċ3| (not a point at infinity).
  bool finite = false;
};
PlaneIntersection intersectNormalPlanes(const std::array<CurvePoint, 3>& p);

// Adds a^T ∂x/∂(poles) to `grad` (layout of PlanarWebSurface::poleVector) for the point
// x = intersectNormalPlanes(p) where p[r] was evaluated from `basis[r]`: with y = A^{-T} a,
// ∂/∂p_i^r contributes y_r (N_i'(t)(c_r − x) + N_i(t) ċ_r).
void addPoleGradient(const std::array<const BasisAt*, 3>& basis, const std::array<CurvePoint, 3>& p,
                     const PlaneIntersection& X, const Eigen::Vector3d& a,
                     const std::array<int, 3>& offsets, double* grad);

class PlanarWebSurface {
 public:
  PlanarWebSurface(std::array<NormalPlaneFamily, 3> curves, double c);

  const NormalPlaneFamily& curve(int r) const { return curves_[r]; }  // r = 0, 1, 2
  const std::array<NormalPlaneFamily, 3>& curves() const { return curves_; }
  double c() const { return c_; }
  // The largest domain: the curves' parameter ranges.
  ParameterDomain fullDomain() const;
  // u, v ranges clipped to the curves' ranges, w = C3's range; throws std::invalid_argument
  // if a range is empty or outside its curve or the plane u+v+w = c misses the box.
  ParameterDomain domain(std::array<double, 2> u, std::array<double, 2> v) const;

  // Prop. 3 denominator at (u, v).
  double denominator(double u, double v) const;
  // x(u,v) (eq. 3); throws std::domain_error at a point at infinity.
  Eigen::Vector3d point(double u, double v) const;
  SurfacePoint evaluate(double u, double v) const;
  // 3 by numVariables(): ∂x/∂(pole coordinates) at (u, v).
  Eigen::MatrixXd poleJacobian(double u, double v) const;

  // Variables: all poles of c1, then c2, then c3, x y z each.
  int numVariables() const { return 3 * (offsets_[2] + curves_[2].numPoles()); }
  const std::array<int, 3>& poleOffsets() const { return offsets_; }  // in poles
  Eigen::VectorXd poleVector() const;
  PlanarWebSurface withPoleVector(const Eigen::VectorXd& x) const;

 private:
  std::array<NormalPlaneFamily, 3> curves_;
  double c_;
  std::array<int, 3> offsets_;
};

// Prop. 3 check: the denominator on an n×n grid over the domain's (u,v) box, kept where the
// point lies in the domain.
struct DenominatorSample {
  int samples = 0;
  double min = 0.0;
  double max = 0.0;
  bool signChange = false;  // min < 0 < max, or a zero was hit
  std::array<double, 2> argMinAbs{0.0, 0.0};
  double minAbs = 0.0;
};
DenominatorSample sampleDenominator(const PlanarWebSurface& web, const ParameterDomain& domain,
                                    int n);

}  // namespace hexweb::planar
