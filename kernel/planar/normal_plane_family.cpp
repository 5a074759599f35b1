#include "kernel/planar/normal_plane_family.h"

#include <BSplCLib.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <algorithm>
#include <cmath>
#include <math_Matrix.hxx>
#include <sstream>
#include <stdexcept>

namespace hexweb::planar {
namespace {

Eigen::Vector3d toEigen(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
Eigen::Vector3d toEigen(const gp_Vec& p) { return {p.X(), p.Y(), p.Z()}; }

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

}  // namespace

NormalPlaneFamily::NormalPlaneFamily(const Handle(Geom_BSplineCurve) & curve) {
  if (curve.IsNull()) fail("curve is null");
  curve_ = Handle(Geom_BSplineCurve)::DownCast(curve->Copy());
  const int n = curve_->Degree();
  if (curve_->IsPeriodic()) fail("periodic curves are not supported");
  if (curve_->IsRational()) fail("rational curves are not supported (eq. 5 needs B-splines)");
  if (n < 1) fail("degree must be >= 1");
  flatKnots_.Resize(1, curve_->NbPoles() + n + 1, false);
  curve_->KnotSequence(flatKnots_);
  poles_.resize(curve_->NbPoles());
  for (int i = 0; i < curve_->NbPoles(); ++i) poles_[i] = toEigen(curve_->Pole(i + 1));
  validate();
}

NormalPlaneFamily NormalPlaneFamily::bezier(const std::vector<Eigen::Vector3d>& poles) {
  if (poles.size() < 2) fail("a Bezier curve needs at least 2 poles");
  const int n = static_cast<int>(poles.size()) - 1;
  return bspline(n, poles, {0.0, 1.0}, {n + 1, n + 1});
}

NormalPlaneFamily NormalPlaneFamily::bspline(int degree, const std::vector<Eigen::Vector3d>& poles,
                                             const std::vector<double>& knots,
                                             const std::vector<int>& multiplicities) {
  if (degree < 1) fail("degree must be >= 1");
  if (knots.size() < 2) fail("at least 2 knots are needed");
  if (knots.size() != multiplicities.size()) fail("knots and multiplicities differ in length");
  for (size_t i = 1; i < knots.size(); ++i)
    if (!(knots[i] > knots[i - 1])) fail("knots must be strictly increasing");
  int sum = 0;
  for (size_t i = 0; i < multiplicities.size(); ++i) {
    const bool end = i == 0 || i + 1 == multiplicities.size();
    if (end && multiplicities[i] != degree + 1)
      fail("end knot multiplicities must be degree+1 (clamped curve)");
    if (!end && (multiplicities[i] < 1 || multiplicities[i] > degree - 1))
      fail("interior knot multiplicities must lie in [1, degree-1]");
    sum += multiplicities[i];
  }
  if (static_cast<int>(poles.size()) != sum - degree - 1) {
    std::ostringstream s;
    s << "expected " << sum - degree - 1 << " poles for these knots and degree " << degree
      << ", got " << poles.size();
    fail(s.str());
  }
  TColgp_Array1OfPnt P(1, static_cast<int>(poles.size()));
  for (size_t i = 0; i < poles.size(); ++i)
    P(static_cast<int>(i) + 1) = gp_Pnt(poles[i].x(), poles[i].y(), poles[i].z());
  TColStd_Array1OfReal K(1, static_cast<int>(knots.size()));
  TColStd_Array1OfInteger M(1, static_cast<int>(knots.size()));
  for (size_t i = 0; i < knots.size(); ++i) {
    K(static_cast<int>(i) + 1) = knots[i];
    M(static_cast<int>(i) + 1) = multiplicities[i];
  }
  Handle(Geom_BSplineCurve) curve;
  try {
    curve = new Geom_BSplineCurve(P, K, M, degree);
  } catch (const Standard_Failure& e) {
    fail(std::string("OCCT rejected the curve: ") + e.GetMessageString());
  }
  return NormalPlaneFamily(curve);
}

void NormalPlaneFamily::validate() const {
  const int n = degree();
  const int nk = curve_->NbKnots();
  if (curve_->Multiplicity(1) != n + 1 || curve_->Multiplicity(nk) != n + 1)
    fail("end knot multiplicities must be degree+1 (clamped curve)");
  if (nk > 2 && n < 3) fail("B-splines with interior knots need degree >= 3 (paper Sec. 2)");
  for (int i = 2; i < nk; ++i)
    if (curve_->Multiplicity(i) > n - 1) fail("interior knot multiplicities must be <= degree-1");
  double scale = 0.0;
  for (int j = 0; j < numDifferences(); ++j) scale = std::max(scale, difference(j).norm());
  for (int j = 0; j < numDifferences(); ++j)
    if (difference(j).norm() <= 1e-12 * std::max(scale, 1e-300)) {
      std::ostringstream s;
      s << "coincident consecutive control points p" << j << " and p" << j + 1;
      fail(s.str());
    }
  // ċ must not vanish: dense sample per knot span, then golden-section refinement at the
  // smallest sample (|ċ| is smooth inside a span).
  double maxSpeed = 0.0, minSpeed = 1e300, tMin = first();
  const int perSpan = 64;
  for (int k = 1; k < nk; ++k) {
    const double a = curve_->Knot(k), b = curve_->Knot(k + 1);
    double bestT = a, best = 1e300;
    for (int s = 0; s <= perSpan; ++s) {
      const double t = a + (b - a) * s / perSpan;
      gp_Pnt p;
      gp_Vec d;
      curve_->D1(t, p, d);
      const double speed = d.Magnitude();
      maxSpeed = std::max(maxSpeed, speed);
      if (speed < best) best = speed, bestT = t;
    }
    double lo = std::max(a, bestT - (b - a) / perSpan), hi = std::min(b, bestT + (b - a) / perSpan);
    auto speedAt = [&](double t) {
      gp_Pnt p;
      gp_Vec d;
      curve_->D1(t, p, d);
      return d.Magnitude();
    };
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int it = 0; it < 60; ++it) {
      const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
      if (speedAt(m1) < speedAt(m2))
        hi = m2;
      else
        lo = m1;
    }
    const double t = 0.5 * (lo + hi);
    const double speed = std::min(best, speedAt(t));
    if (speed < minSpeed) minSpeed = speed, tMin = speed == best ? bestT : t;
  }
  if (minSpeed <= 1e-8 * maxSpeed) {
    std::ostringstream s;
    s << "the derivative vanishes at t = " << tMin << " (|c'| = " << minSpeed
      << "), so the normal plane is undefined there";
    fail(s.str());
  }
}

NormalPlaneFamily NormalPlaneFamily::withPoles(const std::vector<Eigen::Vector3d>& poles) const {
  if (static_cast<int>(poles.size()) != numPoles()) fail("wrong number of poles");
  Handle(Geom_BSplineCurve) c = Handle(Geom_BSplineCurve)::DownCast(curve_->Copy());
  for (int i = 0; i < numPoles(); ++i)
    c->SetPole(i + 1, gp_Pnt(poles[i].x(), poles[i].y(), poles[i].z()));
  return NormalPlaneFamily(c);
}

BasisAt NormalPlaneFamily::basis(double t) const {
  const int n = degree();
  math_Matrix M(1, 2, 1, n + 1);
  int firstIndex = 0;
  BSplCLib::EvalBsplineBasis(1, n + 1, flatKnots_, t, firstIndex, M);
  BasisAt b;
  b.t = t;
  b.first = firstIndex - 1;
  b.N.resize(n + 1);
  b.dN.resize(n + 1);
  for (int k = 0; k <= n; ++k) {
    b.N[k] = M(1, k + 1);
    b.dN[k] = M(2, k + 1);
  }
  return b;
}

CurvePoint NormalPlaneFamily::evaluate(const BasisAt& b, const double* poles) {
  CurvePoint p;
  for (int k = 0; k < b.N.size(); ++k) {
    const Eigen::Map<const Eigen::Vector3d> q(poles + 3 * (b.first + k));
    p.c += b.N[k] * q;
    p.dc += b.dN[k] * q;
  }
  return p;
}

CurvePoint NormalPlaneFamily::evaluate(double t) const {
  gp_Pnt p;
  gp_Vec d;
  curve_->D1(t, p, d);
  return {toEigen(p), toEigen(d)};
}

Eigen::Vector3d NormalPlaneFamily::secondDerivative(double t) const {
  gp_Pnt p;
  gp_Vec d1, d2;
  curve_->D2(t, p, d1, d2);
  return toEigen(d2);
}

lattice::Plane NormalPlaneFamily::plane(double t) const {
  const CurvePoint p = evaluate(t);
  lattice::Plane P;
  P.n = p.dc.normalized();
  P.d = P.n.dot(p.c);
  return P;
}

double NormalPlaneFamily::sigma(int j) const {
  const auto s = differenceSupport(j);
  return degree() / (s[1] - s[0]);
}

std::array<double, 2> NormalPlaneFamily::differenceSupport(int j) const {
  if (j < 0 || j >= numDifferences()) throw std::out_of_range("difference index out of range");
  const int n = degree();
  // Flat knots are 1-based: u_{j+1} is flatKnots_(j + 2).
  return {flatKnots_(j + 2), flatKnots_(j + n + 2)};
}

Eigen::VectorXd NormalPlaneFamily::differenceBasis(double t) const {
  const int n = degree();
  // B̃_j are the degree n-1 B-splines over the knot vector without its two end knots.
  TColStd_Array1OfReal inner(1, flatKnots_.Length() - 2);
  for (int i = 1; i <= inner.Length(); ++i) inner(i) = flatKnots_(i + 1);
  math_Matrix M(1, 1, 1, n);
  int firstIndex = 0;
  BSplCLib::EvalBsplineBasis(0, n, inner, t, firstIndex, M);
  Eigen::VectorXd B = Eigen::VectorXd::Zero(numDifferences());
  for (int k = 0; k < n; ++k) B[firstIndex - 1 + k] = M(1, k + 1);
  return B;
}

}  // namespace hexweb::planar
