#include "kernel/planar/planar_web_surface.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hexweb::planar {

bool ParameterDomain::contains(double uu, double vv, double relTol) const {
  const double tu = relTol * (u[1] - u[0]), tv = relTol * (v[1] - v[0]),
               tw = relTol * (w[1] - w[0]);
  const double ww = c - uu - vv;
  return uu >= u[0] - tu && uu <= u[1] + tu && vv >= v[0] - tv && vv <= v[1] + tv &&
         ww >= w[0] - tw && ww <= w[1] + tw;
}

std::array<double, 2> ParameterDomain::centre() const {
  const int n = 33;
  double su = 0, sv = 0;
  int count = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double uu = u[0] + (u[1] - u[0]) * i / (n - 1);
      const double vv = v[0] + (v[1] - v[0]) * j / (n - 1);
      if (contains(uu, vv)) su += uu, sv += vv, ++count;
    }
  if (count == 0) return {0.5 * (u[0] + u[1]), 0.5 * (v[0] + v[1])};
  return {su / count, sv / count};
}

PlaneIntersection intersectNormalPlanes(const std::array<CurvePoint, 3>& p) {
  PlaneIntersection X;
  Eigen::Vector3d b;
  for (int r = 0; r < 3; ++r) {
    X.A.row(r) = p[r].dc.transpose();
    b[r] = p[r].dc.dot(p[r].c);
  }
  X.det = X.A.determinant();
  const double scale = p[0].dc.norm() * p[1].dc.norm() * p[2].dc.norm();
  X.finite = std::abs(X.det) > 1e-14 * scale;
  X.x = X.finite ? Eigen::Vector3d(X.A.inverse() * b)
                 : Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  return X;
}

void addPoleGradient(const std::array<const BasisAt*, 3>& basis, const std::array<CurvePoint, 3>& p,
                     const PlaneIntersection& X, const Eigen::Vector3d& a,
                     const std::array<int, 3>& offsets, double* grad) {
  // A x = b, row r: ċ_r·x = ċ_r·c_r. Varying pole i of curve r changes only row r:
  // A δx = e_r (δċ_r·(c_r − x) + ċ_r·δc_r), δċ_r = N_i' δp, δc_r = N_i δp.
  const Eigen::Vector3d y = X.A.transpose().partialPivLu().solve(a);
  for (int r = 0; r < 3; ++r) {
    const BasisAt& B = *basis[r];
    const Eigen::Vector3d cx = p[r].c - X.x;
    for (int k = 0; k < B.N.size(); ++k) {
      const Eigen::Vector3d g = y[r] * (B.dN[k] * cx + B.N[k] * p[r].dc);
      double* out = grad + 3 * (offsets[r] + B.first + k);
      out[0] += g.x();
      out[1] += g.y();
      out[2] += g.z();
    }
  }
}

PlanarWebSurface::PlanarWebSurface(std::array<NormalPlaneFamily, 3> curves, double c)
    : curves_(std::move(curves)), c_(c) {
  if (!std::isfinite(c)) throw std::invalid_argument("c must be finite");
  offsets_ = {0, curves_[0].numPoles(), curves_[0].numPoles() + curves_[1].numPoles()};
}

ParameterDomain PlanarWebSurface::fullDomain() const {
  return domain({curves_[0].first(), curves_[0].last()}, {curves_[1].first(), curves_[1].last()});
}

ParameterDomain PlanarWebSurface::domain(std::array<double, 2> u, std::array<double, 2> v) const {
  auto check = [](const char* name, std::array<double, 2> r, const NormalPlaneFamily& C) {
    const double tol = 1e-12 * (C.last() - C.first());
    if (!(r[0] < r[1])) {
      std::ostringstream s;
      s << "domain " << name << " range [" << r[0] << ", " << r[1] << "] is empty";
      throw std::invalid_argument(s.str());
    }
    if (r[0] < C.first() - tol || r[1] > C.last() + tol) {
      std::ostringstream s;
      s << "domain " << name << " range [" << r[0] << ", " << r[1]
        << "] leaves the curve's parameter range [" << C.first() << ", " << C.last() << "]";
      throw std::invalid_argument(s.str());
    }
    return std::array<double, 2>{std::max(r[0], C.first()), std::min(r[1], C.last())};
  };
  ParameterDomain D;
  D.c = c_;
  D.u = check("u", u, curves_[0]);
  D.v = check("v", v, curves_[1]);
  D.w = {curves_[2].first(), curves_[2].last()};
  // The polygon is non-empty iff the plane u+v+w = c meets the box (positive area: strict).
  if (!(D.u[0] + D.v[0] + D.w[0] < c_ && c_ < D.u[1] + D.v[1] + D.w[1])) {
    std::ostringstream s;
    s << "the plane u+v+w = c (c = " << c_ << ") misses the box u in [" << D.u[0] << ", " << D.u[1]
      << "], v in [" << D.v[0] << ", " << D.v[1] << "], w in [" << D.w[0] << ", " << D.w[1]
      << "]: the domain is empty";
    throw std::invalid_argument(s.str());
  }
  return D;
}

double PlanarWebSurface::denominator(double u, double v) const {
  Eigen::Matrix3d A;
  A.row(0) = curves_[0].evaluate(u).dc;
  A.row(1) = curves_[1].evaluate(v).dc;
  A.row(2) = curves_[2].evaluate(c_ - u - v).dc;
  return A.determinant();
}

Eigen::Vector3d PlanarWebSurface::point(double u, double v) const { return evaluate(u, v).x; }

SurfacePoint PlanarWebSurface::evaluate(double u, double v) const {
  const double t[3] = {u, v, c_ - u - v};
  std::array<CurvePoint, 3> p;
  for (int r = 0; r < 3; ++r) p[r] = curves_[r].evaluate(t[r]);
  const PlaneIntersection X = intersectNormalPlanes(p);
  if (!X.finite) {
    std::ostringstream s;
    s << "x(" << u << ", " << v << ") is a point at infinity: det(c1', c2', c3') = " << X.det;
    throw std::domain_error(s.str());
  }
  SurfacePoint S;
  S.x = X.x;
  S.det = X.det;
  // Differentiating row r of A x = b in its parameter t_r gives
  // ċ_r·x' = c̈_r·(c_r − x) + |ċ_r|²; dt1/du = 1, dt3/du = −1 (w = c−u−v), likewise for v.
  Eigen::Vector3d rhs;
  for (int r = 0; r < 3; ++r)
    rhs[r] = curves_[r].secondDerivative(t[r]).dot(p[r].c - X.x) + p[r].dc.squaredNorm();
  const auto lu = X.A.partialPivLu();
  S.xu = lu.solve(Eigen::Vector3d(rhs[0], 0.0, -rhs[2]));
  S.xv = lu.solve(Eigen::Vector3d(0.0, rhs[1], -rhs[2]));
  return S;
}

Eigen::MatrixXd PlanarWebSurface::poleJacobian(double u, double v) const {
  const double t[3] = {u, v, c_ - u - v};
  std::array<BasisAt, 3> B;
  std::array<CurvePoint, 3> p;
  const Eigen::VectorXd x = poleVector();
  for (int r = 0; r < 3; ++r) {
    B[r] = curves_[r].basis(t[r]);
    p[r] = NormalPlaneFamily::evaluate(B[r], x.data() + 3 * offsets_[r]);
  }
  const PlaneIntersection X = intersectNormalPlanes(p);
  if (!X.finite) throw std::domain_error("poleJacobian at a point at infinity");
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, numVariables());
  Eigen::VectorXd row(numVariables());
  for (int k = 0; k < 3; ++k) {
    row.setZero();
    addPoleGradient({&B[0], &B[1], &B[2]}, p, X, Eigen::Vector3d::Unit(k), offsets_, row.data());
    J.row(k) = row.transpose();
  }
  return J;
}

Eigen::VectorXd PlanarWebSurface::poleVector() const {
  Eigen::VectorXd x(numVariables());
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < curves_[r].numPoles(); ++i)
      x.segment<3>(3 * (offsets_[r] + i)) = curves_[r].poles()[i];
  return x;
}

PlanarWebSurface PlanarWebSurface::withPoleVector(const Eigen::VectorXd& x) const {
  if (x.size() != numVariables()) throw std::invalid_argument("wrong pole vector size");
  std::array<std::vector<Eigen::Vector3d>, 3> P;
  for (int r = 0; r < 3; ++r) {
    P[r].resize(curves_[r].numPoles());
    for (int i = 0; i < curves_[r].numPoles(); ++i) P[r][i] = x.segment<3>(3 * (offsets_[r] + i));
  }
  return PlanarWebSurface(
      {curves_[0].withPoles(P[0]), curves_[1].withPoles(P[1]), curves_[2].withPoles(P[2])}, c_);
}

DenominatorSample sampleDenominator(const PlanarWebSurface& web, const ParameterDomain& D, int n) {
  if (n < 2) throw std::invalid_argument("sampleDenominator needs n >= 2");
  DenominatorSample S;
  S.min = std::numeric_limits<double>::infinity();
  S.max = -S.min;
  S.minAbs = S.min;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = D.u[0] + (D.u[1] - D.u[0]) * i / (n - 1);
      const double v = D.v[0] + (D.v[1] - D.v[0]) * j / (n - 1);
      if (!D.contains(u, v)) continue;
      const double d = web.denominator(u, v);
      ++S.samples;
      S.min = std::min(S.min, d);
      S.max = std::max(S.max, d);
      if (std::abs(d) < S.minAbs) S.minAbs = std::abs(d), S.argMinAbs = {u, v};
    }
  S.signChange = S.samples > 0 && (S.min <= 0.0) && (S.max >= 0.0);
  return S;
}

}  // namespace hexweb::planar
