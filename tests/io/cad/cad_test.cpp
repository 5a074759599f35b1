// io/cad: exact members, ribs, strips, nodes, tri-hex, STEP/IGES/layout/cut list (issue 5).
#include <gtest/gtest.h>

#include <BRepAdaptor_Curve.hxx>
#include <BRepBndLib.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GCPnts_AbscissaPoint.hxx>
#include <GProp_GProps.hxx>
#include <GeomAdaptor_Curve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_Circle.hxx>
#include <Geom_Plane.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESCAFControl_Reader.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESData_IGESEntity.hxx>
#include <IGESData_IGESModel.hxx>
#include <Interface_Static.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <TDF_ChildIterator.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "io/cad/export.h"
#include "io/job.h"
#include "io/output_dir.h"
#include "tests/io/cad/test_webs.h"
#include "tests/io/temp_dir.h"

namespace hexweb::io::cad {
namespace {

using io::testing::TempDir;
using testing::cylinderWeb;
using testing::heightFieldWeb;
using testing::heightFieldX;
using testing::heightFieldXX;
using testing::heightFieldY;

ExportOptions opts(bool profiles = true, bool strips = false) {
  ExportOptions o;
  o.step = o.iges = o.cutlist = true;
  if (profiles) o.profiles = ProfileOptions{0.05, 0.01};
  if (strips) o.strips = StripOptions{0.04};
  o.file = "job.json";
  return o;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool valid(const TopoDS_Shape& s) { return BRepCheck_Analyzer(s).IsValid(); }

double volume(const TopoDS_Shape& s) {
  GProp_GProps g;
  BRepGProp::VolumeProperties(s, g);
  return g.Mass();
}

int count(const TopoDS_Shape& s, TopAbs_ShapeEnum what, TopAbs_ShapeEnum avoid = TopAbs_SHAPE) {
  int n = 0;
  for (TopExp_Explorer e(s, what, avoid); e.More(); e.Next()) ++n;
  return n;
}

// Distance of a point to the member's plane.
double planeDistance(const gp_Ax3& ax, const gp_Pnt& p) {
  return std::abs(gp_Vec(ax.Location(), p).Dot(gp_Vec(ax.Direction())));
}

// Max distance to the plane of the poles (B-spline) or end points (lines) of all edges.
double maxEdgeDistance(const TopoDS_Shape& s, const gp_Ax3& ax) {
  double m = 0;
  for (TopExp_Explorer e(s, TopAbs_EDGE); e.More(); e.Next()) {
    double a, b;
    const Handle(Geom_Curve) c = BRep_Tool::Curve(TopoDS::Edge(e.Current()), a, b);
    if (c.IsNull()) continue;
    const TopLoc_Location& loc = e.Current().Location();
    if (auto bs = Handle(Geom_BSplineCurve)::DownCast(c)) {
      for (int k = 1; k <= bs->NbPoles(); ++k)
        m = std::max(m, planeDistance(ax, bs->Pole(k).Transformed(loc.Transformation())));
    } else {
      m = std::max(m, planeDistance(ax, c->Value(a).Transformed(loc.Transformation())));
      m = std::max(m, planeDistance(ax, c->Value(b).Transformed(loc.Transformation())));
    }
  }
  return m;
}

TEST(CadOptions, ParsesEveryKey) {
  const auto j = nlohmann::json::parse(R"({"step": true, "iges": true, "layout": true,
      "cutlist": true, "profiles": {"depth": 0.1, "thickness": 0.02}, "strips": {"height": 0.03},
      "sheet": {"width": 2.5, "height": 1.25, "margin": 0.02},
      "trihex": {"every": 3, "offsets": [0, 1, 2]}})");
  const ExportOptions o = parseExportOptions(j, "job.json");
  EXPECT_TRUE(o.step && o.iges && o.layout && o.cutlist);
  EXPECT_DOUBLE_EQ(o.profiles->depth, 0.1);
  EXPECT_DOUBLE_EQ(o.profiles->thickness, 0.02);
  EXPECT_DOUBLE_EQ(o.strips->height, 0.03);
  EXPECT_DOUBLE_EQ(o.sheet.width, 2.5);
  EXPECT_EQ(o.trihex->every, 3);
  EXPECT_EQ(o.trihex->offsets[2], 2);
  const ExportOptions k =
      parseExportOptions(nlohmann::json::parse(R"({"trihex": {"keep": {"1": [0, 4]}}})"), "j");
  EXPECT_TRUE(k.trihex->keeps(1, 4));
  EXPECT_FALSE(k.trihex->keeps(1, 2));
  EXPECT_FALSE(k.trihex->keeps(2, 0));
  EXPECT_TRUE(parseExportOptions(nlohmann::json::parse(R"({"trihex": true})"), "j").trihex);
  EXPECT_FALSE(parseExportOptions(nlohmann::json::parse(R"({"trihex": false})"), "j").trihex);
}

TEST(CadOptions, BadValuesNameFileAndField) {
  const auto err = [](const char* text) {
    return errorOf([&] { parseExportOptions(nlohmann::json::parse(text), "job.json"); });
  };
  EXPECT_EQ(err(R"({"profiles": {"depth": -1}})"),
            "job.json: export.profiles.depth: expected > 0, got -1");
  EXPECT_EQ(err(R"({"profiles": {"thickness": 0}})"),
            "job.json: export.profiles.thickness: expected > 0, got 0");
  EXPECT_NE(err(R"({"strips": {"height": "a"}})").find("export.strips.height"), std::string::npos);
  EXPECT_NE(err(R"({"sheet": {"width": 1}})").find("export.sheet"), std::string::npos);
  EXPECT_NE(
      err(R"({"trihex": {"every": 2, "offsets": [0, 0, 2]}})").find("export.trihex.offsets[2]"),
      std::string::npos);
  EXPECT_NE(err(R"({"layout": true})").find("export:"), std::string::npos);
  EXPECT_NE(err(R"({"profile": {}})").find("profile"), std::string::npos);
  EXPECT_NE(err(R"({"trihex": {"keep": {"4": []}}})").find("export.trihex.keep"),
            std::string::npos);
}

TEST(CadMembers, PlanarMembersAreExactlyPlanarAndInterpolate) {
  const lattice::Web web = heightFieldWeb(10);
  const CadExport cad = buildExport(web, opts());
  ASSERT_EQ(cad.set.members.size(), 10u + 10u + 17u);  // L3 of one vertex are no polylines
  const double diag = cad.set.bboxDiagonal;
  for (const Member& m : cad.set.members) {
    ASSERT_EQ(m.kind, MemberKind::PlanarSpline) << m.name;
    const auto bs = Handle(Geom_BSplineCurve)::DownCast(m.curve);
    ASSERT_FALSE(bs.IsNull());
    for (int k = 1; k <= bs->NbPoles(); ++k)
      EXPECT_LE(planeDistance(*m.plane, bs->Pole(k)), 1e-9 * diag) << m.name;
    for (size_t k = 0; k < m.vertices.size(); ++k) {
      const gp_Pnt p = m.curve->Value(m.params[k]);
      const Eigen::Vector3d v = web.V.row(m.vertices[k]);
      EXPECT_LE((Eigen::Vector3d(p.X(), p.Y(), p.Z()) - v).norm(), 1e-9 * diag) << m.name;
    }
    // Length is OCCT's and stations are strictly increasing up to it.
    EXPECT_NEAR(m.length, GCPnts_AbscissaPoint::Length(GeomAdaptor_Curve(m.curve)), 1e-12);
    for (size_t k = 1; k < m.stations.size(); ++k) EXPECT_GT(m.stations[k], m.stations[k - 1]);
    EXPECT_NEAR(m.stations.back(), m.length, 1e-9 * m.length);
  }
}

TEST(CadMembers, NodesCarryStationsOfEveryMember) {
  const CadExport cad = buildExport(heightFieldWeb(8), opts(false));
  EXPECT_EQ(cad.set.nodes.size(), 64u);  // every vertex is on 2 or 3 lines
  for (const Node& n : cad.set.nodes) {
    EXPECT_GE(n.members.size(), 2u);
    for (const auto& [m, s] : n.members) {
      const Member& mb = cad.set.members[m];
      const auto it = std::find(mb.vertices.begin(), mb.vertices.end(), n.vertex);
      ASSERT_NE(it, mb.vertices.end());
      EXPECT_DOUBLE_EQ(s, mb.stations[it - mb.vertices.begin()]);
    }
  }
  for (const Member& m : cad.set.members)
    for (size_t k = 1; k < m.nodes.size(); ++k) {
      const auto station = [&](int nd) {
        for (const auto& [mm, s] : cad.set.nodes[nd].members)
          if (cad.set.members[mm].name == m.name) return s;
        return -1.0;
      };
      EXPECT_GT(station(m.nodes[k]), station(m.nodes[k - 1]));
    }
}

TEST(CadRibs, ValidPlanarPlatesOnTheInside) {
  const lattice::Web web = heightFieldWeb(10);
  const CadExport cad = buildExport(web, opts());
  ASSERT_EQ(cad.ribs.size(), cad.set.members.size());
  const double diag = cad.set.bboxDiagonal;
  for (const Rib& r : cad.ribs) {
    const Member& m = cad.set.members[r.member];
    EXPECT_TRUE(valid(r.face)) << r.name;
    EXPECT_TRUE(valid(r.solid)) << r.name;
    EXPECT_TRUE(valid(r.flat)) << r.name;
    EXPECT_LE(maxEdgeDistance(r.face, r.plane), 1e-9 * diag) << r.name;
    EXPECT_GT(r.area, 0.5 * 0.05 * m.length);
    EXPECT_NEAR(volume(r.solid), r.area * 0.01, 1e-6 * r.area * 0.01) << r.name;
    // The rib hangs to the inside: its centroid is below the member along the normal.
    GProp_GProps g;
    BRepGProp::SurfaceProperties(r.face, g);
    const gp_Pnt c = g.CentreOfMass();
    double side = 0;
    for (int v : m.vertices)
      side += (Eigen::Vector3d(c.X(), c.Y(), c.Z()) - Eigen::Vector3d(web.V.row(v)))
                  .dot(cad.set.normals.row(v).transpose());
    EXPECT_LT(side, 0) << r.name;
    // Two cap faces on planes at +-thickness/2.
    int caps = 0;
    for (TopExp_Explorer e(r.solid, TopAbs_FACE); e.More(); e.Next()) {
      const auto pl = Handle(Geom_Plane)::DownCast(BRep_Tool::Surface(TopoDS::Face(e.Current())));
      if (pl.IsNull() || !pl->Axis().Direction().IsParallel(r.plane.Direction(), 1e-9)) continue;
      const double d = gp_Vec(r.plane.Location(), pl->Location()).Dot(gp_Vec(r.plane.Direction()));
      EXPECT_NEAR(std::abs(d), 0.005, 1e-12);
      ++caps;
    }
    EXPECT_EQ(caps, 2) << r.name;
  }
}

TEST(CadRibs, ArcsAreExactAndClosedRibsAreRings) {
  const double R = 1.0, depth = 0.05, t = 0.01;
  const CadExport cad = buildExport(cylinderWeb(24, 5, R), opts());
  int arcs = 0;
  for (const Rib& r : cad.ribs) {
    const Member& m = cad.set.members[r.member];
    ASSERT_EQ(m.kind, MemberKind::Arc);
    EXPECT_FALSE(Handle(Geom_Circle)::DownCast(m.curve).IsNull());
    EXPECT_NEAR(m.length, 2 * M_PI * R, 1e-9);
    EXPECT_TRUE(valid(r.solid)) << r.name;
    // Ring toward the axis (the inside of the cylinder): exact volume.
    EXPECT_NEAR(volume(r.solid), M_PI * (R * R - (R - depth) * (R - depth)) * t, 1e-9);
    ++arcs;
  }
  EXPECT_EQ(arcs, 5);
}

TEST(CadRibs, DepthBeyondCurvatureIsAnError) {
  ExportOptions o = opts();
  o.profiles->depth = 0.95;
  EXPECT_NE(errorOf([&] {
              buildExport(cylinderWeb(24, 3, 1.0), o);
            }).find("job.json: export.profiles.depth:"),
            std::string::npos);
}

// Measured on the developed face itself (not profiles.cpp's straightnessError): its two long
// (non-line) edges sampled at 201 parameters, the centre line as their midpoints, and the
// largest distance of that centre line from the chord through its ends.
struct DevelopedBand {
  std::vector<TopoDS_Edge> edges;  // the two long edges
  gp_Pnt m0, m1;                   // ends of the centre line
  double straightness = 0;         // max distance of the centre line from m0 m1
};

DevelopedBand measureBand(const Strip& s) {
  DevelopedBand band;
  for (TopExp_Explorer e(s.developed, TopAbs_EDGE); e.More(); e.Next()) {
    BRepAdaptor_Curve c(TopoDS::Edge(e.Current()));
    if (c.GetType() != GeomAbs_Line) band.edges.push_back(TopoDS::Edge(e.Current()));
  }
  if (band.edges.size() != 2) return band;
  const BRepAdaptor_Curve a(band.edges[0]), b(band.edges[1]);
  const auto at = [](const BRepAdaptor_Curve& c, int k) {
    return c.Value(c.FirstParameter() + (c.LastParameter() - c.FirstParameter()) * k / 200);
  };
  band.m0 = gp_Pnt((at(a, 0).XYZ() + at(b, 0).XYZ()) / 2);
  band.m1 = gp_Pnt((at(a, 200).XYZ() + at(b, 200).XYZ()) / 2);
  const gp_Vec d = gp_Vec(band.m0, band.m1).Normalized();
  for (int k = 0; k <= 200; ++k) {
    const gp_Vec w(band.m0, gp_Pnt((at(a, k).XYZ() + at(b, k).XYZ()) / 2));
    band.straightness = std::max(band.straightness, std::abs(w.X() * d.Y() - w.Y() * d.X()));
  }
  return band;
}

// The developed strip is a band of width h about its centre line: each long edge is h/2 from
// the chord, within the centre line's own measured deviation from it.
void expectStraightBand(const Strip& s, double h, double length) {
  const DevelopedBand band = measureBand(s);
  ASSERT_EQ(band.edges.size(), 2u) << s.name;
  const gp_Vec d = gp_Vec(band.m0, band.m1).Normalized();
  for (const TopoDS_Edge& edge : band.edges)
    for (int k = 0; k <= 200; ++k) {
      const BRepAdaptor_Curve c(edge);
      const double u = c.FirstParameter() + (c.LastParameter() - c.FirstParameter()) * k / 200;
      const gp_Vec w(band.m0, c.Value(u));
      const double dist = std::abs(w.X() * d.Y() - w.Y() * d.X());
      EXPECT_NEAR(dist, h / 2, 2 * band.straightness + 1e-6 * length) << s.name;
    }
}

// A helix on the cylinder is a geodesic, so its strip develops onto a straight band: measured on
// the developed face, its centre line leaves the chord by less than 1e-5 of the member length.
TEST(CadStrips, GeodesicHelicesDevelopStraight) {
  const CadExport cad = buildExport(cylinderWeb(24, 7, 1.0), opts(false, true));
  ASSERT_EQ(cad.strips.size(), 2u * 24u);
  for (const Strip& s : cad.strips) {
    const Member& m = cad.set.members[s.member];
    EXPECT_TRUE(valid(s.face)) << s.name;
    EXPECT_TRUE(valid(s.developed)) << s.name;
    EXPECT_LT(measureBand(s).straightness, 1e-5 * m.length) << s.name;
    EXPECT_LT(s.straightnessError, 1e-5 * m.length) << s.name;
    EXPECT_NEAR(s.developedLength, m.length, 1e-3 * m.length) << s.name;
    expectStraightBand(s, 0.04, m.length);
  }
}

// How far the development of the strip along the plan-straight curve c(x) = (x, y0, f(x, y0))
// of heightFieldWeb, x in [x0, x1], leaves its chord, from the closed-form geodesic curvature
// (no code of io/cad): with c' = (1, 0, fx), c'' = (0, 0, fxx) and the unit normal
// N = (-fx, -fy, 1)/|.|, κg = (c' × c'')·N / |c'|³ = fxx fy / (|(-fx, -fy, 1)| (1 + fx²)^{3/2}).
// A development keeps κg: the flat centre line turns by θ(s) = ∫ κg ds.
double predictedStraightness(double y0, double x0, double x1) {
  const int n = 4000;
  const double dx = (x1 - x0) / n;
  std::vector<Eigen::Vector2d> P{Eigen::Vector2d::Zero()};
  double theta = 0;
  for (int k = 0; k < n; ++k) {
    const double x = x0 + (k + 0.5) * dx;
    const double fx = heightFieldX(x, y0), fy = heightFieldY(x, y0);
    const double ds = std::sqrt(1 + fx * fx) * dx;
    const double kg =
        heightFieldXX(x, y0) * fy / (std::sqrt(1 + fx * fx + fy * fy) * std::pow(1 + fx * fx, 1.5));
    theta += 0.5 * kg * ds;  // midpoint rule for the turn of this step
    P.push_back(P.back() + ds * Eigen::Vector2d(std::cos(theta), std::sin(theta)));
    theta += 0.5 * kg * ds;
  }
  const Eigen::Vector2d d = (P.back() - P.front()).normalized();
  double worst = 0;
  for (const auto& p : P) worst = std::max(worst, std::abs(p.x() * d.y() - p.y() * d.x()));
  return worst;
}

// Family 2 of the height field runs straight in plan over z = f(x, y), not along geodesics: its
// strips develop curved, as much as the closed-form geodesic curvature says, measured on the
// developed face; the reported straightnessError is that same deviation.
TEST(CadStrips, NonGeodesicStripsAreVisiblyCurved) {
  const lattice::Web web = heightFieldWeb(10, 0.1, true);
  const CadExport cad = buildExport(web, opts(false, true));
  ASSERT_EQ(cad.strips.size(), 10u);
  double worst = 0;
  for (const Strip& s : cad.strips) {
    EXPECT_TRUE(valid(s.face));
    const Member& m = cad.set.members[s.member];
    ASSERT_EQ(m.family, 2);
    const Eigen::RowVector3d a = web.V.row(m.vertices.front()), b = web.V.row(m.vertices.back());
    ASSERT_NEAR(a.y(), b.y(), 1e-12);  // an L2 line: y constant
    const double measured = measureBand(s).straightness;
    const double predicted = predictedStraightness(a.y(), a.x(), b.x());
    worst = std::max(worst, measured);
    // The web's vertex normals stand in for the exact ones: within 3% inside; on the two border
    // rows they are one-sided (only the triangles on one side), within 25% there.
    const bool border = m.index == 0 || m.index == 9;
    EXPECT_NEAR(measured, predicted, (border ? 0.25 : 0.03) * predicted) << s.name;
    EXPECT_NEAR(s.straightnessError, measured, 0.05 * measured + 1e-9) << s.name;
    expectStraightBand(s, 0.04, m.length);
  }
  std::cout << "non-geodesic strips: worst centre-line deviation " << worst << "\n";
  EXPECT_GT(worst, 1e-4);  // far above the 1e-5 * length of the geodesic strips
}

// Faces of the tri-hex arrangement: triangles of the lattice joined across edges that are on
// no kept member; the corners of each closed face are the nodes among its vertices.
TEST(CadTriHex, KeptMembersBoundTrianglesAndHexagons) {
  ExportOptions o = opts(false);
  o.trihex = TriHexOptions{};
  const lattice::Web web = heightFieldWeb(14);
  const CadExport cad = buildExport(web, o);
  for (const Member& m : cad.set.members) EXPECT_TRUE(TriHexOptions{}.keeps(m.family, m.index));
  std::set<int> nodeVerts;
  for (const Node& n : cad.set.nodes) {
    EXPECT_EQ(n.members.size(), 2u);  // never three lines through one point
    nodeVerts.insert(n.vertex);
  }
  std::set<std::pair<int, int>> kept;
  for (const Member& m : cad.set.members)
    for (size_t k = 0; k + 1 < m.vertices.size(); ++k)
      kept.insert(std::minmax(m.vertices[k], m.vertices[k + 1]));
  const auto& T = web.lattice.triangles();
  std::map<std::pair<int, int>, std::vector<int>> edgeTris;
  for (size_t t = 0; t < T.size(); ++t)
    for (int e = 0; e < 3; ++e) edgeTris[std::minmax(T[t][e], T[t][(e + 1) % 3])].push_back(t);
  std::vector<int> comp(T.size(), -1);
  std::map<int, int> corners;  // closed face size -> count
  for (size_t s = 0; s < T.size(); ++s) {
    if (comp[s] >= 0) continue;
    std::vector<int> stack{static_cast<int>(s)}, faceTris;
    comp[s] = static_cast<int>(s);
    bool open = false;
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      faceTris.push_back(t);
      for (int e = 0; e < 3; ++e) {
        const auto key = std::minmax(T[t][e], T[t][(e + 1) % 3]);
        const auto& nb = edgeTris[key];
        if (nb.size() == 1) open = !kept.count(key) || open;
        if (kept.count(key)) continue;
        if (nb.size() == 1) continue;
        for (int u : nb)
          if (comp[u] < 0) comp[u] = static_cast<int>(s), stack.push_back(u);
      }
    }
    if (open) continue;
    std::set<int> c;
    for (int t : faceTris)
      for (int v : T[t])
        if (nodeVerts.count(v)) c.insert(v);
    ++corners[static_cast<int>(c.size())];
  }
  EXPECT_GT(corners[3], 10);
  EXPECT_GT(corners[6], 10);
  EXPECT_EQ(corners.size(), 2u) << "only triangles and hexagons";
}

TEST(CadTriHex, ListFormAndEmptySelection) {
  ExportOptions o = opts(false);
  o.trihex = TriHexOptions{};
  o.trihex->keep = std::array<std::vector<int>, 3>{std::vector<int>{0, 2}, {}, {5}};
  const CadExport cad = buildExport(heightFieldWeb(8), o);
  ASSERT_EQ(cad.set.members.size(), 3u);
  o.trihex->keep = std::array<std::vector<int>, 3>{std::vector<int>{100}, {}, {}};
  EXPECT_NE(errorOf([&] { buildExport(heightFieldWeb(8), o); }).find("job.json: export.trihex:"),
            std::string::npos);
}

struct StepContent {
  TopoDS_Shape shape;
  std::map<std::string, TopoDS_Shape> named;  // part names -> shapes
};

StepContent readStep(const std::filesystem::path& p, const char* unit = "M") {
  Handle(TDocStd_Document) doc;
  XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
  XCAFDoc_DocumentTool::SetLengthUnit(doc, std::string(unit) == "M" ? 1.0 : 1e-3);
  STEPCAFControl_Reader r;
  Interface_Static::SetCVal("xstep.cascade.unit", unit);  // read in the written unit
  r.SetNameMode(true);
  EXPECT_EQ(r.ReadFile(p.c_str()), IFSelect_RetDone);
  EXPECT_TRUE(r.Transfer(doc));
  const Handle(XCAFDoc_ShapeTool) st = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  StepContent c;
  TDF_LabelSequence shapes;
  st->GetShapes(shapes);
  TopoDS_Compound all;
  BRep_Builder b;
  b.MakeCompound(all);
  TDF_LabelSequence free;
  st->GetFreeShapes(free);
  for (int k = 1; k <= free.Length(); ++k) b.Add(all, st->GetShape(free.Value(k)));
  for (int k = 1; k <= shapes.Length(); ++k) {
    Handle(TDataStd_Name) n;
    if (!shapes.Value(k).FindAttribute(TDataStd_Name::GetID(), n)) continue;
    const TCollection_AsciiString s(n->Get());
    c.named[s.ToCString()] = st->GetShape(shapes.Value(k));
  }
  c.shape = all;
  return c;
}

std::vector<double> solidVolumes(const TopoDS_Shape& s) {
  std::vector<double> v;
  for (TopExp_Explorer e(s, TopAbs_SOLID); e.More(); e.Next()) v.push_back(volume(e.Current()));
  std::sort(v.begin(), v.end());
  return v;
}

std::vector<std::vector<std::string>> readCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, ',')) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.push_back("");
    rows.push_back(f);
  }
  return rows;
}

TEST(CadFiles, StepAndIgesRoundTrip) {
  TempDir tmp;
  ExportOptions o = opts(true, true);
  o.layout = true;
  const lattice::Web web = heightFieldWeb(8, 0.1, true);
  const CadExport cad = buildExport(web, o);
  {
    OutputDir out(tmp / "out");
    const ExportSummary s = addExportFiles(web, o, out);
    EXPECT_EQ(s.members, static_cast<int>(cad.set.members.size()));
    out.commit();
  }
  const int members = static_cast<int>(cad.set.members.size());
  const int ribs = static_cast<int>(cad.ribs.size());
  int faces = 0;
  for (const Rib& r : cad.ribs) faces += count(r.solid, TopAbs_FACE);
  faces += static_cast<int>(cad.strips.size());
  std::vector<double> vols;
  for (const Rib& r : cad.ribs) vols.push_back(volume(r.solid));
  std::sort(vols.begin(), vols.end());

  const StepContent step = readStep(tmp / "out" / "web.step");
  EXPECT_TRUE(valid(step.shape));
  EXPECT_EQ(count(step.shape, TopAbs_SOLID), ribs);
  EXPECT_EQ(count(step.shape, TopAbs_FACE), faces);
  EXPECT_EQ(count(step.shape, TopAbs_EDGE, TopAbs_FACE), members);
  const std::vector<double> sv = solidVolumes(step.shape);
  ASSERT_EQ(sv.size(), vols.size());
  for (size_t k = 0; k < sv.size(); ++k) EXPECT_NEAR(sv[k], vols[k], 1e-4 * vols[k]);
  for (const char* name : {"web", "L1", "L2", "L3"}) EXPECT_TRUE(step.named.count(name)) << name;
  for (const Rib& r : cad.ribs) EXPECT_TRUE(step.named.count(r.name)) << r.name;
  for (const Strip& s : cad.strips) EXPECT_TRUE(step.named.count(s.name)) << s.name;

  const auto nodeRows = readCsv(io::testing::readFile(tmp / "out" / "nodes.csv"));
  EXPECT_EQ(nodeRows.size(), cad.set.nodes.size() + 1);
  // Cut list lengths = OCCT lengths of the member curves read back from the STEP file.
  const auto rows = readCsv(io::testing::readFile(tmp / "out" / "cutlist.csv"));
  ASSERT_EQ(rows.size(), static_cast<size_t>(members) + 1);
  ASSERT_EQ(rows[0][7], "length");
  for (size_t k = 1; k < rows.size(); ++k) {
    const auto it = step.named.find(rows[k][0]);
    ASSERT_NE(it, step.named.end()) << rows[k][0];
    TopExp_Explorer e(it->second, TopAbs_EDGE);
    ASSERT_TRUE(e.More());
    const double len = GCPnts_AbscissaPoint::Length(BRepAdaptor_Curve(TopoDS::Edge(e.Current())));
    EXPECT_NEAR(std::stod(rows[k][7]), len, 1e-6 * len) << rows[k][0];
    // Node stations increase along the member.
    std::istringstream nodes(rows[k].back());
    std::string item;
    double last = -1;
    while (std::getline(nodes, item, ';')) {
      const double s = std::stod(item.substr(item.find('@') + 1));
      EXPECT_GT(s, last);
      last = s;
    }
  }

  IGESControl_Reader ig;
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  ASSERT_EQ(ig.ReadFile((tmp / "out" / "web.igs").c_str()), IFSelect_RetDone);
  ig.TransferRoots();
  const TopoDS_Shape igs = ig.OneShape();
  EXPECT_TRUE(valid(igs));
  EXPECT_EQ(count(igs, TopAbs_SOLID), ribs);
  EXPECT_EQ(count(igs, TopAbs_FACE), faces);
  EXPECT_EQ(count(igs, TopAbs_EDGE, TopAbs_FACE), members);
  const std::vector<double> iv = solidVolumes(igs);
  ASSERT_EQ(iv.size(), vols.size());
  for (size_t k = 0; k < iv.size(); ++k) EXPECT_NEAR(iv[k], vols[k], 1e-4 * vols[k]);
  // Names and levels (issue 14): every member, rib and strip is an entity of its own with its
  // name (406 form 15), on the level of its family.
  std::map<std::string, int> levelOf;
  const Handle(Interface_InterfaceModel) model = ig.Model();
  for (int k = 1; k <= model->NbEntities(); ++k) {
    const auto e = Handle(IGESData_IGESEntity)::DownCast(model->Value(k));
    if (!e.IsNull() && e->HasName()) levelOf[e->NameValue()->ToCString()] = e->Level();
  }
  std::set<std::string> expected;
  auto expectLevel = [&](const std::string& name, int family) {
    expected.insert(name);
    ASSERT_TRUE(levelOf.count(name)) << name;
    EXPECT_EQ(levelOf.at(name), family) << name;
  };
  for (const Member& m : cad.set.members) expectLevel(m.name, m.family);
  for (const Rib& r : cad.ribs) expectLevel(r.name, cad.set.members[r.member].family);
  for (const Strip& s : cad.strips) expectLevel(s.name, cad.set.members[s.member].family);
  EXPECT_EQ(levelOf.size(), expected.size());
  // As an XCAF reader (FreeCAD's Import) sees it: one named free shape per part.
  {
    Handle(TDocStd_Document) doc;
    XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
    IGESCAFControl_Reader xr;
    xr.SetNameMode(true);
    ASSERT_EQ(xr.ReadFile((tmp / "out" / "web.igs").c_str()), IFSelect_RetDone);
    ASSERT_TRUE(xr.Transfer(doc));
    TDF_LabelSequence free;
    XCAFDoc_DocumentTool::ShapeTool(doc->Main())->GetFreeShapes(free);
    std::set<std::string> names;
    for (int k = 1; k <= free.Length(); ++k) {
      Handle(TDataStd_Name) n;
      if (free.Value(k).FindAttribute(TDataStd_Name::GetID(), n))
        names.insert(TCollection_AsciiString(n->Get()).ToCString());
    }
    EXPECT_EQ(free.Length(), static_cast<int>(expected.size()));
    EXPECT_EQ(names, expected);
    XCAFApp_Application::GetApplication()->Close(doc);
  }

  // Layout: every profile flat on z in [0, thickness], inside its sheet, no two overlapping.
  const StepContent lay = readStep(tmp / "out" / "layout.step");
  EXPECT_TRUE(valid(lay.shape));
  EXPECT_EQ(count(lay.shape, TopAbs_SOLID), ribs);
  const std::string svg = io::testing::readFile(tmp / "out" / "layout.svg");
  for (const Rib& r : cad.ribs) {
    EXPECT_TRUE(lay.named.count(r.name)) << r.name;
    EXPECT_NE(svg.find(">" + r.name + "<"), std::string::npos);
  }
  using Box2 = std::array<double, 4>;  // x0, y0, x1, y1
  std::vector<Box2> solidBoxes;
  for (TopExp_Explorer e(lay.shape, TopAbs_SOLID); e.More(); e.Next()) {  // placed instances
    Bnd_Box box;
    BRepBndLib::AddOptimal(e.Current(), box, false);
    double x0, y0, z0, x1, y1, z1;
    box.Get(x0, y0, z0, x1, y1, z1);
    EXPECT_NEAR(z0, 0, 1e-6);  // boxes include the shape tolerance (1e-7)
    EXPECT_NEAR(z1, 0.01, 1e-6);
    EXPECT_GE(x0, 0);
    EXPECT_LE(x1, cad.layout.sheetWidth + 1e-7);
    solidBoxes.push_back({x0, y0, x1, y1});
  }
  const Layout& L = cad.layout;
  ASSERT_EQ(L.placements.size(), cad.ribs.size() + cad.strips.size());  // every rib and strip
  std::vector<Box2> outlineBoxes;
  for (size_t a = 0; a < L.placements.size(); ++a) {
    const Placement& p = L.placements[a];
    Box2 b = {1e300, 1e300, -1e300, -1e300};
    for (const auto& poly : p.outline)
      for (const auto& q : poly) {
        EXPECT_GE(q[0], L.margin - 1e-9);
        EXPECT_LE(q[0], L.sheetWidth - L.margin + 1e-9);
        EXPECT_GE(q[1] - p.sheet * L.sheetPitch, L.margin - 1e-9);
        EXPECT_LE(q[1] - p.sheet * L.sheetPitch, L.sheetHeight - L.margin + 1e-9);
        b = {std::min(b[0], q[0]), std::min(b[1], q[1]), std::max(b[2], q[0]),
             std::max(b[3], q[1])};
      }
    outlineBoxes.push_back(b);
  }
  // No overlaps, pairwise: the plan boxes of the rib solids read back from layout.step, and
  // those of every placed outline (ribs and strips), are disjoint (up to the 1e-7 shape
  // tolerance), so the profiles inside them are too.
  const auto disjoint = [](const Box2& a, const Box2& b, double tol) {
    return a[2] <= b[0] + tol || b[2] <= a[0] + tol || a[3] <= b[1] + tol || b[3] <= a[1] + tol;
  };
  ASSERT_EQ(solidBoxes.size(), static_cast<size_t>(ribs));
  for (size_t a = 0; a < solidBoxes.size(); ++a)
    for (size_t b = a + 1; b < solidBoxes.size(); ++b)
      EXPECT_TRUE(disjoint(solidBoxes[a], solidBoxes[b], 2e-7)) << "solids " << a << ", " << b;
  const auto nameOf = [&](size_t a) {
    return cad.layoutItems[static_cast<size_t>(L.placements[a].item)].name;
  };
  for (size_t a = 0; a < outlineBoxes.size(); ++a)
    for (size_t b = a + 1; b < outlineBoxes.size(); ++b)
      EXPECT_TRUE(disjoint(outlineBoxes[a], outlineBoxes[b], 1e-9))
          << nameOf(a) << " and " << nameOf(b);
}

TEST(CadFiles, ModelUnitsAreDeclared) {
  TempDir tmp;
  lattice::Web web = heightFieldWeb(5, 100.0);  // millimetres
  web.units = "mm";
  ExportOptions o = opts(false);
  {
    OutputDir out(tmp / "mm");
    addExportFiles(web, o, out);
    out.commit();
  }
  const std::string step = io::testing::readFile(tmp / "mm" / "web.step");
  EXPECT_NE(step.find("SI_UNIT(.MILLI.,.METRE.)"), std::string::npos);
  EXPECT_EQ(step.find("SI_UNIT($,.METRE.)"), std::string::npos);
  const std::string iges = io::testing::readFile(tmp / "mm" / "web.igs");
  EXPECT_NE(iges.find("2HMM"), std::string::npos);
  // Coordinates are written as given (no scaling): the far corner is at x = 600 mm.
  const StepContent c = readStep(tmp / "mm" / "web.step", "MM");
  Bnd_Box box;
  BRepBndLib::Add(c.shape, box);
  EXPECT_NEAR(box.CornerMax().X(), 100.0 * (4 + 0.5 * 4), 1e-3);
}

TEST(CadFiles, BadOptionsWriteNothing) {
  TempDir tmp;
  const lattice::Web web = heightFieldWeb(8);
  ExportOptions o = opts();
  o.layout = true;
  o.sheet = SheetOptions{0.3, 0.2, 0.01};
  {
    OutputDir out(tmp / "out");
    EXPECT_NE(errorOf([&] { addExportFiles(web, o, out); }).find("job.json: export.sheet:"),
              std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(tmp / "out"));
  ExportOptions deep = opts();
  deep.profiles->depth = 50;
  {
    OutputDir out(tmp / "out");
    EXPECT_NE(errorOf([&] { addExportFiles(web, deep, out); }).find("export.profiles.depth"),
              std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(tmp / "out"));
  // An output path below a file cannot be written: refused before any work.
  const auto file = tmp.write("a-file", "x");
  EXPECT_NE(errorOf([&] { OutputDir out(file / "out"); }).find("a-file"), std::string::npos);
  // No staging folder is left behind either.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(tmp.path()),
                          std::filesystem::directory_iterator()),
            1);
}

}  // namespace
}  // namespace hexweb::io::cad
