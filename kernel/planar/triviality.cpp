#include "kernel/planar/triviality.h"

#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>

#include "kernel/planar/plane_web.h"

namespace hexweb::planar {

TrivialityReport trivialityTest(const lattice::Web& web, const TrivialityOptions& options) {
  if (!(options.relativeTolerance >= 0.0))
    throw std::invalid_argument("relativeTolerance must be >= 0");
  std::vector<lattice::Plane> planes;
  for (int r = 1; r <= 3; ++r) {
    const auto& lines = web.lattice.polylines(r);
    for (size_t p = 0; p < lines.size(); ++p) {
      if (lines[p].vertices.size() < 3) continue;
      if (web.info[r - 1].size() > p && web.info[r - 1][p].plane) {
        planes.push_back(*web.info[r - 1][p].plane);
        continue;
      }
      std::vector<Eigen::Vector3d> pts;
      for (int v : lines[p].vertices) pts.push_back(web.V.row(v).transpose());
      planes.push_back(*fitPlane(pts));
    }
  }
  TrivialityReport R;
  R.planes = static_cast<int>(planes.size());
  if (planes.empty())
    throw std::invalid_argument("triviality test: the web has no polyline planes");
  // Normal equations of Σ (n·x − d)²; the SVD gives the minimum-norm Z when rank-deficient.
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& P : planes) M += P.n * P.n.transpose(), b += P.d * P.n;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  svd.setThreshold(1e-10);
  R.rank = static_cast<int>(svd.rank());
  R.Z = svd.solve(b);
  double sum = 0.0;
  for (const auto& P : planes) {
    const double e = P.n.dot(R.Z) - P.d;
    R.maxSpread = std::max(R.maxSpread, std::abs(e));
    sum += e * e;
    R.projections.push_back(R.Z - e * P.n);
  }
  R.rmsSpread = std::sqrt(sum / planes.size());
  const double diag = bboxDiagonal(web.V);
  R.relativeSpread = diag > 0 ? R.maxSpread / diag : 0.0;
  R.trivial = R.rank == 3 && R.relativeSpread <= options.relativeTolerance;
  return R;
}

}  // namespace hexweb::planar
