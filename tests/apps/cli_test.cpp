// The hexweb command line end to end: runs the real binary on jobs written by the test and on
// the bundled surfaces, and recomputes the reported figures independently from web.json.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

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

// Independent figures from web.json: planarity by PCA per polyline, fairness III, bbox.
struct Recomputed {
  double diagonal = 0, planarity = 0, fairness3 = 0;
  std::vector<Eigen::Vector3d> V;
};

Recomputed recompute(const json& web) {
  Recomputed r;
  for (const auto& v : web.at("vertices")) r.V.emplace_back(v[0], v[1], v[2]);
  Eigen::Vector3d lo = r.V[0], hi = r.V[0];
  for (const auto& p : r.V) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  r.diagonal = (hi - lo).norm();
  for (const auto& pl : web.at("polylines")) {
    std::vector<Eigen::Vector3d> P;
    for (int id : pl.at("vertices")) P.push_back(r.V.at(id));
    const bool closed = pl.value("closed", false);
    const int n = static_cast<int>(P.size());
    for (int s = 0; s + 3 < n || (closed && s < n && n >= 4); ++s) {
      auto at = [&](int k) { return P[(s + k) % n]; };
      r.fairness3 = std::max(r.fairness3, (at(0) - 3 * at(1) + 3 * at(2) - at(3)).norm());
    }
    if (n < 4) continue;
    Eigen::MatrixXd M(n, 3);
    for (int k = 0; k < n; ++k) M.row(k) = P[k].transpose();
    const Eigen::RowVector3d mean = M.colwise().mean();
    M.rowwise() -= mean;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeThinV);
    const Eigen::Vector3d nrm = svd.matrixV().col(2);
    r.planarity = std::max(r.planarity, (M * nrm).cwiseAbs().maxCoeff());
  }
  return r;
}

// Brute-force distance from points to an OBJ triangle mesh (no acceleration structure).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> V;
  std::vector<std::array<int, 3>> F;
};

TriangleMesh readObj(const fs::path& obj) {
  TriangleMesh m;
  std::ifstream in(obj);
  std::string tag;
  while (in >> tag) {
    if (tag == "v") {
      double x, y, z;
      in >> x >> y >> z;
      m.V.emplace_back(x, y, z);
    } else if (tag == "f") {
      int a, b, c;
      in >> a >> b >> c;
      m.F.push_back({a - 1, b - 1, c - 1});
    }
  }
  return m;
}

double maxDistanceToMesh(const std::vector<Eigen::Vector3d>& pts, const TriangleMesh& mesh);

double maxDistanceToObj(const std::vector<Eigen::Vector3d>& pts, const fs::path& obj) {
  return maxDistanceToMesh(pts, readObj(obj));
}

// Brute force: every point against every triangle.
double maxDistanceToMesh(const std::vector<Eigen::Vector3d>& pts, const TriangleMesh& mesh) {
  const auto& V = mesh.V;
  const auto& F = mesh.F;
  auto segDist = [](const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (a + t * ab - p).norm();
  };
  double worst = 0;
  for (const auto& p : pts) {
    double best = 1e300;
    for (const auto& f : F) {
      const Eigen::Vector3d a = V[f[0]], b = V[f[1]], c = V[f[2]];
      const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
      const Eigen::Vector3d q = p - n.dot(p - a) * n;
      // Inside test by barycentric signs.
      const double s1 = (b - a).cross(q - a).dot(n), s2 = (c - b).cross(q - b).dot(n),
                   s3 = (a - c).cross(q - c).dot(n);
      double d = (s1 >= 0 && s2 >= 0 && s3 >= 0)
                     ? std::abs(n.dot(p - a))
                     : std::min({segDist(p, a, b), segDist(p, b, c), segDist(p, c, a)});
      best = std::min(best, d);
    }
    worst = std::max(worst, best);
  }
  return worst;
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

TEST(Cli, DofPrintsPaperCounts) {
  TempDir d;
  writeWaveObj(d / "wave.obj");
  write(d / "job.json", planarJob("wave.obj", 400));
  const Result r = runHexweb("dof " + (d / "job.json").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["variables"].get<long>(), 3 * j["vertices"].get<long>());
  EXPECT_EQ(j["remaining"].get<long>(), j["variables"].get<long>() - j["conditions"].get<long>());
  // Sec. 3.1: three planar families leave at least 3 d.o.f. per plane.
  EXPECT_GT(j["remaining"].get<long>(), 0);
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
    std::vector<Eigen::Vector3d> dense;
    for (int k = 0; k < n; ++k)
      for (int s = 0; s < 64; ++s)
        dense.push_back(pts[k] + (pts[(k + 1) % n] - pts[k]) * (s / 64.0));
    double worst = 0;
    for (const auto& p : dense) {
      double best = 1e300;
      for (const auto& [e, c] : edgeCount) {
        if (c != 1) continue;
        const Eigen::Vector3d a = rc.V[e.first], b = rc.V[e.second], ab = b - a;
        const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (a + t * ab - p).norm());
      }
      worst = std::max(worst, best);
    }
    const double reported = q["figures"]["boundary"]["absolute"];
    // quality.json samples the curve at 2000 equally spaced points, the test 64 points per
    // segment (25600): the reported maximum is at most the denser one and close to it.
    EXPECT_LE(reported, worst * (1 + 1e-9)) << mode;
    EXPECT_GE(reported, 0.95 * worst) << mode;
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
  // Fig. 11 caption). Recomputed from the wave's vertices and triangle centroids against the
  // web's triangles, by brute force; quality.json uses 20000 random samples, so the two maxima
  // agree closely but not exactly.
  TriangleMesh webMesh;
  webMesh.V = rc.V;
  for (const auto& t : web["triangles"]) webMesh.F.push_back({t[0], t[1], t[2]});
  const TriangleMesh wave = readObj(d / "wave.obj");
  std::vector<Eigen::Vector3d> probes = wave.V;
  for (const auto& f : wave.F) probes.push_back((wave.V[f[0]] + wave.V[f[1]] + wave.V[f[2]]) / 3.0);
  const double brute = maxDistanceToMesh(probes, webMesh);
  const double reported = q["figures"]["proximity"]["absolute"].get<double>();
  EXPECT_GT(reported, 0.8 * brute);
  EXPECT_LT(reported, 1.25 * brute);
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
