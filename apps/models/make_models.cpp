// hexweb-make-models DIR: writes the bundled reference surfaces (models/surfaces/README.md).
// Everything is computed from closed-form height fields, so the files are reproducible
// byte for byte (the STEP/IGES headers get a fixed time stamp).
#include <APIHeaderSection_MakeHeader.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <GeomAPI_PointsToBSplineSurface.hxx>
#include <Geom_BSplineSurface.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <Interface_Static.hxx>
#include <OSD_Path.hxx>
#include <Poly_Triangulation.hxx>
#include <Precision.hxx>
#include <RWStl.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <StepData_StepModel.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopoDS_Face.hxx>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Point = std::array<double, 3>;
// (s, t) in [-1, 1]^2 -> a point of the surface.
using Param = std::function<Point(double, double)>;

// Tower top in the spirit of Zaha Hadid's Lilium Tower roof (paper Fig. 6): a 30 x 30 m rounded,
// three-lobed footprint, twisted, rising to 14 m off-centre. A height field over its footprint.
Point towerTop(double s, double t) {
  // Square -> disc (elliptical grid map), blended with the square: a rounded square.
  const double dx = s * std::sqrt(1.0 - 0.5 * t * t), dy = t * std::sqrt(1.0 - 0.5 * s * s);
  const double x1 = 0.45 * s + 0.55 * dx, y1 = 0.45 * t + 0.55 * dy;
  const double r2 = x1 * x1 + y1 * y1;
  // Three lobes: Re((x+iy)^3) = r^3 cos 3phi is smooth, unlike cos 3phi alone.
  const double lobe = x1 * x1 * x1 - 3.0 * x1 * y1 * y1;
  const double grow = 1.0 + 0.07 * lobe;
  // Twist: every circle turned by an angle growing with its radius (keeps the map one-to-one).
  const double a = 0.45 * r2, c = std::cos(a), sn = std::sin(a);
  const double x = 13.0 * grow * (c * x1 - sn * y1), y = 13.0 * grow * (sn * x1 + c * y1);
  const double q = r2 / 1.42;  // 0 at the centre, about 1 at the corners
  const double z = 14.0 * (1.0 - 0.7 * q - 0.3 * q * q) + 2.5 * lobe * (1.0 - q) +
                   2.0 * (x1 - 0.3) * y1 * (1.0 - q);
  return {x, y, z};
}

Point dome(double s, double t) {  // 20 x 20 m, 4 m high, slightly elliptic
  const double r2 = s * s + 0.8 * t * t;
  return {10.0 * s, 10.0 * t, 4.0 * (1.0 - 0.45 * r2) + 0.3 * s};
}

Point saddle(double s, double t) {  // hyperbolic paraboloid, 20 x 20 m
  return {10.0 * s, 10.0 * t, 2.5 * (s * s - t * t) + 0.5 * s * t};
}

Point wave(double s, double t) {  // gentle waves, 20 x 16 m
  return {10.0 * s, 8.0 * t, 0.8 * std::sin(2.2 * s + 0.5) * std::cos(1.7 * t) + 0.3 * s * t};
}

Point hill(double s, double t) {  // a Gaussian hill on a tilted plane, 20 x 20 m
  return {10.0 * s, 10.0 * t, 5.0 * std::exp(-2.0 * (s * s + (t - 0.1) * (t - 0.1))) + 0.5 * t};
}

Handle(Geom_BSplineSurface) bsplineOf(const Param& f, int n) {
  TColgp_Array2OfPnt pts(1, n + 1, 1, n + 1);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const Point p = f(-1.0 + 2.0 * i / n, -1.0 + 2.0 * j / n);
      pts(i + 1, j + 1) = gp_Pnt(p[0], p[1], p[2]);
    }
  GeomAPI_PointsToBSplineSurface fit;
  fit.Interpolate(pts, Approx_IsoParametric);  // cubic, C2; the grid is uniform in (s, t)
  if (!fit.IsDone()) throw std::runtime_error("B-spline interpolation failed");
  return fit.Surface();
}

TopoDS_Face faceOf(const Handle(Geom_BSplineSurface) & s) {
  BRepBuilderAPI_MakeFace mk(s, Precision::Confusion());
  if (!mk.IsDone()) throw std::runtime_error("face construction failed");
  return mk.Face();
}

void writeStep(const TopoDS_Face& face, const fs::path& file, const std::string& name) {
  // Before the writer: its model takes the units when it is made.
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  Interface_Static::SetCVal("write.step.unit", "M");
  Interface_Static::SetCVal("write.step.schema", "AP214IS");
  STEPControl_Writer writer;
  if (writer.Transfer(face, STEPControl_AsIs) != IFSelect_RetDone)
    throw std::runtime_error("STEP transfer failed");
  APIHeaderSection_MakeHeader header(writer.Model());
  header.SetName(new TCollection_HAsciiString(name.c_str()));
  header.SetTimeStamp(new TCollection_HAsciiString("2026-01-01T00:00:00"));
  header.SetAuthorValue(1, new TCollection_HAsciiString("hexweb"));
  header.SetOrganizationValue(1, new TCollection_HAsciiString("hexweb"));
  header.SetOriginatingSystem(new TCollection_HAsciiString("hexweb-make-models"));
  header.SetAuthorisation(new TCollection_HAsciiString(""));
  if (writer.Write(file.string().c_str()) != IFSelect_RetDone)
    throw std::runtime_error("cannot write " + file.string());
}

void writeIges(const TopoDS_Face& face, const fs::path& file) {
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  Interface_Static::SetCVal("write.iges.unit", "M");
  IGESControl_Writer writer("M", 0);  // mode 0: trimmed B-spline surfaces, no BRep entities
  // OCCT 7.6's IGES writer takes shapes to be in millimetres whatever xstep.cascade.unit says
  // (it divides by the unit's size in mm): hand it the face scaled to millimetres.
  gp_Trsf toMm;
  toMm.SetScale(gp_Pnt(0, 0, 0), 1000.0);
  const TopoDS_Shape faceMm = BRepBuilderAPI_Transform(face, toMm, Standard_True).Shape();
  if (!writer.AddShape(faceMm)) throw std::runtime_error("IGES transfer failed");
  writer.ComputeModel();
  IGESData_GlobalSection gs = writer.Model()->GlobalSection();
  gs.SetDate(new TCollection_HAsciiString("20260101.000000"));
  gs.SetLastChangeDate(new TCollection_HAsciiString("20260101.000000"));
  gs.SetAuthorName(new TCollection_HAsciiString("hexweb"));
  gs.SetCompanyName(new TCollection_HAsciiString("hexweb"));
  gs.SetSystemId(new TCollection_HAsciiString("hexweb-make-models"));
  gs.SetInterfaceVersion(new TCollection_HAsciiString("hexweb"));
  writer.Model()->SetGlobalSection(gs);
  if (!writer.Write(file.string().c_str()))
    throw std::runtime_error("cannot write " + file.string());
}

struct GridMesh {
  std::vector<Point> v;
  std::vector<std::array<int, 3>> f;
};

// (n+1)^2 vertices, 2 n^2 triangles, counter-clockwise seen from above.
GridMesh gridOf(const Param& p, int n) {
  GridMesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) m.v.push_back(p(-1.0 + 2.0 * i / n, -1.0 + 2.0 * j / n));
  auto id = [n](int i, int j) { return i * (n + 1) + j; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      m.f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", x);
  return b;
}

void writeObj(const GridMesh& m, const fs::path& file, const std::string& comment) {
  std::ofstream out(file);
  out << "# " << comment << "\n# written by hexweb-make-models, units m\n";
  for (const Point& p : m.v)
    out << "v " << fmt(p[0]) << ' ' << fmt(p[1]) << ' ' << fmt(p[2]) << '\n';
  for (const auto& t : m.f) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

void writePly(const GridMesh& m, const fs::path& file, const std::string& comment) {
  std::ofstream out(file);
  out << "ply\nformat ascii 1.0\ncomment " << comment << "\ncomment units m\n"
      << "element vertex " << m.v.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << m.f.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Point& p : m.v) out << fmt(p[0]) << ' ' << fmt(p[1]) << ' ' << fmt(p[2]) << '\n';
  for (const auto& t : m.f) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

void writeStl(const GridMesh& m, const fs::path& file) {
  Handle(Poly_Triangulation) tri =
      new Poly_Triangulation(static_cast<int>(m.v.size()), static_cast<int>(m.f.size()), false);
  for (std::size_t i = 0; i < m.v.size(); ++i)
    tri->SetNode(static_cast<int>(i) + 1, gp_Pnt(m.v[i][0], m.v[i][1], m.v[i][2]));
  for (std::size_t t = 0; t < m.f.size(); ++t)
    tri->SetTriangle(static_cast<int>(t) + 1,
                     Poly_Triangle(m.f[t][0] + 1, m.f[t][1] + 1, m.f[t][2] + 1));
  if (!RWStl::WriteBinary(tri, OSD_Path(file.string().c_str())))
    throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

int main(int argc, char** argv) {
  STEPControl_Controller::Init();  // before setting their Interface_Static parameters
  IGESControl_Controller::Init();
  if (argc != 2) {
    std::cerr << "usage: hexweb-make-models DIR   (writes the bundled reference surfaces)\n";
    return 2;
  }
  try {
    const fs::path dir = argv[1];
    fs::create_directories(dir);
    writeStep(faceOf(bsplineOf(towerTop, 24)), dir / "tower_top.step", "tower_top");
    writeIges(faceOf(bsplineOf(dome, 12)), dir / "dome.igs");
    writeObj(gridOf(saddle, 30), dir / "saddle.obj", "saddle: hyperbolic paraboloid 20 x 20 m");
    writeStl(gridOf(wave, 40), dir / "wave.stl");
    writePly(gridOf(hill, 30), dir / "hill.ply", "hill: Gaussian hill 20 x 20 m");
    for (const char* f : {"tower_top.step", "dome.igs", "saddle.obj", "wave.stl", "hill.ply"})
      std::cout << (dir / f).string() << " (" << fs::file_size(dir / f) << " bytes)\n";
  } catch (const std::exception& e) {
    std::cerr << "hexweb-make-models: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
