// The local planarity functional f̃_planar (paper Sec. 3.1) end to end: `"form": "local"` on a
// small lattice makes the polylines planar (PCA planarity recomputed from web.json), `hexweb dof`
// counts its conditions, and a bad form is refused with the file and field named.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

#include "cli_helpers.h"

using namespace hexweb::cli13;
using nlohmann::json;

namespace {

std::string localJob(const std::string& surface, int vertices, const std::string& form) {
  return R"({ "format": "hexweb-job/1", "name": "local-planar",
    "reference": { "surface": ")" +
         surface + R"(" },
    "lattice": { "domain": "footprint", "vertices": )" +
         std::to_string(vertices) + R"( },
    "init": { "method": "closest" },
    "properties": [ { "family": 1, "property": "planar", "form": ")" +
         form + R"(", "weight": 9 },
                    { "family": 2, "property": "planar", "form": ")" +
         form + R"(", "weight": 9 },
                    { "family": 3, "property": "planar", "form": ")" +
         form + R"(", "weight": 9 } ],
    "fairing": [ { "family": [1, 2, 3], "order": 3, "weight": 0.01 } ],
    "proximity": { "weight": 1 } })";
}

// Max over the polylines of web.json of the distance to their PCA plane, over the diagonal.
double relativePlanarity(const json& web) {
  std::vector<Eigen::Vector3d> V;
  for (const auto& v : web.at("vertices")) V.emplace_back(v[0], v[1], v[2]);
  Eigen::Vector3d lo = V[0], hi = V[0];
  for (const auto& p : V) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  double worst = 0.0;
  for (const auto& pl : web.at("polylines")) {
    if (pl.at("vertices").size() < 4) continue;
    std::vector<Eigen::Vector3d> P;
    for (const auto& v : pl.at("vertices")) P.push_back(V[v.get<int>()]);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : P) c += p;
    c /= static_cast<double>(P.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (const auto& p : P) C += (p - c) * (p - c).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
    const Eigen::Vector3d n = es.eigenvectors().col(0);
    for (const auto& p : P) worst = std::max(worst, std::abs(n.dot(p - c)));
  }
  return worst / (hi - lo).norm();
}

}  // namespace

TEST(LocalPlanarCli, RunMakesThePolylinesPlanar) {
  TempDir d;
  const std::string tower = (models() / "surfaces" / "tower_top.step").string();
  write(d / "job.json", localJob(tower, 600, "local"));
  const Result r =
      run("run " + (d / "job.json").string() + " -o " + (d / "out").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const json q = readJson(d / "out" / "quality.json");
  const double before = q["initial_figures"]["planarity"]["relative"];
  const double after = q["figures"]["planarity"]["relative"];
  EXPECT_GT(before, 0.009) << "the closest-point start on the tower top is far from planar";
  EXPECT_LE(after, 0.009);
  EXPECT_LE(after, 0.1 * before);
  // Independent: PCA planarity of web.json's polylines.
  const json web = readJson(d / "out" / "web.json");
  EXPECT_NEAR(relativePlanarity(web), after, 1e-9);
  // The local term is what ran (no plane variables), and web.json has the PCA planes.
  bool sawLocal = false;
  for (const auto& t : q["solver"]["terms"])
    sawLocal |= t["term"].get<std::string>().find("local") != std::string::npos;
  EXPECT_TRUE(sawLocal) << q["solver"]["terms"].dump();
  int planes = 0;
  for (const auto& pl : web["polylines"]) planes += pl.contains("plane") ? 1 : 0;
  EXPECT_GT(planes, 0);
}

TEST(LocalPlanarCli, DofCountsTheSameConditionsAsThePlaneForm) {
  TempDir d;
  const std::string saddle = (models() / "surfaces" / "saddle.obj").string();
  write(d / "local.json", localJob(saddle, 300, "local"));
  write(d / "plane.json", localJob(saddle, 300, "plane"));
  const Result a = run("dof " + (d / "local.json").string() + " --json");
  const Result b = run("dof " + (d / "plane.json").string() + " --json");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const json ja = json::parse(a.out), jb = json::parse(b.out);
  EXPECT_EQ(ja["conditions"], jb["conditions"]);
  EXPECT_GT(ja["conditions"].get<long>(), 0);
  EXPECT_NE(ja.dump().find("planar (local) L1"), std::string::npos) << ja.dump();
}

TEST(LocalPlanarCli, BadFormExitsTwoNamingFileAndField) {
  TempDir d;
  const std::string saddle = (models() / "surfaces" / "saddle.obj").string();
  write(d / "badform.json", localJob(saddle, 300, "lokal"));
  Result r = run("run " + (d / "badform.json").string() + " -o " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("badform.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("properties[0].form"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));
  // "form" on a property other than planar.
  std::string job = localJob(saddle, 300, "local");
  job.replace(job.find("\"planar\""), 8, "\"geodesic\"");
  write(d / "formgeo.json", job);
  r = run("run " + (d / "formgeo.json").string() + " -o " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("properties[0].form"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));
}

// The bundled fig06 job with the three families in the local form meets the paper's Fig. 11 row
// "4, 6" (models/fig11.json: >= 5155 vertices, m_planar <= 0.009, m_fair,III <= 0.01, m_prox <=
// 0.002) and stays a non-trivial planar web (Fig. 4). Measured: 5205 vertices, 1.4e-3, 1.1e-4,
// 7e-7, spread 0.051 (models/README.md).
TEST(LocalPlanarCli, Fig06InTheLocalFormMeetsTheFig11Row) {
  TempDir d;
  const Result r = run("run " + (models() / "jobs" / "fig06_planar_web_local.json").string() +
                       " -o " + (d / "out").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const json q = readJson(d / "out" / "quality.json");
  const json row = readJson(models() / "fig11.json")["rows"][1];
  ASSERT_EQ(row["figure"], "4, 6");
  EXPECT_GE(q["vertices"].get<int>(), row["paper"]["vertices"].get<int>());
  for (const char* f : {"planarity", "fairness_iii", "proximity"})
    EXPECT_LE(q["figures"][f]["relative"].get<double>(), row["paper"][f].get<double>()) << f;
  EXPECT_FALSE(q["triviality"]["trivial"].get<bool>());
  // Independent of the report: PCA planarity of web.json.
  EXPECT_LE(relativePlanarity(readJson(d / "out" / "web.json")), 0.009);
}
