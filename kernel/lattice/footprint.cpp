#include "kernel/lattice/footprint.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "kernel/lattice/plane_fit.h"

namespace hexweb::lattice {

namespace {

bool inside(const std::vector<std::vector<Eigen::Vector2d>>& loops, const Eigen::Vector2d& p) {
  bool in = false;
  for (const auto& loop : loops) {
    const size_t n = loop.size();
    for (size_t a = 0, b = n - 1; a < n; b = a++) {
      const Eigen::Vector2d& A = loop[a];
      const Eigen::Vector2d& B = loop[b];
      if ((A.y() > p.y()) != (B.y() > p.y()) &&
          p.x() < (B.x() - A.x()) * (p.y() - A.y()) / (B.y() - A.y()) + A.x())
        in = !in;
    }
  }
  return in;
}

double signedArea(const std::vector<Eigen::Vector2d>& loop) {
  double a = 0.0;
  for (size_t k = 0, n = loop.size(); k < n; ++k) {
    const auto& p = loop[k];
    const auto& q = loop[(k + 1) % n];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

double distanceToOutline(const std::vector<std::vector<Eigen::Vector2d>>& loops,
                         const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& loop : loops)
    for (size_t a = 0, n = loop.size(), b = n - 1; a < n; b = a++) {
      const Eigen::Vector2d ab = loop[a] - loop[b];
      const double t =
          std::clamp((p - loop[b]).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
      best = std::min(best, (loop[b] + t * ab - p).squaredNorm());
    }
  return std::sqrt(best);
}

constexpr double kMaxCandidates = 1e8;

// Points of the lattice with edge h inside the outline or within `margin` of it.
std::vector<IJ> pointsInside(const std::vector<std::vector<Eigen::Vector2d>>& loops, double h,
                             Eigen::Vector2d lo, Eigen::Vector2d hi, double margin) {
  lo.array() -= margin;
  hi.array() += margin;
  const double s3 = std::sqrt(3.0) / 2.0;
  // A bound on the work, not a search that runs on: an outline whose box holds more lattice
  // points than any footprint lattice could use is a degenerate outline or a typo in `edge`.
  const double candidates = ((hi.y() - lo.y()) / (s3 * h) + 3.0) * ((hi.x() - lo.x()) / h + 3.0);
  if (!(candidates <= kMaxCandidates))
    throw std::invalid_argument("the lattice would have " + std::to_string(candidates) +
                                " candidate points in the outline's box (edge " +
                                std::to_string(h) + "); at most 1e8 are searched");
  const int j0 = static_cast<int>(std::floor(lo.y() / (s3 * h))) - 1;
  const int j1 = static_cast<int>(std::ceil(hi.y() / (s3 * h))) + 1;
  std::vector<IJ> pts;
  for (int j = j0; j <= j1; ++j) {
    const int i0 = static_cast<int>(std::floor(lo.x() / h - 0.5 * j)) - 1;
    const int i1 = static_cast<int>(std::ceil(hi.x() / h - 0.5 * j)) + 1;
    for (int i = i0; i <= i1; ++i)
      if (const Eigen::Vector2d q = latticePoint({i, j}, h);
          inside(loops, q) || (margin > 0.0 && distanceToOutline(loops, q) <= margin))
        pts.push_back({i, j});
  }
  return pts;
}

// Vertices of triangles of the largest edge-connected group of triangles.
std::vector<IJ> largestPiece(const std::vector<IJ>& pts) {
  const Lattice L = Lattice::fromPoints(pts);
  const auto& T = L.triangles();
  if (T.empty()) return {};
  std::vector<int> parent(T.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> root = [&](int a) {
    return parent[a] == a ? a : parent[a] = root(parent[a]);
  };
  std::map<std::pair<int, int>, int> edgeTri;
  for (size_t t = 0; t < T.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const auto e = std::minmax(T[t][k], T[t][(k + 1) % 3]);
      const auto it = edgeTri.find(e);
      if (it == edgeTri.end())
        edgeTri[e] = static_cast<int>(t);
      else
        parent[root(static_cast<int>(t))] = root(it->second);
    }
  std::map<int, int> size;
  for (size_t t = 0; t < T.size(); ++t) ++size[root(static_cast<int>(t))];
  const int best = std::max_element(size.begin(), size.end(), [](auto& a, auto& b) {
                     return a.second < b.second;
                   })->first;
  std::vector<char> keep(L.numVertices(), 0);
  for (size_t t = 0; t < T.size(); ++t)
    if (root(static_cast<int>(t)) == best)
      for (int v : T[t]) keep[v] = 1;
  std::vector<IJ> out;
  for (int v = 0; v < L.numVertices(); ++v)
    if (keep[v]) out.push_back(L.ij(v));
  return out;
}

}  // namespace

PlaneFrame fitFrame(const std::vector<Eigen::Vector3d>& points) {
  PlaneFrame f;
  if (points.empty()) return f;
  const PcaFit p = fitPca(points);
  f.origin = p.mean;
  f.e3 = p.e3;
  if (f.e3.z() < 0.0) f.e3 = -f.e3;
  f.e1 = p.e1;
  f.e2 = f.e3.cross(f.e1);
  return f;
}

Eigen::Vector2d latticePoint(const IJ& p, double h) {
  return {h * (p.i + 0.5 * p.j), h * (std::sqrt(3.0) / 2.0) * p.j};
}

bool insideOutline(const std::vector<std::vector<Eigen::Vector2d>>& loops,
                   const Eigen::Vector2d& p) {
  return inside(loops, p);
}

Footprint footprintLattice(const std::vector<std::vector<Eigen::Vector2d>>& outline,
                           int targetVertices, double edge, double margin) {
  if (!(margin >= 0.0) || !std::isfinite(margin))
    throw std::invalid_argument("the footprint margin must be >= 0");
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  double area = 0.0;
  for (const auto& loop : outline) {
    for (const auto& p : loop) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    area += std::abs(signedArea(loop));
  }
  if (!(area > 0.0) || !std::isfinite(area))
    throw std::invalid_argument("the outline of the footprint encloses no area");
  // Seen along its best-fit plane the outline must enclose a real part of its box: a tube's two
  // rims, seen from the side, enclose almost nothing.
  const Eigen::Vector2d extent = hi - lo;
  if (area < 1e-3 * extent.x() * extent.y() || area < 1e-6 * extent.squaredNorm()) {
    std::ostringstream o;
    o.precision(3);
    o << "the outline of the footprint is degenerate: seen along its best-fit plane it encloses "
      << area / (extent.x() * extent.y()) << " of its bounding box";
    throw std::invalid_argument(o.str());
  }
  // Holes count negatively; the largest loop is the outer one.
  double outer = 0.0;
  for (const auto& loop : outline) outer = std::max(outer, std::abs(signedArea(loop)));
  area = std::max(2.0 * outer - area, 0.5 * outer);
  Footprint fp;
  std::vector<IJ> pts;
  if (edge > 0.0) {
    fp.edge = edge;
    pts = largestPiece(pointsInside(outline, edge, lo, hi, margin * edge));
  } else {
    if (targetVertices < 3) throw std::invalid_argument("footprint needs >= 3 vertices");
    // Density of a triangular lattice: 2/(√3 h²) vertices per unit area.
    double h = std::sqrt(2.0 * area / (std::sqrt(3.0) * targetVertices));
    if (margin > 0.0) {
      // The margin adds about perimeter·margin·h of area.
      double perimeter = 0.0;
      for (const auto& loop : outline)
        for (size_t a = 0, n = loop.size(), b = n - 1; a < n; b = a++)
          perimeter += (loop[a] - loop[b]).norm();
      for (int k = 0; k < 20; ++k)
        h = std::sqrt(2.0 * (area + perimeter * margin * h) / (std::sqrt(3.0) * targetVertices));
    }
    for (int attempt = 0; attempt < 40; ++attempt) {
      pts = largestPiece(pointsInside(outline, h, lo, hi, margin * h));
      if (static_cast<int>(pts.size()) >= targetVertices) break;
      const double ratio = pts.empty() ? 0.5 : static_cast<double>(pts.size()) / targetVertices;
      h *= std::min(0.995, std::sqrt(std::max(ratio, 0.25)));
    }
    if (static_cast<int>(pts.size()) < targetVertices)
      throw std::invalid_argument("could not fit the requested number of vertices");
    fp.edge = h;
  }
  if (pts.empty()) throw std::invalid_argument("no lattice triangle fits inside the outline");
  fp.lattice = Lattice::fromPoints(pts);
  for (const IJ& p : fp.lattice.ijs()) fp.planar.push_back(latticePoint(p, fp.edge));
  return fp;
}

}  // namespace hexweb::lattice
