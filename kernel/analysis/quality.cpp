#include "kernel/analysis/quality.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "kernel/lattice/plane_fit.h"
#include "kernel/planar/plane_web.h"
#include "kernel/reference/rigid_fit.h"

namespace hexweb::analysis {

namespace {

// max over k < n of f(k) (>= 0), in parallel.
template <class F>
double maxOver(size_t n, const F& f) {
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, n, 128), 0.0,
      [&](const tbb::blocked_range<size_t>& rg, double acc) {
        for (size_t k = rg.begin(); k < rg.end(); ++k) acc = std::max(acc, f(k));
        return acc;
      },
      [](double a, double b) { return std::max(a, b); });
}

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

bool has(const lattice::PolylineInfo& info, const char* p) {
  return std::find(info.properties.begin(), info.properties.end(), p) != info.properties.end();
}

void raise(Figure& f, int r, double value) {
  auto& slot = f.family[r];
  slot = slot ? std::max(*slot, value) : value;
  f.overall = f.overall ? std::max(*f.overall, value) : value;
}

std::vector<Eigen::Vector3d> pointsOf(const lattice::Polyline& pl, const Eigen::MatrixX3d& V) {
  std::vector<Eigen::Vector3d> p;
  for (int v : pl.vertices) p.push_back(V.row(v).transpose());
  return p;
}

}  // namespace

std::optional<double> Figure::relative() const {
  if (!overall) return std::nullopt;
  return *overall * scale;
}

double geodesicCurvature(const lattice::Lattice& L, const Eigen::MatrixX3d& V, int v, int r) {
  const auto ring = L.ring(v);
  std::array<Eigen::Vector3d, 6> e;
  for (int k = 0; k < 6; ++k) e[k] = (V.row(ring[k]) - V.row(v)).transpose();
  std::array<double, 6> w;
  for (int k = 0; k < 6; ++k) w[k] = angleBetween(e[k], e[(k + 1) % 6]);
  const int a = r - 1;  // e_r
  const double plus = w[a] + w[(a + 1) % 6] + w[(a + 2) % 6];
  const double minus = w[(a + 3) % 6] + w[(a + 4) % 6] + w[(a + 5) % 6];
  return std::abs(plus - minus) / (e[a].norm() + e[(a + 3) % 6].norm());
}

const std::vector<int>& boundaryLoopFor(const lattice::Lattice& L, const Eigen::MatrixX3d& V,
                                        const reference::BoundaryCurve& curve, bool severalCurves) {
  const auto& loops = L.boundaryLoops();
  if (loops.empty()) throw std::invalid_argument("boundaryLoopFor: the lattice has no boundary");
  if (!severalCurves)
    return *std::max_element(loops.begin(), loops.end(),
                             [](const auto& a, const auto& b) { return a.size() < b.size(); });
  auto centroid = [](const auto& pts) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : pts) c += p;
    return Eigen::Vector3d(c / static_cast<double>(pts.size()));
  };
  const Eigen::Vector3d cc = centroid(curve.points());
  const std::vector<int>* best = &loops.front();
  double bestD = std::numeric_limits<double>::infinity();
  for (const auto& l : loops) {
    std::vector<Eigen::Vector3d> pts;
    for (int v : l) pts.push_back(V.row(v).transpose());
    if (const double d = (centroid(pts) - cc).norm(); d < bestD) bestD = d, best = &l;
  }
  return *best;
}

double planarityOf(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) return 0.0;
  const lattice::PcaFit fit = lattice::fitPca(points);
  const Eigen::Vector3d &mean = fit.mean, &n = fit.e3;
  double m = 0.0;
  for (const auto& p : points) m = std::max(m, std::abs(n.dot(p - mean)));
  return m;
}

double horizontalityOf(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return 0.0;
  double z = 0.0;
  for (const auto& p : points) z += p.z();
  z /= static_cast<double>(points.size());
  double m = 0.0;
  for (const auto& p : points) m = std::max(m, std::abs(p.z() - z));
  return m;
}

double verticalityOf(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) return 0.0;
  const lattice::Plane P = planar::verticalPlaneFit(points);
  double m = 0.0;
  for (const auto& p : points) m = std::max(m, std::abs(P.n.dot(p) - P.d));
  return m;
}

double circularityOf(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) return 0.0;
  // Least-squares plane (PCA) and Pratt's algebraic circle fit [Pra87] of the projections,
  // computed here from the points alone so that the figure checks the optimizer's own fit.
  const lattice::PcaFit fit = lattice::fitPca(points);
  const Eigen::Vector3d &mean = fit.mean, &e1 = fit.e1, &e2 = fit.e2, &e3 = fit.e3;
  std::vector<Eigen::Vector2d> xi;
  double rho = 0.0, m = 0.0, line = 0.0;
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - mean;
    m = std::max(m, std::abs(e3.dot(d)));
    line = std::max(line, (d - e1.dot(d) * e1).norm());  // to the least-squares line
    xi.emplace_back(e1.dot(d), e2.dot(d));
    rho = std::max(rho, xi.back().norm());
  }
  if (!(rho > 0.0)) return 0.0;
  // min bᵀMb s.t. bᵀBb = b1² + b2² − 4b0b3 = 1, coordinates scaled by 1/ρ: M b = η B b.
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  for (const auto& s : xi) {
    const Eigen::Vector2d t = s / rho;
    const Eigen::Vector4d w(t.squaredNorm(), t.x(), t.y(), 1.0);
    M += w * w.transpose();
  }
  Eigen::Matrix4d B = Eigen::Matrix4d::Zero(), Binv = Eigen::Matrix4d::Zero();
  B(0, 3) = B(3, 0) = -2.0;
  B(1, 1) = B(2, 2) = Binv(1, 1) = Binv(2, 2) = 1.0;
  Binv(0, 3) = Binv(3, 0) = -0.5;
  const Eigen::EigenSolver<Eigen::Matrix4d> eig(Binv * M);
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector4d b(0.0, 1.0, 0.0, 0.0);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector4d v = eig.eigenvectors().col(k).real();
    const double s = v.dot(B * v);
    if (!(s > 1e-12 * v.squaredNorm())) continue;
    if (const double eta = v.dot(M * v) / s; eta < best) {
      best = eta;
      b = v / std::sqrt(s);
    }
  }
  // Distance of a point to the circle [f_b = 0] with b1² + b2² − 4b0b3 = 1: with
  // f = b0(ρ² − r²), | |ξ − c| − r | = 2|f| / (1 + sqrt(1 + 4b0 f)), exact for circles and,
  // with b0 = 0, for straight lines (no cancellation for huge radii).
  for (const auto& s : xi) {
    const Eigen::Vector2d t = s / rho;
    const double f = b[0] * t.squaredNorm() + b[1] * t.x() + b[2] * t.y() + b[3];
    const double d = 2.0 * std::abs(f) / (1.0 + std::sqrt(std::max(0.0, 1.0 + 4.0 * b[0] * f)));
    m = std::max(m, rho * d);
  }
  // A line is a circle too: an algebraic (least-squares) fit can have a larger maximum
  // deviation than the least-squares line of a nearly straight polyline.
  return std::min(m, line);
}

namespace {

// Each polyline asked to be congruent: its largest distance to C after the best rigid fit. The
// same polylines CongruentTerm optimizes: index·indexScale selected by (every, offset), at least
// reference::kCongruentMinVertices vertices; "each other": the first of them is the master. A
// degenerate master (coincident or non-finite points) is reported as such, its polylines
// unmeasured.
void measureCongruence(const lattice::Web& web, const QualityRequest& request, QualityReport& q) {
  for (const auto& c : request.congruence) {
    const int r = c.family;
    if (r < 1 || r > 3) continue;
    const auto& pls = web.lattice.polylines(r);
    const auto& info = web.info[r - 1];
    std::optional<reference::BoundaryCurve> master;
    bool degenerate = false;
    for (size_t k = 0; k < pls.size() && k < info.size(); ++k) {
      const lattice::Polyline& pl = pls[k];
      if (!has(info[k], "congruent") ||
          !lattice::selectsIndex(pl.index * c.indexScale, c.every, c.offset) ||
          !reference::congruentEligible(pl.vertices.size()))
        continue;
      const auto pts = pointsOf(pl, web.V);
      CongruenceDeviation d{r, pl.index, pl.part, static_cast<int>(pts.size()), 0.0, false};
      if (!c.curve && !master && !degenerate) {
        d.master = true;
        try {
          master.emplace(pts, pl.closed);
        } catch (const std::invalid_argument&) {
          degenerate = true;
          d.degenerate = true;
          q.congruenceDegenerateMaster = true;
        }
      } else if (degenerate) {
        continue;  // nothing to measure against
      } else {
        d.deviation = reference::fitRigidToCurve(pts, c.curve ? *c.curve : *master).maxDeviation;
      }
      if (!d.degenerate) raise(q.congruence, r - 1, d.deviation);
      q.congruenceDeviations.push_back(d);
    }
  }
  std::stable_sort(q.congruenceDeviations.begin(), q.congruenceDeviations.end(),
                   [](const CongruenceDeviation& a, const CongruenceDeviation& b) {
                     return a.deviation > b.deviation;
                   });
}

}  // namespace

QualityReport measureQuality(const lattice::Web& web, const QualityRequest& request) {
  QualityReport q;
  const lattice::Lattice& L = web.lattice;
  const Eigen::MatrixX3d& V = web.V;
  q.numVertices = L.numVertices();
  q.numTriangles = static_cast<int>(L.triangles().size());
  if (q.numVertices == 0) return q;
  q.bboxDiagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  const double D = q.bboxDiagonal > 0.0 ? q.bboxDiagonal : 1.0;
  q.kappaG.name = "max_kappa_g";
  q.kappaG.scale = D;  // curvature of the web scaled to diagonal 1
  q.planarity.name = "planarity";
  q.circularity.name = "circularity";
  q.fairnessII.name = "fairness_ii";
  q.fairnessIII.name = "fairness_iii";
  q.proximity.name = "proximity";
  q.boundary.name = "boundary";
  q.guides.name = "guides";
  q.congruence.name = "congruence";
  for (Figure* f : {&q.planarity, &q.circularity, &q.fairnessII, &q.fairnessIII, &q.proximity,
                    &q.boundary, &q.guides, &q.congruence})
    f->scale = 1.0 / D;

  double edgeSum = 0.0;
  long edgeCount = 0;
  for (int r = 1; r <= 3; ++r) {
    for (const auto& e : L.edges(r)) {
      edgeSum += (V.row(e[0]) - V.row(e[1])).norm();
      ++edgeCount;
    }
    const auto& pls = L.polylines(r);
    const auto& info = web.info[r - 1];
    const auto& orders = request.fairingOrders[r - 1];
    const bool fair2 = std::count(orders.begin(), orders.end(), 2) > 0;
    const bool fair3 = std::count(orders.begin(), orders.end(), 3) > 0;
    for (size_t k = 0; k < pls.size(); ++k) {
      const lattice::Polyline& pl = pls[k];
      const int n = static_cast<int>(pl.vertices.size());
      const auto at = [&](int s) { return V.row(pl.vertices[((s % n) + n) % n]).transpose(); };
      if (fair2 || fair3) {
        const int stencils2 = pl.closed ? n : n - 2,
                  stencils3 = pl.closed ? (n >= 4 ? n : 0) : n - 3;
        if (fair2)
          for (int s = 0; s < stencils2; ++s)
            raise(q.fairnessII, r - 1, (at(s) - 2.0 * at(s + 1) + at(s + 2)).norm());
        if (fair3)
          for (int s = 0; s < stencils3; ++s)
            raise(q.fairnessIII, r - 1,
                  (at(s) - 3.0 * at(s + 1) + 3.0 * at(s + 2) - at(s + 3)).norm());
      }
      if (k >= info.size()) continue;
      const auto pts = pointsOf(pl, V);
      if (has(info[k], "planar")) raise(q.planarity, r - 1, planarityOf(pts));
      if (has(info[k], "horizontal")) raise(q.planarity, r - 1, horizontalityOf(pts));
      if (has(info[k], "vertical")) raise(q.planarity, r - 1, verticalityOf(pts));
      if (has(info[k], "circular")) raise(q.circularity, r - 1, circularityOf(pts));
      if (has(info[k], "geodesic"))
        for (int v : pl.vertices)
          if (L.isInterior(v)) raise(q.kappaG, r - 1, geodesicCurvature(L, V, v, r));
    }
  }
  q.meanEdge = edgeCount ? edgeSum / static_cast<double>(edgeCount) : 0.0;
  measureCongruence(web, request, q);
  if (request.measureTriviality) q.triviality = planar::trivialityTest(web, request.triviality);

  // The web's triangles, for distances to the web surface.
  std::unique_ptr<reference::TriangleMeshIndex> webIndex;
  auto webSurface = [&]() -> const reference::TriangleMeshIndex& {
    if (!webIndex) {
      webIndex = std::make_unique<reference::TriangleMeshIndex>();
      webIndex->build(V, lattice::triangleMatrix(L));
    }
    return *webIndex;
  };
  auto maxDistanceToWeb = [&](const std::vector<Eigen::Vector3d>& pts) {
    const auto& index = webSurface();
    return maxOver(pts.size(), [&](size_t k) { return index.closest(pts[k]).distance; });
  };
  const bool haveTriangles = !L.triangles().empty();

  if (request.surface && request.proximityReferenceToWeb && haveTriangles) {
    // The reference's samples to the web surface (the expression of f_prox in that mode).
    // Its tessellation's vertices (corners and rims included) and random samples between them.
    std::vector<Eigen::Vector3d> pts = request.surface->sampleUniform(request.proximitySamples);
    const auto& SV = request.surface->vertices();
    for (Eigen::Index v = 0; v < SV.rows(); ++v) pts.push_back(SV.row(v).transpose());
    q.proximity.overall = maxDistanceToWeb(pts);
  } else if (request.surface) {
    const bool known = request.knownAt && request.knownDistance &&
                       request.knownAt->size() == static_cast<size_t>(q.numVertices) &&
                       request.knownDistance->size() == static_cast<size_t>(q.numVertices);
    q.proximity.overall = maxOver(static_cast<size_t>(q.numVertices), [&](size_t v) {
      const Eigen::Vector3d p = V.row(static_cast<Eigen::Index>(v)).transpose();
      if (known && (*request.knownAt)[v] == p) return (*request.knownDistance)[v];
      return request.surface->closest(p).distance;
    });
  }

  std::vector<const reference::BoundaryCurve*> curves = request.boundaryCurves;
  if (curves.empty() && request.boundary) curves.push_back(request.boundary);
  if (!curves.empty() && request.boundaryOnWeb && haveTriangles) {
    double m = 0.0;
    for (const auto* c : curves)
      m = std::max(m, maxDistanceToWeb(c->sampleUniform(request.boundarySamples)));
    q.boundary.overall = m;
  } else if (!curves.empty() && !L.boundaryLoops().empty()) {
    // Each curve against its boundary loop of the web (a disk: the longest loop, the outer
    // one; a cylinder: the rim nearest to it).
    double m = 0.0;
    for (const auto* curve : curves) {
      const std::vector<int>* loop =
          &boundaryLoopFor(L, V, *curve, curves.size() > 1 || request.boundaryNearestLoop);
      for (const auto& x : curve->sampleUniform(request.boundarySamples)) {
        double best = std::numeric_limits<double>::infinity();
        for (size_t k = 0; k < loop->size(); ++k) {
          const Eigen::Vector3d a = V.row((*loop)[k]).transpose();
          const Eigen::Vector3d b = V.row((*loop)[(k + 1) % loop->size()]).transpose();
          const Eigen::Vector3d ab = b - a;
          const double t =
              std::clamp((x - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
          best = std::min(best, (a + t * ab - x).norm());
        }
        m = std::max(m, best);
      }
    }
    q.boundary.overall = m;
  }
  if (!request.guides.empty() && haveTriangles) {
    double m = 0.0;
    for (const auto* g : request.guides)
      m = std::max(m, maxDistanceToWeb(g->sampleUniform(request.guideSamples)));
    q.guides.overall = m;
  }
  return q;
}

}  // namespace hexweb::analysis
