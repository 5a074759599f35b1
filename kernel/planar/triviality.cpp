#include "kernel/planar/triviality.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "kernel/lattice/plane_fit.h"
#include "kernel/planar/plane_web.h"

namespace hexweb::planar {

namespace {

bool has(const lattice::PolylineInfo& info, const char* p) {
  return std::find(info.properties.begin(), info.properties.end(), p) != info.properties.end();
}

lattice::Plane horizontalPlane(const std::vector<Eigen::Vector3d>& pts) {
  double z = 0.0;
  for (const auto& p : pts) z += p.z();
  return {Eigen::Vector3d::UnitZ(), z / static_cast<double>(pts.size())};
}

}  // namespace

bool TrivialityOptions::isValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(tolerance >= 0.0 && std::isfinite(tolerance)))
    return fail("tolerance must be finite and >= 0");
  if (!(quantile > 0.0 && quantile <= 1.0)) return fail("quantile must be in (0, 1]");
  if (!(idealDistance > 0.0)) return fail("idealDistance must be > 0");
  if (!(unmarkedPlanarity >= 0.0)) return fail("unmarkedPlanarity must be >= 0");
  if (minPlanes < 1) return fail("minPlanes must be >= 1");
  if (!(segmentHalfLength >= 0.0 && std::isfinite(segmentHalfLength)))
    return fail("segmentHalfLength must be finite and >= 0");
  return true;
}

TrivialityReport trivialityOfPlanes(const std::vector<lattice::Plane>& planes,
                                    const std::vector<Eigen::Vector3d>& anchors,
                                    const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                    const TrivialityOptions& options) {
  if (std::string why; !options.isValid(&why))
    throw std::invalid_argument("triviality test: " + why);
  if (planes.empty()) throw std::invalid_argument("triviality test: no planes");
  if (anchors.size() != planes.size())
    throw std::invalid_argument("triviality test: one anchor per plane expected");
  const int m = static_cast<int>(planes.size());
  // Coordinates x̃ = (x − c)/s with the box centre c and diagonal s: the matrix is well
  // conditioned whatever the job's units and origin, and the spreads are relative.
  const Eigen::Vector3d c = 0.5 * (lo + hi);
  const double diag = (hi - lo).norm();
  const double s = diag > 0.0 ? diag : 1.0;
  Eigen::MatrixX4d A(m, 4);
  for (int k = 0; k < m; ++k) {
    const lattice::Plane& P = planes[k];
    A.row(k) << P.n.transpose(), -(P.d - P.n.dot(c)) / s;
  }
  // min |A h| over |h| = 1 on some rows: the right singular vector of the smallest singular
  // value. Unlike the 3×3 normal equations of a finite Z it stays regular when Z moves to
  // infinity.
  auto fit = [&](const std::vector<int>& rows) -> Eigen::Vector4d {
    Eigen::MatrixX4d B(rows.size(), 4);
    for (size_t k = 0; k < rows.size(); ++k) B.row(k) = A.row(rows[k]);
    return Eigen::JacobiSVD<Eigen::MatrixXd>(B, Eigen::ComputeFullV).matrixV().col(3);
  };
  // The verdict looks at the `rank` planes nearest Z: Z is fitted to them too (least trimmed
  // squares by concentration steps, each lowering their sum of squares), so that a few turned
  // planes do not pull it away from the others'.
  const int rank = std::clamp(static_cast<int>(std::ceil(options.quantile * m - 1e-9)), 1, m);
  std::vector<int> rows(m);
  for (int k = 0; k < m; ++k) rows[k] = k;
  Eigen::Vector4d h = fit(rows);
  if (rank < m && rank >= 4) {
    std::vector<int> previous;
    for (int step = 0; step < 20; ++step) {
      const Eigen::VectorXd r = (A * h).cwiseAbs();
      std::vector<int> nearest(m);
      for (int k = 0; k < m; ++k) nearest[k] = k;
      std::nth_element(nearest.begin(), nearest.begin() + (rank - 1), nearest.end(),
                       [&](int a, int b) { return r[a] < r[b]; });
      nearest.resize(rank);
      std::sort(nearest.begin(), nearest.end());
      if (nearest == previous) break;
      h = fit(nearest);
      previous = std::move(nearest);
    }
  }
  Eigen::Vector3d z = h.head<3>();

  TrivialityReport R;
  R.planes = m;
  R.bboxDiagonal = diag;
  R.tolerance = options.tolerance;
  R.finite = std::abs(h[3]) * options.idealDistance > z.norm();
  if (R.finite) {
    if (h[3] < 0.0) h = -h, z = -z;
    R.Z = c + s * z / h[3];
    R.distanceInDiagonals = z.norm() / h[3];
    if (z.norm() > 0.0) R.direction = z.normalized();
  } else {
    Eigen::Index big = 0;
    z.cwiseAbs().maxCoeff(&big);
    if (z[big] < 0.0) h = -h, z = -z;
    R.direction = z.normalized();
    R.distanceInDiagonals = std::numeric_limits<double>::infinity();
  }
  const Eigen::VectorXd e = A * h;
  R.rmsSpread = std::sqrt(e.squaredNorm() / m);
  R.maxSpread = e.cwiseAbs().maxCoeff();
  // The rank-th smallest |e_P|: at least the fraction q of the planes lie within it.
  std::vector<double> sorted(m);
  for (int k = 0; k < m; ++k) sorted[k] = std::abs(e[k]);
  std::nth_element(sorted.begin(), sorted.begin() + (rank - 1), sorted.end());
  R.quantile = options.quantile;
  R.quantileSpread = sorted[rank - 1];
  R.trivial = R.quantileSpread <= options.tolerance;

  double sum = 0.0, worst = 0.0;
  R.planeFigures.resize(m);
  for (int k = 0; k < m; ++k) {
    const lattice::Plane& P = planes[k];
    TrivialityPlane& F = R.planeFigures[k];
    F.plane = P;
    F.spread = e[k];
    F.anchor = anchors[k] - (P.n.dot(anchors[k]) - P.d) * P.n;
    if (R.finite) {
      const double dist = P.n.dot(R.Z) - P.d;
      sum += dist * dist;
      worst = std::max(worst, std::abs(dist));
      F.projection = R.Z - dist * P.n;
      F.segment = {F.anchor, F.projection};
    } else {
      // The direction projected into the plane; for a plane (nearly) normal to it, none.
      Eigen::Vector3d t = R.direction - P.n.dot(R.direction) * P.n;
      t = t.norm() > 1e-12 ? Eigen::Vector3d(t.normalized()) : Eigen::Vector3d::Zero();
      F.projection = F.anchor;
      const Eigen::Vector3d half = options.segmentHalfLength * s * t;
      F.segment = {F.anchor - half, F.anchor + half};
    }
  }
  if (R.finite) {
    R.rmsDistance = std::sqrt(sum / m);
    R.maxDistance = worst;
  }
  return R;
}

std::optional<TrivialityReport> trivialityTest(const lattice::Web& web,
                                               const TrivialityOptions& options) {
  if (std::string why; !options.isValid(&why))
    throw std::invalid_argument("triviality test: " + why);
  if (web.V.rows() == 0) return std::nullopt;
  const Eigen::Vector3d lo = web.V.colwise().minCoeff().transpose();
  const Eigen::Vector3d hi = web.V.colwise().maxCoeff().transpose();
  const double diag = (hi - lo).norm();
  bool anyProperties = false;
  for (const auto& fam : web.info)
    for (const auto& info : fam) anyProperties = anyProperties || !info.properties.empty();

  std::vector<lattice::Plane> planes;
  std::vector<Eigen::Vector3d> anchors;
  std::vector<std::array<int, 2>> owners;
  for (int r = 1; r <= 3; ++r) {
    const auto& lines = web.lattice.polylines(r);
    for (size_t p = 0; p < lines.size(); ++p) {
      if (lines[p].vertices.size() < 3) continue;
      const lattice::PolylineInfo* info =
          p < web.info[r - 1].size() ? &web.info[r - 1][p] : nullptr;
      const bool hor = info && has(*info, "horizontal"), ver = info && has(*info, "vertical");
      if (anyProperties && !(hor || ver || (info && has(*info, "planar")))) continue;
      std::vector<Eigen::Vector3d> pts;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (int v : lines[p].vertices) {
        pts.push_back(web.V.row(v).transpose());
        centroid += pts.back();
      }
      centroid /= static_cast<double>(pts.size());
      lattice::Plane P;
      if (info && info->plane)
        P = *info->plane;
      else if (hor)
        P = horizontalPlane(pts);
      else if (ver)
        P = verticalPlaneFit(pts);
      else {
        // The least-squares plane, where the points span one: a straight polyline (second
        // principal extent under 1e-6 of the first) lies in any plane through it.
        const lattice::PcaFit f = lattice::fitPca(pts);
        if (!(f.spread[1] > 1e-12 * f.spread[2])) continue;
        P = {f.e3, f.e3.dot(f.mean)};
      }
      if (!anyProperties) {
        // Unmarked polylines: only a web whose curves are planar is a planar web.
        for (const auto& x : pts)
          if (std::abs(P.n.dot(x) - P.d) > options.unmarkedPlanarity * diag) return std::nullopt;
      }
      planes.push_back(P);
      anchors.push_back(centroid);
      owners.push_back({r, static_cast<int>(p)});
    }
  }
  std::array<int, 3> perFamily{};
  for (const auto& o : owners) ++perFamily[o[0] - 1];
  const int families =
      static_cast<int>(std::count_if(perFamily.begin(), perFamily.end(), [](int n) { return n; }));
  if (families < 2 || static_cast<int>(planes.size()) < options.minPlanes) return std::nullopt;

  TrivialityReport R = trivialityOfPlanes(planes, anchors, lo, hi, options);
  R.familyPlanes = perFamily;
  for (size_t k = 0; k < owners.size(); ++k) {
    R.planeFigures[k].family = owners[k][0];
    R.planeFigures[k].polyline = owners[k][1];
  }
  return R;
}

}  // namespace hexweb::planar
