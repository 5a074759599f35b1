// The family of normal planes P(t) = {x : ċ(t)·(x − c(t)) = 0} of one OCCT B-spline curve
// (paper Prop. 2), with what Prop. 3 / Cor. 4 need of the curve: the basis functions, the
// control-point differences Δp_j with their σ_j (eq. 5, 6) and the support of each B̃_j.
#pragma once

#include <Eigen/Core>
#include <Geom_BSplineCurve.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <array>
#include <vector>

#include "kernel/lattice/web.h"

namespace hexweb::planar {

// The degree-n basis functions that are non-zero at t and their first derivatives.
struct BasisAt {
  double t = 0.0;
  int first = 0;       // 0-based index of the first pole they belong to
  Eigen::VectorXd N;   // n+1 values
  Eigen::VectorXd dN;  // n+1 first derivatives
};

// c(t) and ċ(t).
struct CurvePoint {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Vector3d dc = Eigen::Vector3d::Zero();
};

class NormalPlaneFamily {
 public:
  // Copies `curve`. Throws std::invalid_argument unless the curve is a clamped, non-periodic,
  // non-rational B-spline of degree >= 1 (>= 3 when it has interior knots, as in the paper),
  // interior knot multiplicity <= n-1 (so that the normal planes move continuously), no two
  // consecutive poles coincide and ċ vanishes nowhere on the parameter range.
  explicit NormalPlaneFamily(const Handle(Geom_BSplineCurve) & curve);
  // Bézier curve of degree poles.size()-1 on [0, 1].
  static NormalPlaneFamily bezier(const std::vector<Eigen::Vector3d>& poles);
  // B-spline from poles, distinct knots and their multiplicities.
  static NormalPlaneFamily bspline(int degree, const std::vector<Eigen::Vector3d>& poles,
                                   const std::vector<double>& knots,
                                   const std::vector<int>& multiplicities);

  const Handle(Geom_BSplineCurve) & curve() const { return curve_; }
  int degree() const { return curve_->Degree(); }
  int numPoles() const { return static_cast<int>(poles_.size()); }
  double first() const { return curve_->FirstParameter(); }
  double last() const { return curve_->LastParameter(); }
  // 0-based copy of the poles.
  const std::vector<Eigen::Vector3d>& poles() const { return poles_; }
  // Same knots and degree, other poles (validated like the constructor).
  NormalPlaneFamily withPoles(const std::vector<Eigen::Vector3d>& poles) const;

  // Basis functions at t (BSplCLib::EvalBsplineBasis); they do not depend on the poles.
  BasisAt basis(double t) const;
  // c(t), ċ(t) from a basis and `poles` (numPoles() points, x y z each), so that callers can
  // evaluate other pole positions without building a curve.
  static CurvePoint evaluate(const BasisAt& b, const double* poles);
  // c(t), ċ(t) by OCCT (D1) and c̈(t) (D2).
  CurvePoint evaluate(double t) const;
  Eigen::Vector3d secondDerivative(double t) const;
  // The normal plane P(t) with unit normal.
  lattice::Plane plane(double t) const;

  // Eq. 5: ċ = Σ_j B̃_j σ_j Δp_j, j = 0 .. numPoles()-2.
  int numDifferences() const { return numPoles() - 1; }
  Eigen::Vector3d difference(int j) const { return poles_[j + 1] - poles_[j]; }
  // σ_j = n / (u_{j+n+1} − u_{j+1}) over the flat knot vector (paper Sec. 2).
  double sigma(int j) const;
  // Support [u_{j+1}, u_{j+n+1}] of the degree n-1 basis function B̃_j.
  std::array<double, 2> differenceSupport(int j) const;
  // Values of all B̃_j at t (numDifferences() entries; they sum to 1, eq. 6).
  Eigen::VectorXd differenceBasis(double t) const;

 private:
  void validate() const;
  Handle(Geom_BSplineCurve) curve_;
  TColStd_Array1OfReal flatKnots_;
  std::vector<Eigen::Vector3d> poles_;
};

}  // namespace hexweb::planar
