// The paper's Fig. 11 reproduced (issue 3, "what it must show" 1): `hexweb table` on the bundled
// manifest models/fig11.json runs every row's job; each row must have at least the paper's
// vertex count, a figure at or below the paper's in every column the paper gives (relative), the
// paper's weights, figures equal to the row's own quality.json and to an independent
// recomputation from the row's web.json (tests/oracles.h: κg, planarity, circularity, fairness
// exactly; proximity against OBJ references by brute force, exactly or bounded from below;
// m_bdry of a curve file on the web exactly), and non-trivial planar rows (Fig. 4).
// Every row runs twice, to its own stop and to the paper's figures: about 60 s.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/apps/web_json.h"
#include "tests/oracles.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kHexweb = std::string(HEXWEB_BINARY_DIR) + "/bin/hexweb";
const fs::path kManifest = fs::path(HEXWEB_SOURCE_DIR) / "models" / "fig11.json";

// The optimized web's file of a run folder: "web-untrimmed.json" / "quality-untrimmed.json" when
// the job trimmed (web.json is then the trimmed result), else the file itself.
std::filesystem::path untrimmedOf(const std::filesystem::path& dir, const std::string& name) {
  const std::filesystem::path p = dir / name;
  const std::filesystem::path u = dir / (p.stem().string() + "-untrimmed" + p.extension().string());
  return std::filesystem::exists(u) ? u : p;
}

json readJson(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

namespace oracle = hexweb::oracle;

// The proximity and boundary modes of a bundled job: as it says, else the documented defaults
// (io/README.md, "Defaults"): boundary on-web on a footprint lattice, tangent on a cylinder,
// closest on another fixed domain; proximity reference-to-web when the boundary is the surface's
// own border in on-web mode, else web-to-reference.
struct Modes {
  std::string proximity, boundary;
};
Modes modesOf(const json& job) {
  Modes m;
  const std::string domain =
      job.contains("lattice") ? job["lattice"].value("domain", "footprint") : "footprint";
  if (job.contains("boundary"))
    m.boundary = job["boundary"].value("mode", domain == "footprint"  ? "on-web"
                                               : domain == "cylinder" ? "tangent"
                                                                      : "closest");
  const bool surfaceBorder = job["reference"].value("boundary", "") == "surface-boundary";
  if (job.contains("proximity"))
    m.proximity = job["proximity"].value(
        "mode", surfaceBorder && m.boundary == "on-web" ? "reference-to-web" : "web-to-reference");
  return m;
}

// The job's fairing entries (default: families 1, 2, 3 with order 3): families per order.
std::map<int, std::vector<int>> fairingOf(const json& job) {
  std::map<int, std::vector<int>> f;
  if (!job.contains("fairing")) return {{3, {1, 2, 3}}};
  for (const auto& e : job["fairing"]) {
    std::vector<int> fam;
    if (e["family"].is_array())
      fam = e["family"].get<std::vector<int>>();
    else
      fam = {e["family"].get<int>()};
    auto& into = f[e.value("order", 3)];
    into.insert(into.end(), fam.begin(), fam.end());
  }
  return f;
}

// Checks one row's figures (absolute) against the recomputation from its untrimmed web.json.
void checkAgainstOracle(const json& quality, const oracle::Web& web, const fs::path& jobFile) {
  const json job = readJson(jobFile);
  const json& f = quality["figures"];
  const double D = web.diagonal();
  EXPECT_NEAR(quality["bbox_diagonal"].get<double>(), D, 1e-9 * D);
  const auto same = [&](const char* name, const oracle::PerFamily& mine, double scale) {
    SCOPED_TRACE(name);
    const bool asked = mine.overall() >= 0;
    const bool reported = f.contains(name) && !f[name].is_null();
    ASSERT_EQ(reported, asked) << "quality.json and the web's properties disagree";
    if (!asked) return;
    EXPECT_NEAR(f[name]["absolute"].get<double>(), mine.overall(), 1e-9 * D * scale);
    const json perFamily = f[name].value("per_family", json::object());
    for (int r = 0; r < 3; ++r) {
      const std::string L = "L" + std::to_string(r + 1);
      const bool has = perFamily.contains(L) && !perFamily[L].is_null();
      EXPECT_EQ(has, mine.family[r] >= 0) << L;
      if (has && mine.family[r] >= 0) {
        EXPECT_NEAR(perFamily[L]["absolute"].get<double>(), mine.family[r], 1e-9 * D * scale) << L;
      }
    }
  };
  same("max_kappa_g", oracle::maxKappaG(web), 1.0 / (D * D));
  same("planarity", oracle::planarity(web), 1.0);
  same("circularity", oracle::circularity(web), 1.0);
  const auto fairing = fairingOf(job);
  for (int order : {2, 3}) {
    const auto it = fairing.find(order);
    same(order == 2 ? "fairness_ii" : "fairness_iii",
         it == fairing.end() ? oracle::PerFamily{} : oracle::fairness(web, it->second, order), 1.0);
  }

  // Distances, where the reference is a mesh (OBJ) or a curve file, by brute force.
  const Modes modes = modesOf(job);
  const fs::path dir = jobFile.parent_path();
  const std::string surface = job["reference"].value("surface", "");
  if (!modes.proximity.empty() && fs::path(surface).extension() == ".obj") {
    SCOPED_TRACE("proximity " + modes.proximity);
    const oracle::Mesh ref = oracle::readObj(dir / surface);
    const double reported = f["proximity"]["absolute"].get<double>();
    if (modes.proximity == "web-to-reference") {
      const double mine = oracle::maxDistanceToMesh(web.V, ref);
      EXPECT_NEAR(reported, mine, 1e-9 * D);
      std::cout << "[ fig11 ] " << jobFile.filename() << ": proximity " << reported
                << ", recomputed " << mine << "\n";
    } else {
      // The reference's vertices are among its samples: a lower bound.
      const double atVertices = oracle::maxDistanceToMesh(ref.V, web.mesh());
      EXPECT_GE(reported, atVertices - 1e-9 * D);
      std::cout << "[ fig11 ] " << jobFile.filename() << ": proximity " << reported
                << " >= at the reference's vertices " << atVertices << "\n";
    }
  }
  const std::string curveFile = job["reference"].value("boundary", "");
  if (modes.boundary == "on-web" && fs::path(curveFile).extension() == ".json") {
    SCOPED_TRACE("boundary on-web");
    const json cj = readJson(dir / curveFile);
    std::vector<Eigen::Vector3d> curve;
    for (const auto& p : cj["points"]) curve.emplace_back(p[0], p[1], p[2]);
    const bool closed = cj.value("closed", false);
    // quality.json's figure: the maximum over 8000 arc-length samples of the curve of the
    // distance to the web's triangles; the same samples (oracle::arcLengthSamples) by brute force.
    const double mine =
        oracle::maxDistanceToMesh(oracle::arcLengthSamples(curve, closed, 8000), web.mesh());
    const double reported = f["boundary"]["absolute"].get<double>();
    EXPECT_NEAR(reported, mine, 1e-9 * D);
    std::cout << "[ fig11 ] " << jobFile.filename() << ": boundary " << reported << ", recomputed "
              << mine << "\n";
  }
}

}  // namespace

TEST(Fig11, EveryRowMeetsThePaperWithItsWeights) {
  const fs::path out = fs::temp_directory_path() / ("hexweb_fig11_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd = kHexweb + " table " + kManifest.string() + " -o " + out.string() +
                          " --quiet > " + out.string() + ".log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << out << ".log";
  const json manifest = readJson(kManifest);
  const json table = readJson(out / "fig11.json");
  ASSERT_EQ(table["rows"].size(), manifest["rows"].size());
  ASSERT_EQ(table["rows"].size(), 6u);  // Figs. 1, 4/6, 7/8, 9, 10, 14
  for (size_t k = 0; k < table["rows"].size(); ++k) {
    const json& row = table["rows"][k];
    const std::string fig = row["figure"];
    SCOPED_TRACE("Fig. " + fig);
    const json& ours = row["ours"];
    const json& paper = row["paper"];
    EXPECT_GE(ours["vertices"].get<int>(), paper["vertices"].get<int>());
    // The table compares the optimized web with the paper (before trimming: m_bdry is the curve
    // on the web).
    const json quality =
        readJson(untrimmedOf(out / row["output"].get<std::string>(), "quality.json"));
    EXPECT_EQ(quality["vertices"].get<int>(), ours["vertices"].get<int>());
    checkAgainstOracle(
        quality,
        oracle::readWebJson(untrimmedOf(out / row["output"].get<std::string>(), "web.json")),
        kManifest.parent_path() / manifest["rows"][k]["job"].get<std::string>());
    for (const auto& [name, limit] : paper["figures"].items()) {
      if (limit.is_null()) continue;
      SCOPED_TRACE(name);
      ASSERT_FALSE(ours["figures"][name].is_null()) << "we do not measure a column the paper has";
      const double mine = ours["figures"][name];
      EXPECT_LE(mine, limit.get<double>());
      EXPECT_EQ(mine, quality["figures"][name]["relative"].get<double>());
      // The weight of the term behind the column is the paper's.
      ASSERT_FALSE(ours["weights"][name].is_null());
      ASSERT_EQ(ours["weights"][name].size(), 1u);
      EXPECT_DOUBLE_EQ(ours["weights"][name][0].get<double>(),
                       paper["weights"][name].get<double>());
    }
    // The planar rows are non-trivial planar webs (paper Sec. 2, Fig. 4): not a projected line
    // web, which would meet the loose thresholds on any surface.
    if (fig == "4, 6" || fig == "14") {
      ASSERT_TRUE(row["triviality"].is_object());
      EXPECT_FALSE(row["triviality"]["trivial"].get<bool>());
      EXPECT_GE(row["triviality"]["quantile_spread"].get<double>(), 5e-3);
      EXPECT_EQ(quality["triviality"]["trivial"], false);
    } else {
      EXPECT_TRUE(row["triviality"].is_null()) << "a geodesic row has no planes in two families";
    }
    EXPECT_TRUE(row["meets"].get<bool>()) << row["verdict"];
    EXPECT_GT(row["median_seconds"].get<double>(), 0.0);
  }
  std::ifstream md(out / "FIG11.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| 10 | paper | 12537 | 210 |"), std::string::npos);
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}
