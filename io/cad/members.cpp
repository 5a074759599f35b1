#include "io/cad/members.h"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <GCPnts_AbscissaPoint.hxx>
#include <Geom2dAPI_Interpolate.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_Circle.hxx>
#include <Geom2d_TrimmedCurve.hxx>
#include <GeomAPI.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <GeomAdaptor_Curve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <TColStd_HArray1OfReal.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TColgp_HArray1OfPnt2d.hxx>
#include <algorithm>
#include <cmath>
#include <gp_Pln.hxx>

#include "io/job.h"
#include "kernel/analysis/quality.h"
#include "kernel/lattice/plane_fit.h"

namespace hexweb::io::cad {

namespace {

constexpr double kPi = 3.14159265358979323846;

gp_Pnt toPnt(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

std::string memberName(const lattice::Polyline& pl) {
  std::string s = "L" + std::to_string(pl.family) + "(" + std::to_string(pl.index) + ")";
  if (pl.part > 0) s += "." + std::to_string(pl.part);
  return s;
}

bool has(const std::vector<std::string>& v, const char* s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// A unit vector perpendicular to n.
Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& n) {
  const Eigen::Vector3d a =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(a).normalized();
}

// Plane coordinates: origin on the plane, X along the member's chord where it has one.
gp_Ax3 planeFrame(const Eigen::Vector3d& origin, const Eigen::Vector3d& n,
                  const Eigen::Vector3d& chord) {
  Eigen::Vector3d x = chord - chord.dot(n) * n;
  x = x.norm() > 1e-12 * std::max(1.0, chord.norm()) ? x.normalized() : anyPerpendicular(n);
  return gp_Ax3(toPnt(origin), gp_Dir(n.x(), n.y(), n.z()), gp_Dir(x.x(), x.y(), x.z()));
}

gp_Pnt2d toPlane(const gp_Ax3& ax, const Eigen::Vector3d& p) {
  const gp_XYZ d = toPnt(p).XYZ() - ax.Location().XYZ();
  return {d.Dot(ax.XDirection().XYZ()), d.Dot(ax.YDirection().XYZ())};
}

// Chord-length parameters of the points (closed: one more, for the closing span).
template <class P, class Dist>
std::vector<double> chordParams(const std::vector<P>& pts, bool closed, Dist dist) {
  std::vector<double> t{0.0};
  for (size_t k = 1; k < pts.size(); ++k) t.push_back(t.back() + dist(pts[k - 1], pts[k]));
  if (closed) t.push_back(t.back() + dist(pts.back(), pts.front()));
  return t;
}

void buildPlanarSpline(Member& m, const std::vector<Eigen::Vector3d>& pts,
                       const lattice::Plane& plane) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  const Eigen::Vector3d origin = mean - (plane.n.dot(mean) - plane.d) * plane.n;
  const gp_Ax3 ax = planeFrame(origin, plane.n, pts.back() - pts.front());
  std::vector<gp_Pnt2d> q;
  for (const auto& p : pts) {
    q.push_back(toPlane(ax, p));
    m.planeDeviation = std::max(m.planeDeviation, std::abs(plane.n.dot(p) - plane.d));
  }
  const std::vector<double> t =
      chordParams(q, m.closed, [](const gp_Pnt2d& a, const gp_Pnt2d& b) { return a.Distance(b); });
  Handle(TColgp_HArray1OfPnt2d) P = new TColgp_HArray1OfPnt2d(1, static_cast<int>(q.size()));
  for (size_t k = 0; k < q.size(); ++k) P->SetValue(static_cast<int>(k) + 1, q[k]);
  Handle(TColStd_HArray1OfReal) T = new TColStd_HArray1OfReal(1, static_cast<int>(t.size()));
  for (size_t k = 0; k < t.size(); ++k) T->SetValue(static_cast<int>(k) + 1, t[k]);
  Geom2dAPI_Interpolate interp(P, T, m.closed, 1e-12 * std::max(1.0, t.back()));
  interp.Perform();
  if (!interp.IsDone()) throw std::runtime_error("cannot interpolate member " + m.name);
  m.kind = MemberKind::PlanarSpline;
  m.plane = ax;
  m.curve2d = interp.Curve();
  m.curve = GeomAPI::To3d(m.curve2d, gp_Pln(ax));
  m.params.assign(t.begin(), t.begin() + static_cast<long>(q.size()));
}

void buildArc(Member& m, const std::vector<Eigen::Vector3d>& pts, const lattice::Circle& c) {
  Eigen::Vector3d n = c.axis.normalized();
  const auto angles = [&](const gp_Ax3& ax) {
    std::vector<double> a;
    for (const auto& p : pts) {
      const gp_Pnt2d q = toPlane(ax, p);
      double t = std::atan2(q.Y(), q.X());
      // Unwrap: consecutive vertices are less than half a turn apart. One remainder, not a
      // loop adding turns (which would not end for a far-off or non-finite angle).
      if (!a.empty()) t = a.back() + std::remainder(t - a.back(), 2 * kPi);
      a.push_back(t);
    }
    return a;
  };
  gp_Ax3 ax = planeFrame(c.center, n, pts.front() - c.center);
  std::vector<double> a = angles(ax);
  if (a.back() < a.front()) {  // run the circle along the member
    n = -n;
    ax = planeFrame(c.center, n, pts.front() - c.center);
    a = angles(ax);
  }
  for (const auto& p : pts) {
    const Eigen::Vector3d d = p - c.center;
    const double h = d.dot(n);
    const double r = (d - h * n).norm();
    m.planeDeviation = std::max(m.planeDeviation, std::hypot(h, r - c.radius));
  }
  Handle(Geom2d_Circle) circle =
      new Geom2d_Circle(gp_Ax22d(gp_Pnt2d(0, 0), gp_Dir2d(1, 0), gp_Dir2d(0, 1)), c.radius);
  if (m.closed) {
    m.curve2d = circle;
    for (double& t : a) t -= a.front();
  } else {
    m.curve2d = new Geom2d_TrimmedCurve(circle, a.front(), a.back());
  }
  m.kind = MemberKind::Arc;
  m.plane = ax;
  m.circle = c;
  m.circle->axis = n;
  m.curve = GeomAPI::To3d(m.curve2d, gp_Pln(ax));
  m.params = a;
}

void buildSpline(Member& m, const std::vector<Eigen::Vector3d>& pts) {
  const std::vector<double> t = chordParams(
      pts, m.closed,
      [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm(); });
  Handle(TColgp_HArray1OfPnt) P = new TColgp_HArray1OfPnt(1, static_cast<int>(pts.size()));
  for (size_t k = 0; k < pts.size(); ++k) P->SetValue(static_cast<int>(k) + 1, toPnt(pts[k]));
  Handle(TColStd_HArray1OfReal) T = new TColStd_HArray1OfReal(1, static_cast<int>(t.size()));
  for (size_t k = 0; k < t.size(); ++k) T->SetValue(static_cast<int>(k) + 1, t[k]);
  GeomAPI_Interpolate interp(P, T, m.closed, 1e-12 * std::max(1.0, t.back()));
  interp.Perform();
  if (!interp.IsDone()) throw std::runtime_error("cannot interpolate member " + m.name);
  m.kind = MemberKind::Spline;
  m.curve = interp.Curve();
  m.params.assign(t.begin(), t.begin() + static_cast<long>(pts.size()));
}

Member buildMember(const lattice::Web& web, int r, size_t k) {
  const lattice::Lattice& L = web.lattice;
  const auto& polys = L.polylines(r);
  const lattice::Polyline& pl = polys[k];
  Member m;
  m.name = memberName(pl);
  m.family = r;
  m.index = pl.index;
  m.part = pl.part;
  m.closed = pl.closed;
  m.vertices = pl.vertices;
  if (m.closed && m.vertices.size() > 1 && m.vertices.front() == m.vertices.back())
    m.vertices.pop_back();
  const lattice::PolylineInfo* info = k < web.info[r - 1].size() ? &web.info[r - 1][k] : nullptr;
  if (info) m.properties = info->properties;
  std::vector<Eigen::Vector3d> pts;
  for (int v : m.vertices) pts.push_back(web.V.row(v).transpose());
  if (m.closed && pts.size() < 3) m.closed = false;
  if (info && info->circle && info->circle->radius > 0 && std::isfinite(info->circle->radius) &&
      pts.size() >= 2) {
    buildArc(m, pts, *info->circle);
  } else if (info && info->plane) {
    buildPlanarSpline(m, pts, *info->plane);
  } else if (has(m.properties, "planar") || has(m.properties, "horizontal") ||
             has(m.properties, "vertical") || has(m.properties, "circular")) {
    lattice::Plane p = lattice::fitPlane(pts);
    if (has(m.properties, "horizontal")) {
      p.n = Eigen::Vector3d::UnitZ();
      p.d = 0;
      for (const auto& q : pts) p.d += q.z() / static_cast<double>(pts.size());
    }
    if (pts.size() >= 3)
      buildPlanarSpline(m, pts, p);
    else
      buildSpline(m, pts);
  } else {
    buildSpline(m, pts);
  }
  // Stations: arc length of consecutive spans (monotone by construction).
  GeomAdaptor_Curve ad(m.curve);
  m.stations.assign(m.params.size(), 0.0);
  for (size_t q = 1; q < m.params.size(); ++q)
    m.stations[q] =
        m.stations[q - 1] + GCPnts_AbscissaPoint::Length(ad, m.params[q - 1], m.params[q]);
  m.length = GCPnts_AbscissaPoint::Length(ad);
  for (size_t q = 0; q < m.vertices.size(); ++q) {
    const int v = m.vertices[q];
    const bool end = !m.closed && (q == 0 || q + 1 == m.vertices.size());
    if (!end && L.isInterior(v))
      m.maxKappaG = std::max(m.maxKappaG, analysis::geodesicCurvature(L, web.V, v, r));
  }
  return m;
}

}  // namespace

Eigen::MatrixX3d vertexNormals(const lattice::Web& web) {
  const int n = web.lattice.numVertices();
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(n, 3);
  for (const auto& t : web.lattice.triangles()) {
    const Eigen::Vector3d a = web.V.row(t[0]), b = web.V.row(t[1]), c = web.V.row(t[2]);
    const Eigen::RowVector3d fn = (b - a).cross(c - a).transpose();  // length = 2 area
    for (int v : t) N.row(v) += fn;
  }
  const Eigen::RowVector3d centroid = web.V.colwise().mean();
  double side = 0.0;
  for (int v = 0; v < n; ++v) {
    const double len = N.row(v).norm();
    N.row(v) = len > 0 ? Eigen::RowVector3d(N.row(v) / len) : Eigen::RowVector3d(0, 0, 1);
    side += N.row(v).dot(web.V.row(v) - centroid);
  }
  if (side < 0) N = -N;
  return N;
}

MemberSet buildMembers(const lattice::Web& web, const ExportOptions& options) {
  const lattice::Lattice& L = web.lattice;
  MemberSet set;
  if (L.numVertices() == 0)
    throw InputError(options.file + ": expected a web with vertices, got an empty one");
  set.bboxDiagonal = (web.V.colwise().maxCoeff() - web.V.colwise().minCoeff()).norm();
  set.normals = vertexNormals(web);
  int total = 0;
  std::vector<std::pair<int, size_t>> kept;  // (family, polyline index)
  for (int r = 1; r <= 3; ++r)
    for (size_t k = 0; k < L.polylines(r).size(); ++k) {
      ++total;
      if (!options.trihex || options.trihex->keeps(r, L.polylines(r)[k].index))
        kept.emplace_back(r, k);
    }
  set.members.resize(kept.size());
  tbb::parallel_for(size_t(0), kept.size(), [&](size_t q) {
    set.members[q] = buildMember(web, kept[q].first, kept[q].second);
  });
  if (set.members.empty())
    throw InputError(options.file +
                     ": export.trihex: expected a selection that keeps at least one polyline, "
                     "got one that keeps none of the web's " +
                     std::to_string(total));
  // Nodes: vertices on two or more members.
  std::vector<std::vector<std::pair<int, int>>> at(L.numVertices());  // (member, position)
  for (size_t m = 0; m < set.members.size(); ++m)
    for (size_t q = 0; q < set.members[m].vertices.size(); ++q)
      at[set.members[m].vertices[q]].emplace_back(static_cast<int>(m), static_cast<int>(q));
  std::vector<int> nodeOf(L.numVertices(), -1);
  for (int v = 0; v < L.numVertices(); ++v) {
    if (at[v].size() < 2) continue;
    Node nd;
    nd.vertex = v;
    nd.point = web.V.row(v).transpose();
    for (const auto& [m, q] : at[v]) nd.members.emplace_back(m, set.members[m].stations[q]);
    nodeOf[v] = static_cast<int>(set.nodes.size());
    set.nodes.push_back(std::move(nd));
  }
  for (Member& m : set.members)
    for (int v : m.vertices)
      if (nodeOf[v] >= 0) m.nodes.push_back(nodeOf[v]);
  return set;
}

}  // namespace hexweb::io::cad
