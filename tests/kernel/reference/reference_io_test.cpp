// io/reference_io: every reader round-trips a small mesh, bad files give InputError naming the
// file, STEP boundaries are chained, and the bundled models load (exact refinement on tower_top).
#include "io/reference_io.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <GC_MakeArcOfCircle.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>
#include <Interface_Static.hxx>
#include <OSD_Path.hxx>
#include <Poly_Triangulation.hxx>
#include <RWStl.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

namespace hexweb::io {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

fs::path scratch() {
  const fs::path d = fs::path(HEXWEB_BINARY_DIR) / "tests" / "reference_io_scratch";
  fs::create_directories(d);
  return d;
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path f = scratch() / name;
  std::ofstream(f, std::ios::binary) << text;
  return f;
}

// Expects InputError whose message names the file and contains `what`.
void expectInputError(const std::function<void()>& f, const fs::path& file,
                      const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no InputError for " << file;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file.string()), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
}

// A 4 x 3 quad grid, z = x y / 10: 20 vertices, 12 quads.
struct Grid {
  std::vector<Vector3d> v;
  std::vector<std::array<int, 4>> quads;
  Grid() {
    for (int i = 0; i <= 4; ++i)
      for (int j = 0; j <= 3; ++j) v.emplace_back(i, j, 0.1 * i * j);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 3; ++j)
        quads.push_back({i * 4 + j, (i + 1) * 4 + j, (i + 1) * 4 + j + 1, i * 4 + j + 1});
  }
  double area() const {
    double a = 0;
    for (const auto& q : quads)
      a += 0.5 * (v[q[1]] - v[q[0]]).cross(v[q[2]] - v[q[0]]).norm() +
           0.5 * (v[q[2]] - v[q[0]]).cross(v[q[3]] - v[q[0]]).norm();
    return a;
  }
};

void expectSameAsGrid(const reference::Surface& s, const Grid& g) {
  EXPECT_EQ(s.triangles().rows(), 24);
  EXPECT_NEAR(s.area(), g.area(), 1e-5);
  for (const Vector3d& p : g.v) EXPECT_LT(s.closest(p).distance, 1e-6);
}

TEST(ReferenceIo, ObjRoundTripWithPolygonsAndSlashForms) {
  const Grid g;
  std::string text = "# test\no grid\nmtllib none.mtl\n";
  for (const auto& p : g.v)
    text += "v " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " +
            std::to_string(p.z()) + "\n";
  text += "vt 0 0\nvn 0 0 1\n";
  int k = 0;
  for (const auto& q : g.quads) {
    const int form = k++ % 4;
    text += "f";
    for (int id : q) {
      const std::string i = std::to_string(id + 1);
      text += " " + (form == 0 ? i : form == 1 ? i + "/1" : form == 2 ? i + "//1" : i + "/1/1");
    }
    text += "\n";
  }
  expectSameAsGrid(readSurface(write("grid.obj", text)), g);
  // Negative (relative) indices.
  const auto s = readSurface(write("rel.OBJ", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"));
  EXPECT_NEAR(s.area(), 0.5, 1e-15);
  // Windows line ends.
  const auto crlf = readSurface(write("crlf.obj", "v 0 0 0\r\nv 2 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n"));
  EXPECT_NEAR(crlf.area(), 1.0, 1e-15);
}

TEST(ReferenceIo, StlRoundTripBinaryAndAscii) {
  const Grid g;
  Handle(Poly_Triangulation) tri = new Poly_Triangulation(20, 24, false);
  for (int i = 0; i < 20; ++i) tri->SetNode(i + 1, gp_Pnt(g.v[i].x(), g.v[i].y(), g.v[i].z()));
  int t = 1;
  for (const auto& q : g.quads) {
    tri->SetTriangle(t++, Poly_Triangle(q[0] + 1, q[1] + 1, q[2] + 1));
    tri->SetTriangle(t++, Poly_Triangle(q[0] + 1, q[2] + 1, q[3] + 1));
  }
  const fs::path bin = scratch() / "grid_bin.stl", ascii = scratch() / "grid_ascii.stl";
  ASSERT_TRUE(RWStl::WriteBinary(tri, OSD_Path(bin.string().c_str())));
  ASSERT_TRUE(RWStl::WriteAscii(tri, OSD_Path(ascii.string().c_str())));
  const auto sb = readSurface(bin);
  expectSameAsGrid(sb, g);
  EXPECT_EQ(sb.vertices().rows(), 20);  // nodes merged
  expectSameAsGrid(readSurface(ascii), g);
}

std::string plyHeader(const std::string& format, int nv, int nf) {
  return "ply\nformat " + format + " 1.0\ncomment test\nelement vertex " + std::to_string(nv) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
         "element face " +
         std::to_string(nf) +
         "\nproperty list uchar int vertex_indices\nelement extra 1\nproperty int q\nend_header\n";
}

TEST(ReferenceIo, PlyRoundTripAsciiAndBinary) {
  const Grid g;
  std::string ascii = plyHeader("ascii", 20, 12);
  for (const auto& p : g.v)
    ascii += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) +
             " 255\n";
  for (const auto& q : g.quads)
    ascii += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
             " " + std::to_string(q[3]) + "\n";
  ascii += "7\n";
  expectSameAsGrid(readSurface(write("grid_ascii.ply", ascii)), g);

  std::string bin = plyHeader("binary_little_endian", 20, 12);
  auto put = [&](const void* p, std::size_t n) { bin.append(static_cast<const char*>(p), n); };
  for (const auto& p : g.v) {
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(p[k]);
      put(&f, 4);
    }
    const unsigned char red = 255;
    put(&red, 1);
  }
  for (const auto& q : g.quads) {
    const unsigned char n = 4;
    put(&n, 1);
    for (int id : q) {
      const std::int32_t i = id;
      put(&i, 4);
    }
  }
  const std::int32_t extra = 7;
  put(&extra, 4);
  expectSameAsGrid(readSurface(write("grid_bin.ply", bin)), g);

  // Truncated binary file.
  const fs::path cut = write("truncated.ply", bin.substr(0, bin.size() - 30));
  expectInputError([&] { readSurface(cut); }, cut, "unexpected end of file in face");
  const fs::path noHeader = write("noheader.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  expectInputError([&] { readSurface(noHeader); }, noHeader, "end_header");
}

TEST(ReferenceIo, BadMeshFilesNameTheFileAndTheProblem) {
  const fs::path range = write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 40\n");
  expectInputError([&] { readSurface(range); }, range,
                   "line 5: face index 40 out of range (3 vertices)");
  const fs::path nan = write("nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n");
  expectInputError([&] { readSurface(nan); }, nan, "NaN or inf in vertex 3");
  const fs::path plyNan =
      write("nan.ply", plyHeader("ascii", 3, 1) + "0 0 0 1\n1 0 0 1\n0 nan 0 1\n3 0 1 2\n7\n");
  expectInputError([&] { readSurface(plyNan); }, plyNan, "NaN or inf in vertex 2");
  const fs::path plyRange =
      write("range.ply", plyHeader("ascii", 3, 1) + "0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 5\n7\n");
  expectInputError([&] { readSurface(plyRange); }, plyRange, "vertex index 5 out of range");
  const fs::path flat = write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  expectInputError([&] { readSurface(flat); }, flat, "non-degenerate");
  const fs::path emptyStep = write("empty.step", "");
  expectInputError([&] { readSurface(emptyStep); }, emptyStep, "STEP");
  const fs::path junkIges = write("junk.igs", "this is not IGES\n");
  expectInputError([&] { readSurface(junkIges); }, junkIges, "IGES");
  const fs::path missing = scratch() / "does_not_exist.stl";
  expectInputError([&] { readSurface(missing); }, missing, "file not found");
  const fs::path unknown = write("mesh.xyz", "1 2 3\n");
  expectInputError([&] { readSurface(unknown); }, unknown, "unknown surface format");
  const fs::path stl = write("junk.stl", "solid x\nendsolid x\n");
  expectInputError([&] { readSurface(stl); }, stl, "STL");
}

TEST(ReferenceIo, JsonBoundary) {
  const auto c = readBoundary(
      write("square.json", R"({"points": [[0,0,0],[2,0,0],[2,2,0],[0,2,0]], "closed": true})"));
  EXPECT_TRUE(c.closed());
  EXPECT_NEAR(c.length(), 8.0, 1e-15);
  const auto open = readBoundary(write("open.json", R"({"points": [[0,0,0],[2,0,0]]})"));
  EXPECT_FALSE(open.closed());

  const fs::path one = write("one.json", R"({"points": [[0,0,0]], "closed": false})");
  expectInputError([&] { readBoundary(one); }, one, "points");
  const fs::path bad = write("bad.json", R"({"points": [[0,0,0],[1,"a",0]]})");
  expectInputError([&] { readBoundary(bad); }, bad, "points[1]");
  const fs::path closed = write("closed.json", R"({"points": [[0,0,0],[1,0,0]], "closed": 1})");
  expectInputError([&] { readBoundary(closed); }, closed, "closed");
  const fs::path syntax = write("syntax.json", R"({"points": [)");
  expectInputError([&] { readBoundary(syntax); }, syntax, "expected valid JSON");
}

TEST(ReferenceIo, StepEdgesAreChainedIntoOneCurve) {
  // A closed curve of 3 segments and an arc, written as a compound of loose edges in shuffled
  // order and directions.
  const gp_Pnt a(0, 0, 0), b(4, 0, 0), c(4, 3, 0), d(0, 3, 0);
  TopoDS_Compound comp;
  BRep_Builder builder;
  builder.MakeCompound(comp);
  builder.Add(comp, BRepBuilderAPI_MakeEdge(c, b).Edge());
  builder.Add(comp, BRepBuilderAPI_MakeEdge(d, gp_Pnt(-1e-9, 0, 0)).Edge());
  builder.Add(comp,
              BRepBuilderAPI_MakeEdge(GC_MakeArcOfCircle(c, gp_Pnt(2, 4, 0), d).Value()).Edge());
  builder.Add(comp, BRepBuilderAPI_MakeEdge(a, b).Edge());
  STEPControl_Controller::Init();
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  Interface_Static::SetCVal("write.step.unit", "M");
  const fs::path file = scratch() / "loop.step";
  {
    STEPControl_Writer w;
    ASSERT_EQ(w.Transfer(comp, STEPControl_AsIs), IFSelect_RetDone);
    ASSERT_EQ(w.Write(file.string().c_str()), IFSelect_RetDone);
  }
  const auto curve = readBoundary(file);
  EXPECT_TRUE(curve.closed());
  // 4 + 3 + 3 + arc through (4,3), (2,4), (0,3): radius 2.5 centred at (2, 1.5).
  const double arc = 2.5 * 2.0 * std::asin(2.0 / 2.5);
  EXPECT_NEAR(curve.length(), 10.0 + arc, 1e-3);
  EXPECT_LT(curve.closest(Vector3d(2, 4.5, 0)).point.y(), 4.0 + 1e-6);
  EXPECT_GT(curve.closest(Vector3d(2, 4.5, 0)).point.y(), 4.0 - 1e-3);

  // A STEP with two separate pieces is refused.
  TopoDS_Compound two;
  builder.MakeCompound(two);
  builder.Add(two, BRepBuilderAPI_MakeEdge(a, b).Edge());
  builder.Add(two, BRepBuilderAPI_MakeEdge(c, d).Edge());
  const fs::path twoFile = scratch() / "two.step";
  {
    STEPControl_Writer w;
    ASSERT_EQ(w.Transfer(two, STEPControl_AsIs), IFSelect_RetDone);
    ASSERT_EQ(w.Write(twoFile.string().c_str()), IFSelect_RetDone);
  }
  expectInputError([&] { readBoundary(twoFile); }, twoFile, "more than one chain");
  // readShape wants faces.
  expectInputError([&] { readShape(file); }, file, "no faces");
}

const fs::path kModels = fs::path(HEXWEB_SOURCE_DIR) / "models" / "surfaces";

// The closed-form fields the bundled surfaces were made from (apps/models/make_models.cpp, the
// models' specification), (s, t) in [-1, 1]²: the oracle for what the readers must return.
using Field = Vector3d (*)(double, double);
Vector3d towerTopField(double s, double t) {
  const double dx = s * std::sqrt(1.0 - 0.5 * t * t), dy = t * std::sqrt(1.0 - 0.5 * s * s);
  const double x1 = 0.45 * s + 0.55 * dx, y1 = 0.45 * t + 0.55 * dy;
  const double r2 = x1 * x1 + y1 * y1;
  const double lobe = x1 * x1 * x1 - 3.0 * x1 * y1 * y1;
  const double grow = 1.0 + 0.07 * lobe;
  const double a = 0.45 * r2, c = std::cos(a), sn = std::sin(a);
  const double q = r2 / 1.42;
  return {13.0 * grow * (c * x1 - sn * y1), 13.0 * grow * (sn * x1 + c * y1),
          14.0 * (1.0 - 0.7 * q - 0.3 * q * q) + 2.5 * lobe * (1.0 - q) +
              2.0 * (x1 - 0.3) * y1 * (1.0 - q)};
}
Vector3d domeField(double s, double t) {
  return {10.0 * s, 10.0 * t, 4.0 * (1.0 - 0.45 * (s * s + 0.8 * t * t)) + 0.3 * s};
}
Vector3d saddleField(double s, double t) {
  return {10.0 * s, 10.0 * t, 2.5 * (s * s - t * t) + 0.5 * s * t};
}
Vector3d waveField(double s, double t) {
  return {10.0 * s, 8.0 * t, 0.8 * std::sin(2.2 * s + 0.5) * std::cos(1.7 * t) + 0.3 * s * t};
}
Vector3d hillField(double s, double t) {
  return {10.0 * s, 10.0 * t, 5.0 * std::exp(-2.0 * (s * s + (t - 0.1) * (t - 0.1))) + 0.5 * t};
}
// The field's bounding box, sampled at 401 x 401 (s, t).
std::pair<Vector3d, Vector3d> fieldBox(Field f) {
  Vector3d lo = Vector3d::Constant(1e300), hi = -lo;
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j <= 400; ++j) {
      const Vector3d p = f(-1.0 + i / 200.0, -1.0 + j / 200.0);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  return {lo, hi};
}

TEST(ReferenceIo, BundledModelsLoad) {
  const std::pair<const char*, Field> models[] = {{"tower_top.step", towerTopField},
                                                  {"dome.igs", domeField},
                                                  {"saddle.obj", saddleField},
                                                  {"wave.stl", waveField},
                                                  {"hill.ply", hillField}};
  for (const auto& [name, field] : models) {
    SCOPED_TRACE(name);
    const reference::Surface s = readSurface(kModels / name);
    // The surface's box is the field's: the CAD files interpolate it on a 25 x 25 grid and the
    // meshes sample it, so the extents agree to 1.25 cm or better on 20-45 m (measured).
    const auto [lo, hi] = fieldBox(field);
    const Eigen::MatrixX3d& V = s.vertices();
    const Vector3d vlo = V.colwise().minCoeff(), vhi = V.colwise().maxCoeff();
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(vlo[k], lo[k], 0.02) << "axis " << k;
      EXPECT_NEAR(vhi[k], hi[k], 0.02) << "axis " << k;
    }
    EXPECT_NEAR(s.bboxDiagonal(), (hi - lo).norm(), 0.02);
    // The area is at least the footprint's (the surfaces are height fields over it but the
    // tower top's twisted, rounded footprint: there at least its inscribed disc of radius 13·0.9).
    EXPECT_GT(s.area(), std::string(name) == "tower_top.step"
                            ? M_PI * 11.7 * 11.7
                            : (hi.x() - lo.x()) * (hi.y() - lo.y()));
    const auto boundary = surfaceBoundary(s);
    EXPECT_TRUE(boundary.closed());
    EXPECT_EQ(s.boundaryLoops().size(), 1u);
    EXPECT_LE(fs::file_size(kModels / name), 2u << 20);
  }
  const auto saddle = readSurface(kModels / "saddle.obj");
  EXPECT_EQ(saddle.boundaryLoops()[0].size(), 120u);  // 30 x 30 grid
}

TEST(ReferenceIo, TowerTopIsExactAndTheRightSize) {
  const fs::path file = kModels / "tower_top.step";
  const TopoDS_Shape shape = readShape(file);
  int faces = 0;
  for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next()) ++faces;
  EXPECT_EQ(faces, 1);
  const reference::Surface s = readSurface(file);
  ASSERT_TRUE(s.isExact());
  const Eigen::MatrixX3d& V = s.vertices();
  // Its size is the closed-form field's (make_models.cpp), to 1.1 cm (measured).
  const Vector3d size = V.colwise().maxCoeff() - V.colwise().minCoeff();
  const auto [lo, hi] = fieldBox(towerTopField);
  EXPECT_NEAR(size.x(), hi.x() - lo.x(), 0.02);
  EXPECT_NEAR(size.y(), hi.y() - lo.y(), 0.02);
  EXPECT_NEAR(size.z(), hi.z() - lo.z(), 0.02);
  // The free boundary of the STEP face, read as a boundary curve, is the surface's boundary.
  const auto fromFile = readBoundary(file);
  const auto fromMesh = surfaceBoundary(s);
  EXPECT_TRUE(fromFile.closed());
  EXPECT_NEAR(fromFile.length(), fromMesh.length(), 1e-3 * fromMesh.length());
  for (const Vector3d& p : fromMesh.sampleUniform(50))
    EXPECT_LT((fromFile.closest(p).point - p).norm(), 1e-3 * s.bboxDiagonal());  // chord sag
}

TEST(ReferenceIo, ExactRefinementOnTowerTop) {
  const fs::path file = kModels / "tower_top.step";
  const TopoDS_Shape shape = readShape(file);
  TopExp_Explorer ex(shape, TopAbs_FACE);
  const Handle(Geom_Surface) exact = BRep_Tool::Surface(TopoDS::Face(ex.Current()));
  const double deflection = 0.05;  // coarse, so mesh and exact distances differ visibly
  const auto refined = reference::Surface::fromShape(shape, deflection, true);
  const auto meshOnly = reference::Surface::fromShape(shape, deflection, false);
  ASSERT_TRUE(refined.isExact());
  ASSERT_FALSE(meshOnly.isExact());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> off(-1.5, 1.5);
  auto samples = meshOnly.sampleUniform(300, 5);
  // And points beyond the border, whose closest points lie on the face's boundary.
  const auto boundary = surfaceBoundary(meshOnly).sampleUniform(40);
  Vector3d centre = Vector3d::Zero();
  for (const Vector3d& b : boundary) centre += b / boundary.size();
  for (const Vector3d& b : boundary) {
    Vector3d out = b - centre;
    out.z() = 0;
    samples.push_back(b + 1.5 * out.normalized() + Vector3d(0, 0, 0.3));
  }
  int outside = 0;
  int improved = 0, inside = 0;
  for (const Vector3d& s : samples) {
    const Vector3d p = s + Vector3d(0.1 * off(rng), 0.1 * off(rng), off(rng));
    // Truth: the nearest normal projection, or the nearest point of the four border curves.
    const gp_Pnt gp(p.x(), p.y(), p.z());
    GeomAPI_ProjectPointOnSurf proj(gp, exact);
    const double interior = proj.NbPoints() > 0 ? proj.LowerDistance() : INFINITY;
    double border = INFINITY;
    for (const Handle(Geom_Curve) & iso :
         {exact->UIso(0.0), exact->UIso(1.0), exact->VIso(0.0), exact->VIso(1.0)}) {
      GeomAPI_ProjectPointOnCurve pc(gp, iso);
      if (pc.NbPoints() > 0) border = std::min(border, pc.LowerDistance());
      border = std::min({border, iso->Value(0.0).Distance(gp), iso->Value(1.0).Distance(gp)});
    }
    const double truth = std::min(interior, border);
    ASSERT_TRUE(std::isfinite(truth));
    const auto r = refined.closest(p);
    const auto m = meshOnly.closest(p);
    EXPECT_NEAR(r.distance, truth, 1e-6);
    EXPECT_LE(std::abs(r.distance - truth), std::abs(m.distance - truth) + 1e-9);
    EXPECT_NEAR(m.distance, truth, deflection + 1e-9);
    improved += std::abs(m.distance - truth) > 1e-4;
    // The refined point lies on the exact surface, its normal is unit and along p - point.
    GeomAPI_ProjectPointOnSurf back(gp_Pnt(r.point.x(), r.point.y(), r.point.z()), exact);
    EXPECT_LT(back.LowerDistance(), 1e-7);
    EXPECT_NEAR(r.normal.norm(), 1.0, 1e-12);
    if (r.distance > 1e-3 && interior < border - 1e-6) {
      ++inside;
      EXPECT_GT(std::abs(r.normal.dot((p - r.point).normalized())), 0.9999);
    }
    EXPECT_GT(r.normal.z(), 0.0);  // oriented like the tessellation (upwards)
    outside += border < interior - 1e-6;
  }
  EXPECT_GE(outside, 35);
  // Queries from many threads give the same answers.
  std::vector<double> parallel(samples.size());
  tbb::parallel_for(std::size_t(0), samples.size(),
                    [&](std::size_t i) { parallel[i] = refined.closest(samples[i]).distance; });
  for (std::size_t i = 0; i < samples.size(); ++i)
    EXPECT_EQ(parallel[i], refined.closest(samples[i]).distance);
  EXPECT_GT(improved, 30);
  EXPECT_GT(inside, 200);
}

}  // namespace
}  // namespace hexweb::io
