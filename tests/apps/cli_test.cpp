// The hexweb command line end to end: runs the real binary on jobs written by the test and on
// the bundled surfaces, and recomputes the reported figures independently from web.json.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "tests/apps/web_json.h"
#include "tests/oracles.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kHexweb = std::string(HEXWEB_BINARY_DIR) + "/bin/hexweb";
const fs::path kModels = fs::path(HEXWEB_SOURCE_DIR) / "models";

struct Result {
  int code;
  std::string out, err;
};

Result runHexweb(const std::string& args) {
  const fs::path dir = fs::temp_directory_path();
  static int counter = 0;
  const fs::path o = dir / ("hexweb_cli_out_" + std::to_string(::getpid()) + "_" +
                            std::to_string(counter)),
                 e = dir / ("hexweb_cli_err_" + std::to_string(::getpid()) + "_" +
                            std::to_string(counter++));
  const std::string cmd = kHexweb + " " + args + " >" + o.string() + " 2>" + e.string();
  const int status = std::system(cmd.c_str());
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  Result r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(o), slurp(e)};
  fs::remove(o);
  fs::remove(e);
  return r;
}

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("hexweb_cli_" + std::to_string(::getpid()) + "_" + std::to_string(next()++));
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& s) const { return path_ / s; }

 private:
  static int& next() {
    static int n = 0;
    return n;
  }
  fs::path path_;
};

void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }
json readJson(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}
std::string readText(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A gentle wave z = a sin(x) cos(y) as an OBJ triangle mesh.
void writeWaveObj(const fs::path& p, int n = 40, double size = 20.0) {
  std::ofstream o(p);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = size * i / (n - 1), y = size * j / (n - 1);
      o << "v " << x << " " << y << " " << 1.2 * std::sin(0.25 * x) * std::cos(0.2 * y) << "\n";
    }
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j + 1, b = (i + 1) * n + j + 1, c = i * n + j + 2,
                d = (i + 1) * n + j + 2;
      o << "f " << a << " " << b << " " << c << "\nf " << b << " " << d << " " << c << "\n";
    }
}

std::string planarJob(const std::string& surface, int vertices) {
  return R"({ "format": "hexweb-job/1", "name": "cli-planar", "units": "m",
    "reference": { "surface": ")" +
         surface + R"(" },
    "lattice": { "domain": "footprint", "vertices": )" +
         std::to_string(vertices) + R"( },
    "properties": [ { "family": 1, "property": "planar", "weight": 9 },
                    { "family": 2, "property": "planar", "weight": 9 },
                    { "family": 3, "property": "planar", "weight": 9 } ],
    "fairing": [ { "family": [1, 2, 3], "order": 3, "weight": 0.01 } ],
    "proximity": { "mode": "web-to-reference", "weight": 1 } })";
}

// Independent figures from web.json (tests/oracles.h): planarity of the planar polylines, fairness
// III over all three families (the jobs here fair [1, 2, 3] with order 3), bounding-box diagonal.
struct Recomputed {
  double diagonal = 0, planarity = 0, fairness3 = 0;
  std::vector<Eigen::Vector3d> V;
};

Recomputed recompute(const json& web) {
  const hexweb::oracle::Web w = hexweb::oracle::webFromJson(web);
  Recomputed r;
  r.V = w.V;
  r.diagonal = w.diagonal();
  r.planarity = hexweb::oracle::planarity(w).overall();
  r.fairness3 = hexweb::oracle::fairness(w, {1, 2, 3}, 3).overall();
  return r;
}

using hexweb::oracle::readObj;
using TriangleMesh = hexweb::oracle::Mesh;

using hexweb::oracle::maxDistanceToMesh;

double maxDistanceToObj(const std::vector<Eigen::Vector3d>& pts, const fs::path& obj) {
  return maxDistanceToMesh(pts, readObj(obj));
}

}  // namespace

TEST(Cli, HelpForEveryCommand) {
  for (const char* c : {"run", "check", "dof", "planar", "deform"}) {
    const Result r = runHexweb(std::string(c) + " --help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << c << r.out;
  }
  EXPECT_EQ(runHexweb("--help").code, 0);
  EXPECT_EQ(runHexweb("frobnicate").code, 2);
  EXPECT_EQ(runHexweb("").code, 2);
}

// The job's solver.pcg_preconditioner and solver.pcg_model_tolerance reach the solver: one
// iteration of the wave web with block Jacobi, exact (η = 0) and truncated (η = 0.5). CG's
// model test at 0.5 stops no later than the residual tolerance alone, and far earlier on the
// first step of a non-trivial start; quality.json names the preconditioner that ran.
TEST(Cli, PcgModelToleranceTruncatesTheStep) {
  TempDir d;
  writeWaveObj(d / "wave.obj");
  long iterations[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    json job = json::parse(planarJob("wave.obj", 900));
    job["solver"] = {{"max_iterations", 1},
                     {"levels", 1},
                     {"pcg_preconditioner", "block-jacobi"},
                     {"pcg_model_tolerance", k == 0 ? 0.0 : 0.5}};
    write(d / "job.json", job.dump());
    const fs::path out = d / ("out" + std::to_string(k));
    const Result r =
        runHexweb("run " + (d / "job.json").string() + " -o " + out.string() + " --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    const json q = readJson(out / "quality.json");
    EXPECT_EQ(q["solver"]["linear_solver"], "pcg-jacobi");
    EXPECT_EQ(q["solver"]["iterations"], 1);
    iterations[k] = q["solver"]["pcg_iterations"].get<long>();
  }
  EXPECT_GE(iterations[1], 2);  // the test cannot stop at the first CG iteration
  EXPECT_LT(2 * iterations[1], iterations[0]) << iterations[0] << " " << iterations[1];
}

TEST(Cli, RunSmallJobWritesOutputsAndFiguresAgree) {
  TempDir d;
  writeWaveObj(d / "wave.obj");
  write(d / "job.json", planarJob("wave.obj", 900));
  const Result r =
      runHexweb((d / "job.json").string() + " -o " + (d / "out").string() + " --json --quiet");
  // `run` is the subcommand; the line above deliberately omits it and must fail cleanly.
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(d / "out"));
  const Result ok = runHexweb("run " + (d / "job.json").string() + " -o " + (d / "out").string() +
                              " --json --quiet");
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(ok.err.empty()) << "--quiet printed: " << ok.err;
  for (const char* f : {"web.json", "web.obj", "quality.json", "report.md"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  const json q = readJson(d / "out" / "quality.json");
  EXPECT_EQ(json::parse(ok.out)["format"], "hexweb-quality/1");
  const json web = readJson(d / "out" / "web.json");
  EXPECT_EQ(web["format"], "hexweb-web/1");
  EXPECT_GE(web["vertices"].size(), 900u);
  const Recomputed rc = recompute(web);
  EXPECT_NEAR(q["bbox_diagonal"].get<double>(), rc.diagonal, 1e-9 * rc.diagonal);
  EXPECT_NEAR(q["figures"]["planarity"]["absolute"].get<double>(), rc.planarity,
              1e-9 * rc.diagonal);
  EXPECT_NEAR(q["figures"]["fairness_iii"]["absolute"].get<double>(), rc.fairness3,
              1e-9 * rc.diagonal);
  const double prox = maxDistanceToObj(rc.V, d / "wave.obj");
  EXPECT_NEAR(q["figures"]["proximity"]["absolute"].get<double>(), prox, 1e-9 * rc.diagonal);
  EXPECT_LE(q["figures"]["planarity"]["relative"].get<double>(), 0.009);
  EXPECT_LE(q["figures"]["fairness_iii"]["relative"].get<double>(), 0.01);
  EXPECT_LE(q["figures"]["proximity"]["relative"].get<double>(), 0.002);
  // check: the same figures recomputed by `hexweb check`.
  const Result chk = runHexweb("check " + (d / "out" / "web.json").string() + " --job " +
                               (d / "job.json").string() + " --json");
  ASSERT_EQ(chk.code, 0) << chk.err;
  const json cq = json::parse(chk.out);
  EXPECT_NEAR(cq["figures"]["planarity"]["absolute"].get<double>(),
              q["figures"]["planarity"]["absolute"].get<double>(), 1e-12);
}

// Paper Sec. 3.1 on a lattice whose counts are known in closed form: the parallelogram
// n1 x n2 (n1 <= n2) has n1·n2 vertices, (n1-2)(n2-2) of them interior; L1 (i const) has n1
// polylines of n2 vertices, L2 n2 of n1, and L3 (i+j const) n1+n2-1 polylines whose lengths rise
// 1..n1, stay n1 (n2-n1+1 times) and fall again, so that over its n1+n2-7 polylines with more
// than 3 vertices Σ(n-3) = (n1-3)(n2-3). C_planar(L) = #vertices - 3·#planes over the polylines
// with more than 3 vertices; d.o.f. = 3#V - Σ C_planar >= 3·#planes.
TEST(Cli, DofPrintsPaperCounts) {
  TempDir d;
  writeWaveObj(d / "wave.obj");
  const long n1 = 14, n2 = 19;
  std::string job = planarJob("wave.obj", 400);
  const std::string footprint = "\"domain\": \"footprint\", \"vertices\": 400";
  job.replace(job.find(footprint), footprint.size(),
              "\"domain\": \"parallelogram\", \"size\": [" + std::to_string(n1) + ", " +
                  std::to_string(n2) + "]");
  write(d / "job.json", job);
  const Result r = runHexweb("dof " + (d / "job.json").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  const long V = n1 * n2;
  EXPECT_EQ(j["vertices"].get<long>(), V);
  EXPECT_EQ(j["interior_vertices"].get<long>(), (n1 - 2) * (n2 - 2));
  const long planes[3] = {n1, n2, n1 + n2 - 7};
  const long conditions[3] = {n1 * (n2 - 3), n2 * (n1 - 3), (n1 - 3) * (n2 - 3)};
  ASSERT_EQ(j["by_property"].size(), 3u);
  long C = 0, P = 0, incidences = 0;
  for (int r3 = 0; r3 < 3; ++r3) {
    const json& line = j["by_property"][r3];
    EXPECT_EQ(line["polylines"].get<long>(), planes[r3]) << "L" << r3 + 1;
    EXPECT_EQ(line["conditions"].get<long>(), conditions[r3]) << "L" << r3 + 1;
    C += conditions[r3], P += planes[r3], incidences += conditions[r3] + 3 * planes[r3];
  }
  EXPECT_EQ(j["variables"].get<long>(), 3 * V);
  EXPECT_EQ(j["conditions"].get<long>(), C);         // 224 + 209 + 176
  EXPECT_EQ(j["remaining"].get<long>(), 3 * V - C);  // 189
  // The same count in the paper's unknowns: 3#V coordinates and 4 per plane (n, u), less one
  // condition per vertex in a plane and one |n| = 1 per plane.
  EXPECT_EQ(j["remaining"].get<long>(), 3 * V + 4 * P - incidences - P);
  EXPECT_GE(j["remaining"].get<long>(), 3 * P);  // 189 >= 177
}

// Paper Example 6 on the bundled Fig. 9 job (a cylinder lattice of m = 105 rows of n = 128
// vertices, L2 and L3 geodesic, every 6th L1 polyline horizontal): 2n(m-2) geodesic conditions,
// n-1 per horizontal polyline, d.o.f. = n(m+4) - (n-1)·h. The paper writes h = ⌊m/k⌋, which
// counts the selected polylines when k divides m; here k = 6 selects the indices 0, 6, ..., 102:
// h = ⌈105/6⌉ = 18.
TEST(Cli, DofOfTheBundledCylinderJobIsExample6) {
  const Result r =
      runHexweb("dof " + (kModels / "jobs" / "fig09_cylinder_weave.json").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  const long n = 128, m = 105, h = 18;
  EXPECT_EQ(j["vertices"].get<long>(), n * m);
  EXPECT_EQ(j["interior_vertices"].get<long>(), n * (m - 2));
  ASSERT_EQ(j["by_property"].size(), 3u);
  EXPECT_EQ(j["by_property"][0]["conditions"].get<long>(), n * (m - 2));  // geodesic L2
  EXPECT_EQ(j["by_property"][1]["conditions"].get<long>(), n * (m - 2));  // geodesic L3
  EXPECT_EQ(j["by_property"][2]["conditions"].get<long>(), (n - 1) * h);  // horizontal L1
  EXPECT_EQ(j["by_property"][2]["polylines"].get<long>(), h);
  EXPECT_EQ(j["variables"].get<long>(), 3 * n * m);
  EXPECT_EQ(j["remaining"].get<long>(), n * (m + 4) - (n - 1) * h);  // 11666
}

TEST(Cli, BadInputExitsTwoAndWritesNothing) {
  TempDir d;
  writeWaveObj(d / "wave.obj");
  struct Case {
    std::string name, content, expect;
  };
  const std::vector<Case> cases = {
      {"malformed.json", "{ \"format\": ", "malformed.json"},
      {"unknown.json", planarJob("wave.obj", 300).replace(1, 0, "\"colour\": 1, "), "colour"},
      {"missing.json", planarJob("nowhere.obj", 300), "nowhere.obj"},
      {"weight.json",
       [&] {
         std::string s = planarJob("wave.obj", 300);
         s.replace(s.find("\"weight\": 9"), 11, "\"weight\": 0");
         return s;
       }(),
       "weight"},
      {"family.json",
       [&] {
         std::string s = planarJob("wave.obj", 300);
         s.replace(s.find("\"family\": 1"), 11, "\"family\": 4");
         return s;
       }(),
       "family"},
  };
  for (const auto& c : cases) {
    write(d / c.name, c.content);
    const Result r = runHexweb("run " + (d / c.name).string() + " -o " + (d / "out").string());
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(d / "out")) << c.name;
  }
  // NaN in a mesh.
  write(d / "nan.obj", "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n");
  write(d / "nanjob.json", planarJob("nan.obj", 300));
  Result r = runHexweb("run " + (d / "nanjob.json").string() + " -o " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("nan.obj"), std::string::npos) << r.err;
  // A degenerate (zero-area) surface.
  write(d / "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  write(d / "flatjob.json", planarJob("flat.obj", 300));
  r = runHexweb("run " + (d / "flatjob.json").string() + " -o " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("flat.obj"), std::string::npos) << r.err;
  // A lattice with no interior vertex.
  std::string tiny = planarJob("wave.obj", 300);
  tiny.replace(tiny.find("\"domain\": \"footprint\", \"vertices\": 300"),
               std::string("\"domain\": \"footprint\", \"vertices\": 300").size(),
               "\"domain\": \"triangle\", \"size\": [2]");
  write(d / "tiny.json", tiny);
  r = runHexweb("run " + (d / "tiny.json").string() + " -o " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("interior"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));
  // An output path that is a file.
  write(d / "file", "x");
  write(d / "good.json", planarJob("wave.obj", 300));
  r = runHexweb("run " + (d / "good.json").string() + " -o " + (d / "file").string());
  EXPECT_EQ(r.code, 2) << r.err;
}

// Properties that cannot apply to the job's lattice or reference (issue 3): exit code 2, a
// message naming the job file and the field, and no output folder.
TEST(Cli, PropertiesThatCannotApplyExitTwoAndWriteNothing) {
  TempDir d;
  writeWaveObj(d / "wave.obj");
  const std::string dome = (kModels / "surfaces" / "dome.igs").string();
  struct Case {
    std::string name, content;
    std::vector<std::string> expect;  // substrings of the message
  };
  const std::vector<Case> cases = {
      // A 3 x 3 parallelogram: every family-1 polyline has 3 vertices, a circle needs 4.
      {"short.json",
       R"({ "format": "hexweb-job/1", "reference": { "surface": "wave.obj" },
            "lattice": { "domain": "parallelogram", "size": [3, 3] },
            "properties": [ { "family": 2, "property": "geodesic" },
                            { "family": 1, "property": "circular" } ] })",
       {"short.json: properties[1]: ", "selects no polyline with at least 4 vertices"}},
      // A cylinder lattice needs a reference with two boundary loops; the dome is a disk.
      {"cylinder.json",
       R"({ "format": "hexweb-job/1", "reference": { "surface": ")" + dome + R"(" },
            "lattice": { "domain": "cylinder", "size": [12, 4] } })",
       {"cylinder.json: lattice.domain: ", "two boundary loops", "dome.igs has 1"}},
      {"every0.json",
       R"({ "format": "hexweb-job/1", "reference": { "surface": "wave.obj" },
            "lattice": { "vertices": 300 },
            "properties": [ { "family": 1, "property": "planar", "every": 0 } ] })",
       {"every0.json: properties[0].every: expected an integer >= 1, got 0"}},
      {"family4.json",
       R"({ "format": "hexweb-job/1", "reference": { "surface": "wave.obj" },
            "lattice": { "vertices": 300 },
            "properties": [ { "family": 4, "property": "planar" } ] })",
       {"family4.json: properties[0].family: expected 1, 2 or 3, got 4"}},
      {"hv.json",
       R"({ "format": "hexweb-job/1", "reference": { "surface": "wave.obj" },
            "lattice": { "vertices": 300 },
            "properties": [ { "family": 3, "property": "horizontal", "every": 4 },
                            { "family": 3, "property": "vertical", "every": 2 } ] })",
       {"hv.json: properties[1].property: expected a property compatible with properties[0] "
        "(horizontal on family 3, every 4, offset 0), got \"vertical\" on overlapping polylines "
        "(every 2, offset 0; both select the polylines with index 0 mod 4)"}},
  };
  for (const auto& c : cases) {
    write(d / c.name, c.content);
    const Result r = runHexweb("run " + (d / c.name).string() + " -o " + (d / "out").string());
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.err;
    for (const auto& e : c.expect)
      EXPECT_NE(r.err.find(e), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(d / "out")) << c.name;
  }
}

// The same job format, untouched, on bundled surfaces of every reference format (a new user's
// first try): thresholds of the paper's Fig. 11 row "4, 6" met, the optimizer improves the
// initial web, and planarity/fairness agree with an independent recomputation.
class NewSurfaces : public ::testing::TestWithParam<const char*> {};

TEST_P(NewSurfaces, PlanarWebMeetsFig11Row46) {
  TempDir d;
  const fs::path surface = kModels / "surfaces" / GetParam();
  ASSERT_TRUE(fs::exists(surface)) << surface;
  write(d / "job.json", planarJob(surface.string(), 1500));
  const Result r =
      runHexweb("run " + (d / "job.json").string() + " -o " + (d / "out").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const json q = readJson(d / "out" / "quality.json");
  const json web = readJson(d / "out" / "web.json");
  EXPECT_GE(q["vertices"].get<int>(), 1500);
  const auto& f = q["figures"];
  EXPECT_LE(f["planarity"]["relative"].get<double>(), 0.009) << GetParam();
  EXPECT_LE(f["fairness_iii"]["relative"].get<double>(), 0.01) << GetParam();
  EXPECT_LE(f["proximity"]["relative"].get<double>(), 0.002) << GetParam();
  // The start (closest points of the flat lattice, the default for planar jobs) is not planar
  // and not a trivial planar web (paper Sec. 2); the optimizer makes it planar and keeps it
  // non-trivial.
  EXPECT_LT(f["planarity"]["relative"].get<double>(),
            0.1 * q["initial_figures"]["planarity"]["relative"].get<double>())
      << GetParam() << ": the optimizer did not planarize the web";
  ASSERT_TRUE(q["triviality"].is_object()) << GetParam();
  EXPECT_FALSE(q["triviality"]["trivial"].get<bool>()) << GetParam();
  const json& terms = q["solver"]["terms"];
  EXPECT_LT(q["solver"]["final_energy"].get<double>(), q["solver"]["initial_energy"].get<double>());
  EXPECT_EQ(terms.size(), 5u);
  const Recomputed rc = recompute(web);
  EXPECT_NEAR(f["planarity"]["absolute"].get<double>(), rc.planarity, 1e-9 * rc.diagonal);
  EXPECT_NEAR(f["fairness_iii"]["absolute"].get<double>(), rc.fairness3, 1e-9 * rc.diagonal);
  if (surface.extension() == ".obj") {
    EXPECT_NEAR(f["proximity"]["absolute"].get<double>(), maxDistanceToObj(rc.V, surface),
                1e-9 * rc.diagonal);
  }
  // Every polyline asked to be planar carries its fitted plane, and its vertices lie near it.
  int withPlane = 0;
  for (const auto& pl : web["polylines"]) {
    if (!pl.contains("plane")) continue;
    ++withPlane;
    const Eigen::Vector3d n(pl["plane"]["n"][0], pl["plane"]["n"][1], pl["plane"]["n"][2]);
    const double dd = pl["plane"]["d"];
    EXPECT_NEAR(n.norm(), 1.0, 1e-9);
    for (int id : pl["vertices"]) EXPECT_LE(std::abs(n.dot(rc.V[id]) - dd), 0.009 * rc.diagonal);
  }
  EXPECT_GT(withPlane, 30);
}

INSTANTIATE_TEST_SUITE_P(Bundled, NewSurfaces,
                         ::testing::Values("dome.igs", "saddle.obj", "wave.stl", "hill.ply",
                                           "tower_top.step"),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (char& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

// Paper Example 5 style: a web through a closed boundary curve only (no surface), started in the
// curve's best-fit plane, with planar families, fairing and the boundary term in both variants.
TEST(Cli, WebThroughBoundaryCurveBothVariants) {
  TempDir d;
  json curve;
  curve["closed"] = true;
  const int n = 400;
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    pts.emplace_back(10 * std::cos(a), 7 * std::sin(a), 1.5 * std::cos(2 * a));
    curve["points"].push_back({pts.back().x(), pts.back().y(), pts.back().z()});
  }
  write(d / "boundary.json", curve.dump());
  for (const char* mode : {"closest", "tangent"}) {
    const std::string job = R"({ "format": "hexweb-job/1", "name": "ex5",
      "reference": { "boundary": "boundary.json" },
      "lattice": { "domain": "footprint", "vertices": 700 },
      "init": { "method": "pca-plane" },
      "properties": [ { "family": 1, "property": "planar", "weight": 1 },
                      { "family": 2, "property": "planar", "weight": 1 } ],
      "fairing": [ { "family": [1, 2, 3], "order": 2, "weight": 1 } ],
      "boundary": { "mode": ")" +
                            std::string(mode) + R"(", "weight": 10 } })";
    write(d / "job.json", job);
    const fs::path out = d / (std::string("out_") + mode);
    const Result r =
        runHexweb("run " + (d / "job.json").string() + " -o " + out.string() + " --quiet");
    ASSERT_EQ(r.code, 0) << mode << ": " << r.err;
    const json q = readJson(out / "quality.json");
    const json web = readJson(out / "web.json");
    const Recomputed rc = recompute(web);
    // Independent boundary figure: curve points to the web's boundary edges (edges of one
    // triangle only), brute force.
    std::map<std::pair<int, int>, int> edgeCount;
    for (const auto& t : web["triangles"])
      for (int k = 0; k < 3; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        edgeCount[std::minmax(a, b)] += 1;
      }
    // quality.json's figure: the maximum over 8000 arc-length samples of the curve
    // (oracle::arcLengthSamples) of the distance to the boundary edges.
    double worst = 0;
    for (const auto& p : hexweb::oracle::arcLengthSamples(pts, true, 8000)) {
      double best = 1e300;
      for (const auto& [e, c] : edgeCount)
        if (c == 1)
          best = std::min(best,
                          hexweb::oracle::pointSegmentDistance(p, rc.V[e.first], rc.V[e.second]));
      worst = std::max(worst, best);
    }
    const double reported = q["figures"]["boundary"]["absolute"];
    EXPECT_NEAR(reported, worst, 1e-9 * rc.diagonal) << mode;
    EXPECT_LE(q["figures"]["boundary"]["relative"].get<double>(),
              0.5 * q["initial_figures"]["boundary"]["relative"].get<double>())
        << mode << ": the boundary term did not pull the web to the curve";
    EXPECT_TRUE(q["figures"]["proximity"].is_null());
  }
}

// The ICP variant (paper Sec. 3, samples of the reference pulled to their closest web points):
// the web stays planar and the reported proximity agrees with a brute-force recomputation.
// (Alone it lets the web's rim drift past the reference's border; the paper pairs it with a
// boundary term.)
TEST(Cli, ReferenceToWebProximity) {
  TempDir d;
  writeWaveObj(d / "wave.obj");
  std::string job = planarJob("wave.obj", 600);
  job.replace(job.find("\"web-to-reference\""), std::string("\"web-to-reference\"").size(),
              "\"reference-to-web\", \"samples\": 3000");
  // Without a boundary term the rim creeps outward for hundreds of iterations at ~1% each (m_prox
  // 0.012 when the figures rule stops after 30, 0.0056 after 200); this test is about the
  // measurement, so it runs to the iteration limit as before the figures rule.
  job.insert(job.rfind('}'), R"(, "solver": { "stop": "energy" })");
  write(d / "job.json", job);
  const Result r =
      runHexweb("run " + (d / "job.json").string() + " -o " + (d / "out").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const json q = readJson(d / "out" / "quality.json");
  const json web = readJson(d / "out" / "web.json");
  const Recomputed rc = recompute(web);
  EXPECT_LE(q["figures"]["planarity"]["relative"].get<double>(), 0.009);
  // In this mode m_prox is the expression of f_prox: the reference's distance to the web (paper
  // Fig. 11 caption), over the reference's tessellation vertices (the wave's own vertices) and
  // 20000 random samples of it. Brute force against the web's triangles bounds it from both
  // sides: at least the maximum over the wave's vertices (they are among the samples), at most
  // the supremum over the wave, bounded above by oracle::maxDistanceUpperBound (the distance to
  // one web triangle is convex, so on a piece of a wave triangle at most its value at a corner).
  TriangleMesh webMesh;
  webMesh.V = rc.V;
  for (const auto& t : web["triangles"]) webMesh.F.push_back({t[0], t[1], t[2]});
  const TriangleMesh wave = readObj(d / "wave.obj");
  const double atVertices = maxDistanceToMesh(wave.V, webMesh);
  const double upper = hexweb::oracle::maxDistanceUpperBound(wave, webMesh, 2);
  const double reported = q["figures"]["proximity"]["absolute"].get<double>();
  EXPECT_GE(reported, atVertices - 1e-9 * rc.diagonal);
  EXPECT_LE(reported, upper + 1e-9 * rc.diagonal);
  std::cout << "[ proximity ] reference-to-web: wave vertices " << atVertices << " <= reported "
            << reported << " <= bound " << upper << "\n";
  EXPECT_LE(q["figures"]["proximity"]["relative"].get<double>(), 0.01);
  const json& terms = q["solver"]["terms"];
  ASSERT_EQ(terms.size(), 5u);
  EXPECT_LT(terms[4]["final"].get<double>(), terms[4]["initial"].get<double>() + 1e-30);
}

// From a non-trivial start (closest-point projection onto the steep tower top: polylines far
// from planar), the optimizer reaches the paper's Fig. 11 row "4, 6".
TEST(Cli, PlanarizesANonTrivialStart) {
  TempDir d;
  std::string job = planarJob((kModels / "surfaces" / "tower_top.step").string(), 2000);
  job.insert(job.find("\"lattice\""), "\"init\": { \"method\": \"closest\" }, ");
  write(d / "job.json", job);
  const Result r =
      runHexweb("run " + (d / "job.json").string() + " -o " + (d / "out").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const json q = readJson(d / "out" / "quality.json");
  const auto& f = q["figures"];
  const double before = q["initial_figures"]["planarity"]["relative"];
  EXPECT_GT(before, 0.009) << "the start should violate the planarity threshold";
  EXPECT_LE(f["planarity"]["relative"].get<double>(), 0.009);
  EXPECT_LE(f["planarity"]["relative"].get<double>(), 0.1 * before);
  EXPECT_LE(f["fairness_iii"]["relative"].get<double>(), 0.01);
  EXPECT_LE(f["proximity"]["relative"].get<double>(), 0.002);
  const Recomputed rc = recompute(readJson(d / "out" / "web.json"));
  EXPECT_NEAR(f["planarity"]["absolute"].get<double>(), rc.planarity, 1e-9 * rc.diagonal);
}

// The Fig. 4 triviality test in the summaries: a projected start optimized a little stays a
// trivial planar web (`hexweb run` warns on stderr), a closest-point start does not; the
// sampled Fig. 5 web of `hexweb planar` is not trivial.
TEST(Cli, ReportsTheFig4TrivialityTest) {
  TempDir d;
  const std::string saddle = (kModels / "surfaces" / "saddle.obj").string();
  // A job may ask for the trivial web (init "project"); without an init block a planar job
  // starts from closest points and ends non-trivial (io/README.md, Defaults).
  for (const std::string init : {"project", "closest", ""}) {
    std::string job = planarJob(saddle, 400);
    if (!init.empty())
      job.insert(job.find("\"lattice\""), "\"init\": { \"method\": \"" + init + "\" }, ");
    // "Optimized a little": from the trivial start, longer solves may leave the trivial state
    // (the default solver, measured: spread 0.0092 > 0.005 after 9 iterations).
    if (init == "project")
      job.insert(job.find("\"lattice\""), "\"solver\": { \"max_iterations\": 2 }, ");
    write(d / "job.json", job);
    const fs::path out = d / (init.empty() ? "default" : init);
    const Result r =
        runHexweb("run " + (d / "job.json").string() + " -o " + out.string() + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const json t = json::parse(r.out)["triviality"];
    ASSERT_TRUE(t.is_object()) << r.out;
    EXPECT_EQ(readJson(out / "quality.json")["triviality"], t);
    const bool projected = init == "project";
    EXPECT_EQ(readText(out / "report.md").find("trivial planar web") != std::string::npos,
              projected);
    EXPECT_EQ(t["trivial"].get<bool>(), projected) << t.dump();
    EXPECT_EQ(r.err.find("Warning: this is a trivial planar web") != std::string::npos, projected)
        << r.err;
    EXPECT_NE(r.err.find(projected ? "Fig. 4 triviality test: TRIVIAL"
                                   : "Fig. 4 triviality test: not trivial"),
              std::string::npos)
        << r.err;
  }
  const Result p =
      runHexweb("planar " + (kModels / "planar" / "fig05_normal_planes.json").string() + " -o " +
                (d / "planar").string() + " --json --quiet");
  ASSERT_EQ(p.code, 0) << p.err;
  const json t = json::parse(p.out)["quality"]["triviality"];
  EXPECT_EQ(t["verdict"], "not trivial") << t.dump();
  EXPECT_GT(t["quantile_spread"].get<double>(), 0.05);
  EXPECT_EQ(readJson(d / "planar" / "quality.json")["triviality"], t);
}
