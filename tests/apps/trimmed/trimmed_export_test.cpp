// A trimming job (the Fig. 7 job with fewer vertices and an export block) through the real
// `hexweb run`: the STEP's members are the trimmed web's polylines, every member vertex lies
// inside the boundary curve seen in its best-fit plane, the STEP is valid and reads back; web.json,
// quality.json, report.md, report.html and `hexweb check` describe the trimmed web, and
// web-untrimmed.json the optimized web that reaches past the curve.
#include <gtest/gtest.h>
#include <unistd.h>

#include <BRepCheck_Analyzer.hxx>
#include <BRep_Tool.hxx>
#include <Geom_Curve.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Reader.hxx>
#include <TopAbs_ShapeEnum.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Vertex.hxx>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "io/reference_io.h"
#include "io/web_io.h"
#include "kernel/lattice/footprint.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kHexweb = std::string(HEXWEB_BINARY_DIR) + "/bin/hexweb";
const fs::path kModels = fs::path(HEXWEB_SOURCE_DIR) / "models";

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
json readJson(const fs::path& p) { return json::parse(slurp(p)); }

int run(const std::string& args, const fs::path& log) {
  const std::string cmd = kHexweb + " " + args + " >" + log.string() + " 2>&1";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int polylines(const hexweb::lattice::Web& w) {
  int n = 0;
  for (int r = 1; r <= 3; ++r) n += static_cast<int>(w.lattice.polylines(r).size());
  return n;
}

class TrimmedRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir = fs::temp_directory_path() / ("hexweb_trimmed_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    json job = readJson(kModels / "jobs" / "fig07_geodesic_boundary.json");
    job["reference"]["boundary"] = (kModels / "surfaces" / "fig07_boundary.json").string();
    job["lattice"]["vertices"] = 1500;
    job["export"] = {{"step", true}};
    std::ofstream(dir / "job.json") << job.dump(1);
    code = run("run " + (dir / "job.json").string() + " -o " + (dir / "out").string(),
               dir / "run.log");
  }
  static void TearDownTestSuite() {
    if (!::testing::Test::HasFailure()) fs::remove_all(dir);
  }
  static fs::path dir;
  static int code;
};
fs::path TrimmedRun::dir;
int TrimmedRun::code = -1;

TEST_F(TrimmedRun, StepMembersAreTheTrimmedWebInsideTheCurve) {
  ASSERT_EQ(code, 0) << slurp(dir / "run.log");
  const fs::path out = dir / "out";
  const hexweb::lattice::Web web = hexweb::io::readWeb(out / "web.json");
  const hexweb::lattice::Web whole = hexweb::io::readWeb(out / "web-untrimmed.json");
  ASSERT_LT(web.lattice.numVertices(), whole.lattice.numVertices());
  // The curve in its best-fit plane: the outline both webs are judged against.
  const auto curve = hexweb::io::readBoundary(kModels / "surfaces" / "fig07_boundary.json");
  const hexweb::lattice::PlaneFrame frame = hexweb::lattice::fitFrame(curve.points());
  std::vector<std::vector<Eigen::Vector2d>> outline(1);
  for (const auto& p : curve.points()) outline[0].push_back(frame.toPlane(p));
  auto inside = [&](const Eigen::Vector3d& p) {
    return hexweb::lattice::insideOutline(outline, frame.toPlane(p));
  };
  int wholeOutside = 0;
  for (int v = 0; v < whole.V.rows(); ++v) wholeOutside += !inside(whole.V.row(v).transpose());
  EXPECT_GT(wholeOutside, 0) << "the untrimmed web should reach past the curve (margin)";
  for (int v = 0; v < web.V.rows(); ++v)
    EXPECT_TRUE(inside(web.V.row(v).transpose())) << "web.json vertex " << v << " outside";

  // web.step: valid, read back, one free edge (a member) per polyline of the trimmed web.
  STEPControl_Reader reader;
  Interface_Static::SetCVal("xstep.cascade.unit", "M");  // read in the written unit (m)
  ASSERT_EQ(reader.ReadFile((out / "web.step").c_str()), IFSelect_RetDone);
  ASSERT_GT(reader.TransferRoots(), 0);
  const TopoDS_Shape shape = reader.OneShape();
  EXPECT_TRUE(BRepCheck_Analyzer(shape).IsValid());
  int members = 0, outside = 0, vertices = 0;
  double worstSample = 0.0;  // how far a sample of a member's curve lies outside (0 = inside)
  for (TopExp_Explorer e(shape, TopAbs_EDGE, TopAbs_FACE); e.More(); e.Next()) {
    ++members;
    const TopoDS_Edge& edge = TopoDS::Edge(e.Current());
    TopTools_IndexedMapOfShape ends;
    TopExp::MapShapes(edge, TopAbs_VERTEX, ends);
    for (int k = 1; k <= ends.Extent(); ++k) {
      const gp_Pnt p = BRep_Tool::Pnt(TopoDS::Vertex(ends(k)));
      ++vertices;
      outside += !inside({p.X(), p.Y(), p.Z()});
    }
    double a, b;
    const Handle(Geom_Curve) c = BRep_Tool::Curve(edge, a, b);
    ASSERT_FALSE(c.IsNull());
    for (int s = 0; s <= 16; ++s) {
      const gp_Pnt p =
          c->Value(a + (b - a) * s / 16.0).Transformed(edge.Location().Transformation());
      const Eigen::Vector3d q(p.X(), p.Y(), p.Z());
      if (!inside(q)) {
        double d = 1e300;
        for (const auto& o : outline[0]) d = std::min(d, (o - frame.toPlane(q)).norm());
        worstSample = std::max(worstSample, d);
      }
    }
  }
  EXPECT_EQ(members, polylines(web)) << "one member per polyline of web.json (the trimmed web)";
  EXPECT_LT(members, polylines(whole));
  EXPECT_GT(vertices, 0);
  EXPECT_EQ(outside, 0) << "member end vertices outside the curve";
  // Between vertices inside, an interpolating curve may only graze the curve.
  const double diag = (web.V.colwise().maxCoeff() - web.V.colwise().minCoeff()).norm();
  EXPECT_LT(worstSample, 2e-3 * diag);
  std::cout << "[trimmed export] " << web.lattice.numVertices() << " of "
            << whole.lattice.numVertices() << " vertices kept, " << members
            << " members (untrimmed " << polylines(whole) << "), curve samples at most "
            << worstSample << " outside (diag " << diag << ")\n";
}

TEST_F(TrimmedRun, ReportsAndCheckDescribeTheTrimmedWeb) {
  ASSERT_EQ(code, 0) << slurp(dir / "run.log");
  const fs::path out = dir / "out";
  const hexweb::lattice::Web web = hexweb::io::readWeb(out / "web.json");
  const hexweb::lattice::Web whole = hexweb::io::readWeb(out / "web-untrimmed.json");
  const json q = readJson(out / "quality.json");
  const json qu = readJson(out / "quality-untrimmed.json");
  EXPECT_EQ(q["vertices"], web.lattice.numVertices());
  EXPECT_EQ(q["trimmed"], true);
  EXPECT_EQ(q["untrimmed"]["vertices"], whole.lattice.numVertices());
  EXPECT_EQ(qu["vertices"], whole.lattice.numVertices());
  EXPECT_EQ(q["untrimmed"]["figures"], qu["figures"]);
  const std::string md = slurp(out / "report.md");
  EXPECT_NE(md.find("; " + std::to_string(web.lattice.numVertices()) + " vertices"),
            std::string::npos);
  EXPECT_NE(md.find("## Before trimming"), std::string::npos);
  // report.html: the trimmed web, the margin as a layer of its own that starts hidden.
  const std::string html = slurp(out / "report.html");
  EXPECT_NE(html.find("\"numVertices\":" + std::to_string(web.lattice.numVertices())),
            std::string::npos);
  EXPECT_NE(html.find("\"margin\":{\"segments\":["), std::string::npos);
  EXPECT_NE(html.find("id=\"showMargin\""), std::string::npos);
  // hexweb check measures each file as run did.
  for (const auto& [file, quality] :
       {std::pair{"web.json", q}, std::pair{"web-untrimmed.json", qu}}) {
    SCOPED_TRACE(file);
    ASSERT_EQ(run("check " + (out / file).string() + " --job " + (dir / "job.json").string() +
                      " --json --quiet",
                  dir / "check.json"),
              0)
        << slurp(dir / "check.json");
    const json c = readJson(dir / "check.json");
    EXPECT_EQ(c["vertices"], quality["vertices"]);
    for (const auto& [name, f] : quality["figures"].items()) {
      if (f.is_null()) continue;
      EXPECT_NEAR(c["figures"][name]["relative"].get<double>(), f["relative"].get<double>(),
                  1e-6 * std::max(1.0, f["relative"].get<double>()))
          << name;
    }
  }
  // --json prints quality.json's content.
  ASSERT_EQ(run("run " + (dir / "job.json").string() + " -o " + (dir / "again").string() +
                    " --json --quiet",
                dir / "run.json"),
            0);
  EXPECT_EQ(readJson(dir / "run.json")["vertices"], q["vertices"]);
}

// The bundled continuous planar web (models/planar/vault_normal_planes.json) sampled by
// `hexweb planar` and exported with 0.3 m ribs (models/planar/vault_export.json), as README's
// "Using it" does: every member has a rib, every rib solid is valid, the STEP reads back.
TEST(PlanarVault, SamplesAndExportsValidRibs) {
  const fs::path d = fs::temp_directory_path() / ("hexweb_vault_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  ASSERT_EQ(run("planar " + (kModels / "planar" / "vault_normal_planes.json").string() + " -o " +
                    (d / "web").string() + " --quiet",
                d / "planar.log"),
            0)
      << slurp(d / "planar.log");
  ASSERT_EQ(
      run("export " + (d / "web" / "web.json").string() + " --job " +
              (kModels / "planar" / "vault_export.json").string() + " -o " + (d / "cad").string(),
          d / "export.log"),
      0)
      << slurp(d / "export.log");
  const hexweb::lattice::Web web = hexweb::io::readWeb(d / "web" / "web.json");
  STEPControl_Reader reader;
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  ASSERT_EQ(reader.ReadFile((d / "cad" / "web.step").c_str()), IFSelect_RetDone);
  ASSERT_GT(reader.TransferRoots(), 0);
  const TopoDS_Shape shape = reader.OneShape();
  EXPECT_TRUE(BRepCheck_Analyzer(shape).IsValid());
  int solids = 0, members = 0;
  for (TopExp_Explorer e(shape, TopAbs_SOLID); e.More(); e.Next()) {
    ++solids;
    EXPECT_TRUE(BRepCheck_Analyzer(e.Current()).IsValid()) << "rib solid " << solids;
  }
  for (TopExp_Explorer e(shape, TopAbs_EDGE, TopAbs_FACE); e.More(); e.Next()) ++members;
  EXPECT_EQ(members, polylines(web));
  EXPECT_EQ(solids, members) << "one rib of 0.3 m per member";
  EXPECT_GE(members, 50);
  EXPECT_TRUE(fs::exists(d / "cad" / "layout.svg"));
  std::cout << "[vault] " << web.lattice.numVertices() << " vertices, " << members << " members, "
            << solids << " valid ribs\n";
  if (!::testing::Test::HasFailure()) fs::remove_all(d);
}

}  // namespace
