#include "io/cad/profiles.h"

#include <tbb/parallel_for.h>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepGProp.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <Eigen/Eigenvalues>
#include <GProp_GProps.hxx>
#include <Geom2dAPI_Interpolate.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_Circle.hxx>
#include <Geom2d_TrimmedCurve.hxx>
#include <GeomAPI.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <GeomFill.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_Surface.hxx>
#include <Precision.hxx>
#include <ShapeFix_Face.hxx>
#include <TColStd_HArray1OfReal.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TColgp_HArray1OfPnt2d.hxx>
#include <TopExp.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>
#include <algorithm>
#include <cmath>
#include <gp.hxx>
#include <gp_Circ2d.hxx>
#include <gp_Pln.hxx>
#include <sstream>

#include "io/job.h"

namespace hexweb::io::cad {

namespace {

Handle(TColStd_HArray1OfReal) toArray(const std::vector<double>& v) {
  Handle(TColStd_HArray1OfReal) a = new TColStd_HArray1OfReal(1, static_cast<int>(v.size()));
  for (size_t k = 0; k < v.size(); ++k) a->SetValue(static_cast<int>(k) + 1, v[k]);
  return a;
}

Handle(Geom2d_BSplineCurve)
    interpolate2d(const std::vector<gp_Pnt2d>& pts, const std::vector<double>& t, bool periodic) {
  Handle(TColgp_HArray1OfPnt2d) P = new TColgp_HArray1OfPnt2d(1, static_cast<int>(pts.size()));
  for (size_t k = 0; k < pts.size(); ++k) P->SetValue(static_cast<int>(k) + 1, pts[k]);
  Geom2dAPI_Interpolate interp(P, toArray(t), periodic, 1e-14 * std::max(1.0, std::abs(t.back())));
  interp.Perform();
  if (!interp.IsDone()) throw std::runtime_error("cannot interpolate a profile curve");
  return interp.Curve();
}

Handle(Geom_BSplineCurve)
    interpolate3d(const std::vector<gp_Pnt>& pts, const std::vector<double>& t, bool periodic) {
  Handle(TColgp_HArray1OfPnt) P = new TColgp_HArray1OfPnt(1, static_cast<int>(pts.size()));
  for (size_t k = 0; k < pts.size(); ++k) P->SetValue(static_cast<int>(k) + 1, pts[k]);
  GeomAPI_Interpolate interp(P, toArray(t), periodic, 1e-14 * std::max(1.0, std::abs(t.back())));
  interp.Perform();
  if (!interp.IsDone()) throw std::runtime_error("cannot interpolate a strip edge");
  return interp.Curve();
}

// A 2D curve in the XY plane as a 3D edge (poles keep z = 0 exactly).
TopoDS_Edge flatEdge(const Handle(Geom2d_Curve) & c) {
  return BRepBuilderAPI_MakeEdge(GeomAPI::To3d(c, gp_Pln(gp::XOY()))).Edge();
}

gp_Vec2d leftNormal(const Handle(Geom2d_Curve) & c, double t, gp_Pnt2d& p, double& kappa) {
  gp_Vec2d d1, d2;
  c->D2(t, p, d1, d2);
  const double s = d1.Magnitude();
  kappa = (d1.X() * d2.Y() - d1.Y() * d2.X()) / (s * s * s);  // signed, > 0 turning left
  return gp_Vec2d(-d1.Y() / s, d1.X() / s);
}

// Planar face in XY bounded by `outer`, counterclockwise about +Z.
TopoDS_Face makeFlatFace(const TopoDS_Wire& outer) {
  BRepBuilderAPI_MakeFace mf(gp_Pln(gp::XOY()), outer, true);
  if (!mf.IsDone()) throw std::runtime_error("cannot make a profile face");
  return mf.Face();
}

// Planar ring in XY between two closed wires of either orientation (ShapeFix orients them).
TopoDS_Face makeFlatFace(const TopoDS_Wire& outer, const TopoDS_Wire& inner) {
  BRepBuilderAPI_MakeFace mf(gp_Pln(gp::XOY()), outer, true);
  mf.Add(inner);
  if (!mf.IsDone()) throw std::runtime_error("cannot make a profile face");
  ShapeFix_Face fix(mf.Face());
  fix.FixOrientation();
  fix.Perform();
  return fix.Face();
}

double signedArea(const std::vector<gp_Pnt2d>& q) {
  double a = 0;
  for (size_t k = 0; k < q.size(); ++k) {
    const gp_Pnt2d& p = q[k];
    const gp_Pnt2d& n = q[(k + 1) % q.size()];
    a += p.X() * n.Y() - n.X() * p.Y();
  }
  return a / 2;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

Rib buildRib(const MemberSet& set, int mi, const ProfileOptions& opt, const std::string& file) {
  const Member& m = set.members[mi];
  const gp_Ax3& ax = *m.plane;
  const Handle(Geom2d_Curve)& c = m.curve2d;
  // Side: the inside of the surface is -normal; project it into the plane.
  double vote = 0;
  std::vector<gp_Pnt2d> verts2d;
  for (size_t k = 0; k < m.vertices.size(); ++k) {
    const Eigen::Vector3d w = -set.normals.row(m.vertices[k]).transpose();
    const gp_Vec2d w2(
        w.dot(Eigen::Vector3d(ax.XDirection().X(), ax.XDirection().Y(), ax.XDirection().Z())),
        w.dot(Eigen::Vector3d(ax.YDirection().X(), ax.YDirection().Y(), ax.YDirection().Z())));
    gp_Pnt2d p;
    double kappa;
    vote += leftNormal(c, m.params[k], p, kappa).Dot(w2);
    verts2d.push_back(p);
  }
  Rib rib;
  rib.member = mi;
  rib.name = "rib " + m.name;
  rib.plane = ax;
  rib.side = vote >= 0 ? 1 : -1;
  const double off = rib.side * opt.depth;
  const auto depthError = [&](double radius) {
    throw InputError(file +
                     ": export.profiles.depth: expected less than 0.9 x the radius of "
                     "curvature toward the inside of " +
                     m.name + " (" + fmt(radius) + "), got " + fmt(opt.depth));
  };

  Handle(Geom2d_Curve) inner;
  Handle(Geom2d_Curve) basis = c;
  if (auto tc = Handle(Geom2d_TrimmedCurve)::DownCast(c)) basis = tc->BasisCurve();
  if (auto circ = Handle(Geom2d_Circle)::DownCast(basis)) {
    // Concentric circle: the exact offset of an arc. The left normal of the (counterclockwise)
    // circle points to its centre.
    const double r = circ->Radius() - off;
    if (off > 0 && opt.depth >= 0.9 * circ->Radius()) depthError(circ->Radius());
    Handle(Geom2d_Circle) ic = new Geom2d_Circle(circ->Circ2d().Axis(), r);
    inner = m.closed ? Handle(Geom2d_Curve)(ic)
                     : Handle(Geom2d_Curve)(
                           new Geom2d_TrimmedCurve(ic, c->FirstParameter(), c->LastParameter()));
  } else {
    // Offset points at the vertices, interpolated at the same parameters (the curvature check
    // below also looks between them).
    const int sub = 1;
    std::vector<double> t;
    const size_t n = m.params.size();
    const size_t spans = m.closed ? n : n - 1;
    for (size_t k = 0; k < spans; ++k) {
      const double a = m.params[k];
      const double b = k + 1 < n ? m.params[k + 1] : c->LastParameter();
      for (int s = 0; s < sub; ++s) t.push_back(a + (b - a) * s / sub);
    }
    t.push_back(c->LastParameter());
    std::vector<gp_Pnt2d> q;
    double maxBend = 0;  // max of depth x curvature toward the offset side
    for (size_t k = 0; k < (m.closed ? t.size() - 1 : t.size()); ++k) {
      gp_Pnt2d p;
      double kappa;
      const gp_Vec2d nu = leftNormal(c, t[k], p, kappa);
      maxBend = std::max(maxBend, rib.side * kappa);
      q.emplace_back(p.XY() + off * nu.XY());
    }
    // Curvature between the samples as well.
    for (size_t k = 0; k + 1 < t.size(); ++k) {
      gp_Pnt2d p;
      double kappa;
      leftNormal(c, 0.5 * (t[k] + t[k + 1]), p, kappa);
      maxBend = std::max(maxBend, rib.side * kappa);
    }
    if (maxBend * opt.depth >= 0.9) depthError(1.0 / maxBend);
    inner = interpolate2d(q, t, m.closed);
  }

  // The flat profile (plane coordinates), then placed into the member's plane.
  TopoDS_Face flat;
  if (m.closed) {
    const TopoDS_Wire w1 = BRepBuilderAPI_MakeWire(flatEdge(c)).Wire();
    const TopoDS_Wire w2 = BRepBuilderAPI_MakeWire(flatEdge(inner)).Wire();
    // The curve encloses the offset when the offset lies on the side the curve turns to.
    const bool curveOuter = (signedArea(verts2d) > 0) == (rib.side > 0);
    flat = curveOuter ? makeFlatFace(w1, w2) : makeFlatFace(w2, w1);
  } else {
    const TopoDS_Edge e0 = flatEdge(c);
    const TopoDS_Edge e2 = flatEdge(inner);
    TopoDS_Vertex a0, a1, b0, b1;
    TopExp::Vertices(e0, a0, a1);
    TopExp::Vertices(e2, b0, b1);
    // Square ends: the end segments run along the curve's normal.
    const TopoDS_Edge e1 = BRepBuilderAPI_MakeEdge(a1, b1).Edge();
    const TopoDS_Edge e3 = BRepBuilderAPI_MakeEdge(b0, a0).Edge();
    BRepBuilderAPI_MakeWire mw;
    mw.Add(e0);
    mw.Add(e1);
    mw.Add(TopoDS::Edge(e2.Reversed()));
    mw.Add(e3);
    if (!mw.IsDone()) throw std::runtime_error("cannot close the rib outline of " + m.name);
    // Counterclockwise when the offset lies on the left of the curve.
    flat = makeFlatFace(rib.side > 0 ? mw.Wire() : TopoDS::Wire(mw.Wire().Reversed()));
  }
  rib.flat = flat;
  rib.inner = inner;
  gp_Trsf place;
  place.SetDisplacement(gp::XOY(), ax);
  rib.face = TopoDS::Face(BRepBuilderAPI_Transform(flat, place, true).Shape());
  // Plate centred on the plane.
  const gp_Vec n(ax.Direction());
  gp_Trsf down;
  down.SetTranslation(n * (-0.5 * opt.thickness));
  const TopoDS_Shape base = BRepBuilderAPI_Transform(rib.face, down, true).Shape();
  BRepPrimAPI_MakePrism prism(base, n * opt.thickness, true);
  rib.solid = prism.Shape();
  GProp_GProps g;
  BRepGProp::SurfaceProperties(rib.flat, g);
  rib.area = g.Mass();
  return rib;
}

// Places c at distance ra from a and rb from b, on the side given by sign (+1: left of a->b).
Eigen::Vector2d placePoint(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double ra, double rb,
                           double sign) {
  const Eigen::Vector2d ab = b - a;
  const double d = ab.norm();
  const Eigen::Vector2d e = ab / d;
  const double x = (ra * ra - rb * rb + d * d) / (2 * d);
  const double y = std::sqrt(std::max(0.0, ra * ra - x * x));
  return a + x * e + sign * y * Eigen::Vector2d(-e.y(), e.x());
}

double sideOf(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  const Eigen::Vector2d u = b - a, v = p - a;
  return u.x() * v.y() - u.y() * v.x() >= 0 ? 1.0 : -1.0;
}

Strip buildStrip(const MemberSet& set, int mi, const StripOptions& opt) {
  const Member& m = set.members[mi];
  const double h = 0.5 * opt.height;
  std::vector<gp_Pnt> lo, hi;
  for (size_t k = 0; k < m.vertices.size(); ++k) {
    gp_Pnt p;
    gp_Vec d1;
    m.curve->D1(m.params[k], p, d1);
    const Eigen::Vector3d T = Eigen::Vector3d(d1.X(), d1.Y(), d1.Z()).normalized();
    const Eigen::Vector3d N = set.normals.row(m.vertices[k]).transpose();
    const Eigen::Vector3d u = N.cross(T).normalized();
    lo.emplace_back(p.XYZ() - h * gp_XYZ(u.x(), u.y(), u.z()));
    hi.emplace_back(p.XYZ() + h * gp_XYZ(u.x(), u.y(), u.z()));
  }
  std::vector<double> t = m.params;
  if (m.closed) t.push_back(m.curve->LastParameter());
  const Handle(Geom_BSplineCurve) cl = interpolate3d(lo, t, m.closed);
  const Handle(Geom_BSplineCurve) ch = interpolate3d(hi, t, m.closed);
  Strip s;
  s.member = mi;
  s.name = "strip " + m.name;
  const Handle(Geom_Surface) ruled = GeomFill::Surface(cl, ch);
  BRepBuilderAPI_MakeFace mf(ruled, Precision::Confusion());
  if (!mf.IsDone()) throw std::runtime_error("cannot make the strip of " + m.name);
  s.face = mf.Face();

  // Development: the triangle strip between the two edges laid flat triangle by triangle
  // (edge lengths kept), 4 samples per span.
  const int sub = 4;
  std::vector<double> ts;
  for (size_t k = 0; k + 1 < t.size(); ++k)
    for (int q = 0; q < sub; ++q) ts.push_back(t[k] + (t[k + 1] - t[k]) * q / sub);
  ts.push_back(t.back());
  const auto E = [](const gp_Pnt& p) { return Eigen::Vector3d(p.X(), p.Y(), p.Z()); };
  std::vector<Eigen::Vector3d> B, Tp;
  for (double x : ts) {
    B.push_back(E(cl->Value(x)));
    Tp.push_back(E(ch->Value(x)));
  }
  std::vector<Eigen::Vector2d> b2(ts.size()), t2(ts.size());
  b2[0] = {0, 0};
  t2[0] = {0, (Tp[0] - B[0]).norm()};
  for (size_t i = 0; i + 1 < ts.size(); ++i) {
    // Triangle (B_i, T_i, B_i+1), across edge B_i T_i from the previous apex (first: +X).
    const double sb = i == 0 ? -1.0 : -sideOf(b2[i], t2[i], t2[i - 1]);
    b2[i + 1] = placePoint(b2[i], t2[i], (B[i + 1] - B[i]).norm(), (B[i + 1] - Tp[i]).norm(), sb);
    // Triangle (T_i, B_i+1, T_i+1), across edge T_i B_i+1 from B_i.
    const double st = -sideOf(t2[i], b2[i + 1], b2[i]);
    t2[i + 1] =
        placePoint(t2[i], b2[i + 1], (Tp[i + 1] - Tp[i]).norm(), (Tp[i + 1] - B[i + 1]).norm(), st);
  }
  std::vector<Eigen::Vector2d> mid(ts.size());
  for (size_t i = 0; i < ts.size(); ++i) mid[i] = 0.5 * (b2[i] + t2[i]);
  for (size_t i = 1; i < mid.size(); ++i) s.developedLength += (mid[i] - mid[i - 1]).norm();
  Eigen::Vector2d o = mid.front(), dir = mid.back() - mid.front();
  if (m.closed || dir.norm() < 1e-12 * std::max(1.0, s.developedLength)) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : mid) mean += p;
    mean /= static_cast<double>(mid.size());
    Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
    for (const auto& p : mid) C += (p - mean) * (p - mean).transpose();
    o = mean;
    dir = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(C).eigenvectors().col(1);
  }
  dir.normalize();
  for (const auto& p : mid) {
    const Eigen::Vector2d d = p - o;
    s.straightnessError =
        std::max(s.straightnessError, std::abs(d.x() * dir.y() - d.y() * dir.x()));
  }
  // The developed face, always open (cut at the seam of a closed member).
  std::vector<gp_Pnt2d> pb, pt;
  for (size_t i = 0; i < ts.size(); ++i) {
    pb.emplace_back(b2[i].x(), b2[i].y());
    pt.emplace_back(t2[i].x(), t2[i].y());
  }
  const TopoDS_Edge eb = flatEdge(interpolate2d(pb, ts, false));
  const TopoDS_Edge et = flatEdge(interpolate2d(pt, ts, false));
  TopoDS_Vertex b0, b1, t0, t1;
  TopExp::Vertices(eb, b0, b1);
  TopExp::Vertices(et, t0, t1);
  BRepBuilderAPI_MakeWire mw;
  mw.Add(eb);
  mw.Add(BRepBuilderAPI_MakeEdge(b1, t1).Edge());
  mw.Add(TopoDS::Edge(et.Reversed()));
  mw.Add(BRepBuilderAPI_MakeEdge(t0, b0).Edge());
  if (!mw.IsDone()) throw std::runtime_error("cannot close the developed strip of " + m.name);
  s.developed = makeFlatFace(mw.Wire());  // bottom along +X, top above it: counterclockwise
  return s;
}

}  // namespace

std::vector<Rib> buildRibs(const MemberSet& set, const ProfileOptions& options,
                           const std::string& file) {
  std::vector<int> planar;
  for (size_t m = 0; m < set.members.size(); ++m)
    if (set.members[m].isPlanar()) planar.push_back(static_cast<int>(m));
  std::vector<Rib> ribs(planar.size());
  tbb::parallel_for(size_t(0), planar.size(),
                    [&](size_t k) { ribs[k] = buildRib(set, planar[k], options, file); });
  return ribs;
}

std::vector<Strip> buildStrips(const MemberSet& set, const StripOptions& options) {
  std::vector<int> geodesic;
  for (size_t m = 0; m < set.members.size(); ++m) {
    const Member& mb = set.members[m];
    if (!mb.isPlanar() &&
        std::find(mb.properties.begin(), mb.properties.end(), "geodesic") != mb.properties.end())
      geodesic.push_back(static_cast<int>(m));
  }
  std::vector<Strip> strips(geodesic.size());
  tbb::parallel_for(size_t(0), geodesic.size(),
                    [&](size_t k) { strips[k] = buildStrip(set, geodesic[k], options); });
  return strips;
}

}  // namespace hexweb::io::cad
