#include "kernel/planar/plane_web.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "kernel/lattice/plane_fit.h"

namespace hexweb::planar {

PlaneFamily PlaneFamily::pencil(const Eigen::Vector3d& point, const Eigen::Vector3d& axis,
                                double angle0, double step) {
  if (!(axis.norm() > 0.0)) throw std::invalid_argument("pencil axis must be non-zero");
  const Eigen::Vector3d d = axis.normalized();
  // Canonical n0 ⟂ d: the coordinate axis least parallel to d, orthogonalized.
  Eigen::Index k;
  d.cwiseAbs().minCoeff(&k);
  const Eigen::Vector3d e1 = (Eigen::Vector3d::Unit(k) - d[k] * d).normalized();
  const Eigen::Vector3d e2 = d.cross(e1);
  return PlaneFamily([=](double t) {
    const double a = angle0 + t * step;
    lattice::Plane P;
    P.n = std::cos(a) * e1 + std::sin(a) * e2;
    P.d = P.n.dot(point);
    return P;
  });
}

PlaneFamily PlaneFamily::normalPlanes(const NormalPlaneFamily& curve) {
  return PlaneFamily([curve](double t) { return curve.plane(t); });
}

PlaneWeb PlaneWeb::fromSurface(const PlanarWebSurface& web) {
  return PlaneWeb{{PlaneFamily::normalPlanes(web.curve(0)), PlaneFamily::normalPlanes(web.curve(1)),
                   PlaneFamily::normalPlanes(web.curve(2))},
                  web.c()};
}

std::optional<Eigen::Vector3d> PlaneWeb::point(double u, double v) const {
  const lattice::Plane P[3] = {families[0](u), families[1](v), families[2](c - u - v)};
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  for (int r = 0; r < 3; ++r) A.row(r) = P[r].n.transpose(), b[r] = P[r].d;
  // Unit normals: |det| is the sine-volume of the three planes.
  if (!(std::abs(A.determinant()) > 1e-14)) return std::nullopt;
  return Eigen::Vector3d(A.partialPivLu().solve(b));
}

lattice::Web sampleWeb(const PlaneWeb& web, const ParameterDomain& D, double h) {
  if (!(h > 0.0) || !std::isfinite(h)) throw std::invalid_argument("sample step h must be > 0");
  const int ni = static_cast<int>(std::floor((D.u[1] - D.u[0]) / h * (1 + 1e-12))) + 1;
  const int nj = static_cast<int>(std::floor((D.v[1] - D.v[0]) / h * (1 + 1e-12))) + 1;
  if (static_cast<double>(ni) * nj > 5e7) throw std::invalid_argument("sample step h too small");
  std::vector<lattice::IJ> ij;
  std::vector<Eigen::Vector3d> X;
  for (int i = 0; i < ni; ++i)
    for (int j = 0; j < nj; ++j) {
      const double u = D.u[0] + i * h, v = D.v[0] + j * h;
      if (!D.contains(u, v, 1e-9)) continue;
      const auto x = web.point(u, v);
      if (!x) {
        std::ostringstream s;
        s << "the web has a point at infinity at (u, v) = (" << u << ", " << v << ")";
        throw std::domain_error(s.str());
      }
      ij.push_back({i, j});
      X.push_back(*x);
    }
  if (ij.size() < 3) throw std::invalid_argument("the sample has fewer than 3 vertices");
  lattice::Web W;
  W.lattice = lattice::Lattice::fromPoints(ij);
  W.V.resize(W.lattice.numVertices(), 3);
  for (size_t k = 0; k < ij.size(); ++k) {
    const int id = W.lattice.vertex(ij[k].i, ij[k].j);
    W.V.row(id) = X[k].transpose();
  }
  W.resetInfo();
  for (int r = 1; r <= 3; ++r) {
    const auto& lines = W.lattice.polylines(r);
    for (size_t p = 0; p < lines.size(); ++p) {
      const int idx = lines[p].index;
      // Family 1: i const (u); 2: j const (v); 3: i+j const (w = c − u0 − v0 − (i+j)h).
      const double t = r == 1   ? D.u[0] + idx * h
                       : r == 2 ? D.v[0] + idx * h
                                : web.c - D.u[0] - D.v[0] - idx * h;
      auto& info = W.info[r - 1][p];
      info.properties = {"planar"};
      info.plane = web.families[r - 1](t);
    }
  }
  return W;
}

lattice::Plane verticalPlaneFit(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (const auto& p : points) m += p.head<2>();
  m /= static_cast<double>(points.size());
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (const auto& p : points) C += (p.head<2>() - m) * (p.head<2>() - m).transpose();
  const Eigen::Vector2d n2 =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(C).eigenvectors().col(0).normalized();
  lattice::Plane P;
  P.n = Eigen::Vector3d(n2.x(), n2.y(), 0.0);
  P.d = n2.dot(m);
  return P;
}

std::optional<lattice::Plane> fitPlane(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) return std::nullopt;
  return lattice::fitPlane(points);
}

double bboxDiagonal(const Eigen::MatrixX3d& V) {
  if (V.rows() == 0) return 0.0;
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

PlanarityReport webPlanarity(const lattice::Web& web) {
  PlanarityReport R;
  R.bboxDiagonal = bboxDiagonal(web.V);
  for (int r = 1; r <= 3; ++r) {
    FamilyPlanarity& F = R.family[r - 1];
    const auto& lines = web.lattice.polylines(r);
    for (size_t p = 0; p < lines.size(); ++p) {
      if (lines[p].vertices.size() < 3) continue;
      std::vector<Eigen::Vector3d> pts;
      for (int v : lines[p].vertices) pts.push_back(web.V.row(v).transpose());
      const auto fit = fitPlane(pts);
      const auto& exact = web.info[r - 1].size() > p ? web.info[r - 1][p].plane : std::nullopt;
      for (const auto& x : pts) {
        F.maxToFitPlane = std::max(F.maxToFitPlane, std::abs(fit->n.dot(x) - fit->d));
        if (exact)
          F.maxToExactPlane = std::max(F.maxToExactPlane, std::abs(exact->n.dot(x) - exact->d));
      }
      ++F.polylines;
    }
    if (R.bboxDiagonal > 0) {
      F.relToFitPlane = F.maxToFitPlane / R.bboxDiagonal;
      F.relToExactPlane = F.maxToExactPlane / R.bboxDiagonal;
    }
  }
  return R;
}

}  // namespace hexweb::planar
