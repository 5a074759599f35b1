#include "kernel/terms/proximity.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hexweb::terms {

namespace {

const double kBorderSine = std::sin(M_PI / 12);  // 15 degrees

}  // namespace

ProximityWebToReferenceTerm::ProximityWebToReferenceTerm(const reference::Surface& surface,
                                                         const std::vector<int>& vertices)
    : surface_(surface) {
  for (int v : vertices) addBlock(3, {3 * v, 3 * v + 1, 3 * v + 2});
  foot_.assign(vertices.size(), Eigen::Vector3d::Zero());
  directions_.assign(vertices.size(), Eigen::Matrix3d::Zero());
  for (auto& D : directions_) D(0, 2) = 1.0;
  // NaN until the first update: no position matches.
  at_.assign(vertices.size(), Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  distance_.assign(vertices.size(), 0.0);
}

void ProximityWebToReferenceTerm::update(const double* x) {
  tbb::parallel_for(tbb::blocked_range<int>(0, numBlocks(), 64), [&](const auto& rg) {
    for (int b = rg.begin(); b < rg.end(); ++b) {
      const int* c = cols(b);
      const Eigen::Vector3d p(x[c[0]], x[c[1]], x[c[2]]);
      const reference::ClosestPoint cp = surface_.closest(p);
      foot_[b] = cp.point;
      at_[b] = p;
      distance_[b] = cp.distance;
      // The gradient of the distance is the unit direction from the foot point; it agrees
      // with the surface normal inside a face and stays right at edges and the border. The
      // sign follows the normal, so the residual is a signed distance.
      const Eigen::Vector3d d = p - cp.point;
      const double len = d.norm();
      const bool off = len > 1e-12 * (1.0 + p.norm());
      const Eigen::Vector3d n =
          off ? Eigen::Vector3d((cp.normal.dot(d) >= 0.0 ? 1.0 : -1.0) * d / len) : cp.normal;
      Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
      D.row(0) = n.transpose();
      // Past the border: the distance to the border line (a smooth border) or point (a
      // corner), the offset across the line, or all of it, counts. At the foot only the first
      // row is not zero, so the gradient is the same; the Gauss-Newton Hessian gains the
      // stiffness across the line. Only where the offset leaves the normal by more than 15
      // degrees: near the normal half-plane over the border line the distance changes from the
      // distance to the line (outside) to the height above the surface (inside), and the line's
      // model would hold back a vertex moving inwards (a vertex above the border, or above a
      // seam of a mesh whose faces do not share their vertices). The vertices the former model
      // let planarity and fairing hold past the 80k dome's border were off the normal by 46
      // degrees.
      if (cp.onBorder && off && n.cross(cp.normal).norm() > kBorderSine) {
        const Eigen::Vector3d across = n.cross(cp.borderTangent);
        if (across.norm() > 0.5) {
          D.row(1) = across.normalized().transpose();
        } else {
          const Eigen::Vector3d t1 = n.unitOrthogonal();
          D.row(1) = t1.transpose();
          D.row(2) = n.cross(t1).transpose();
        }
      }
      directions_[b] = D;
    }
  });
}

void ProximityWebToReferenceTerm::evaluateBlock(int b, const double* x, double* r,
                                                double* J) const {
  const int* c = cols(b);
  const Eigen::Vector3d p(x[c[0]], x[c[1]], x[c[2]]);
  const Eigen::Vector3d r3 = directions_[b] * (p - foot_[b]);
  for (int i = 0; i < 3; ++i) r[i] = r3[i];
  if (J)  // row-major
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) J[3 * i + k] = directions_[b](i, k);
}

CurveOnWebTerm::CurveOnWebTerm(const Eigen::MatrixX3i& F, std::vector<Eigen::Vector3d> samples,
                               std::string label)
    : F_(F), samples_(std::move(samples)), name_(std::move(label)) {
  if (F_.rows() == 0) throw std::invalid_argument("curve-on-web term: the web has no triangle");
  bary_.assign(samples_.size(), Eigen::Vector3d(1.0, 0.0, 0.0));
  directions_.assign(samples_.size(), Eigen::Matrix3d::Zero());
  border_ = reference::MeshBorder(F_);
  std::vector<int> cols9;
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) cols9.push_back(3 * F_(0, k) + c);
  for (size_t s = 0; s < samples_.size(); ++s) addBlock(3, cols9);
}

void CurveOnWebTerm::potentialPairs(std::vector<std::pair<int, int>>& pairs) const {
  // A sample couples all coordinates of its triangle's three vertices.
  for (Eigen::Index f = 0; f < F_.rows(); ++f)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        for (int c = 0; c < 3; ++c)
          for (int d = 0; d < 3; ++d)
            if (3 * F_(f, a) + c < 3 * F_(f, b) + d)
              pairs.emplace_back(3 * F_(f, a) + c, 3 * F_(f, b) + d);
}

void CurveOnWebTerm::update(const double* x) {
  Eigen::MatrixX3d V(F_.maxCoeff() + 1, 3);
  for (Eigen::Index v = 0; v < V.rows(); ++v) V.row(v) << x[3 * v], x[3 * v + 1], x[3 * v + 2];
  // Same triangles every iteration: refit the tree's boxes instead of rebuilding it.
  if (built_) {
    index_.refit(V);
  } else {
    index_.build(V, F_);
    built_ = true;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, samples_.size(), 64), [&](const auto& rg) {
    for (size_t s = rg.begin(); s < rg.end(); ++s) {
      const reference::ClosestPoint cp = index_.closest(samples_[s]);
      const int f = cp.triangle;
      bary_[s] = cp.bary;
      const Eigen::Vector3d n = cp.normal.allFinite() && cp.normal.squaredNorm() > 0.5
                                    ? Eigen::Vector3d(cp.normal)
                                    : Eigen::Vector3d(Eigen::Vector3d::UnitZ());
      const bool border = border_.contains(f, cp.bary);
      Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
      D.row(0) = n.transpose();
      if (border) {
        const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
        D.row(1) = t1.transpose();
        D.row(2) = t2.transpose();
      }
      directions_[s] = D;
      int cols9[9];
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) cols9[3 * k + c] = 3 * F_(f, k) + c;
      setCols(static_cast<int>(s), cols9);
    }
  });
}

void CurveOnWebTerm::evaluateBlock(int b, const double* x, double* r, double* J) const {
  const int* c = cols(b);
  const Eigen::Vector3d& w = bary_[b];
  const Eigen::Matrix3d& D = directions_[b];
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k)
    p += w[k] * Eigen::Vector3d(x[c[3 * k]], x[c[3 * k + 1]], x[c[3 * k + 2]]);
  const Eigen::Vector3d d = D * (p - samples_[b]);
  for (int i = 0; i < 3; ++i) r[i] = d[i];
  if (J)
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        for (int e = 0; e < 3; ++e) J[9 * i + 3 * k + e] = w[k] * D(i, e);
}

}  // namespace hexweb::terms
