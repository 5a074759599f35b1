// A web evolution (paper Fig. 15): a cylinder web grown from a closed base curve and guide
// curves, without a reference surface, one family horizontal and two geodesic. Run by the
// `hexweb` binary on the bundled job (models/jobs/fig15_evolution.json) and on one nobody tuned
// for (a three-lobed base, three guides, tests/apps/evolution/trefoil_job.json, the same
// properties and weights). The figures are the test oracles' (tests/oracles.h), from web.json:
// κg of L2 and L3, the rings' height spread, the guides' distance to the web's triangles (the
// guides cut at the height the lowest one reaches, computed here from their files) and the
// base curve's distance to the first rim. What the run shows: the start (copies of the base
// curve stacked along the guides) has rings that are already horizontal and guides on it, but
// geodesic curvature κg·D > 0.5; the result keeps rings and guides and makes L2, L3 geodesic.
// Bad inputs exit 2 with the field named and nothing written.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "tests/apps/web_json.h"
#include "tests/apps/web_properties/cli_helpers.h"

using namespace hexweb::cli13;
using nlohmann::json;
namespace oracle = hexweb::oracle;

namespace {

std::vector<Eigen::Vector3d> curvePoints(const fs::path& file) {
  std::vector<Eigen::Vector3d> p;
  const json doc = readJson(file);
  for (const auto& q : doc.at("points")) p.emplace_back(q[0], q[1], q[2]);
  return p;
}

// A guide (rising in z from z = 0) up to height H, the last point interpolated.
std::vector<Eigen::Vector3d> upTo(const std::vector<Eigen::Vector3d>& g, double H) {
  std::vector<Eigen::Vector3d> out{g[0]};
  for (size_t k = 1; k < g.size(); ++k) {
    if (g[k].z() >= H) {
      const double f = (H - g[k - 1].z()) / (g[k].z() - g[k - 1].z());
      out.push_back(g[k - 1] + f * (g[k] - g[k - 1]));
      break;
    }
    out.push_back(g[k]);
  }
  return out;
}

// Max distance of the curve's samples to the polygon of the ring (its closed polyline).
double curveToRing(const std::vector<Eigen::Vector3d>& curve,
                   const std::vector<Eigen::Vector3d>& ring) {
  double worst = 0.0;
  for (const auto& x : oracle::arcLengthSamples(curve, true, 4000)) {
    double best = HUGE_VAL;
    for (size_t k = 0; k < ring.size(); ++k) {
      const Eigen::Vector3d a = ring[k], ab = ring[(k + 1) % ring.size()] - a;
      const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * ab - x).norm());
    }
    worst = std::max(worst, best);
  }
  return worst;
}

struct Evolved {
  double D = 0, kappaG = 0, horizontal = 0, guides = 0, base = 0, initialKappaG = 0;
  double bottom = 0, top = 0;  // heights of the first and last rims (means)
  int rings = 0, period = 0;
  bool ringsRise = true;  // each ring's mean height above the previous one's
};

// Runs the job into `dir` and measures the result against the base and guide files.
Evolved runEvolution(const fs::path& job, const fs::path& baseFile,
                     const std::vector<fs::path>& guideFiles, const TempDir& dir) {
  const Result r = run("run " + job.string() + " -o " + (dir / "out").string() + " -q");
  EXPECT_EQ(r.code, 0) << r.err;
  const oracle::Web w = oracle::readWebJson(dir / "out/web.json");
  Evolved e;
  e.D = w.diagonal();
  e.kappaG = std::max(oracle::maxKappaG(w).family[1], oracle::maxKappaG(w).family[2]);
  e.horizontal = oracle::planarity(w).family[0];
  e.period = w.period;
  std::vector<std::vector<Eigen::Vector3d>> guides;
  double H = HUGE_VAL;
  for (const auto& f : guideFiles) {
    guides.push_back(curvePoints(f));
    double top = 0;
    for (const auto& p : guides.back()) top = std::max(top, p.z());
    H = std::min(H, top);
  }
  for (const auto& g : guides)
    e.guides = std::max(e.guides, oracle::maxDistanceToMesh(
                                      oracle::arcLengthSamples(upTo(g, H), false, 400), w.mesh()));
  double previous = -HUGE_VAL;
  for (const auto& pl : w.polylines) {
    if (pl.family != 1) continue;
    double z = 0;
    for (const auto& p : w.points(pl)) z += p.z() / pl.vertices.size();
    if (e.rings == 0) {
      e.bottom = z;
      e.base = curveToRing(curvePoints(baseFile), w.points(pl));
    }
    e.ringsRise = e.ringsRise && z > previous + 0.1;
    previous = e.top = z;
    ++e.rings;
  }
  e.initialKappaG =
      readJson(dir / "out/quality.json")["initial_figures"]["max_kappa_g"]["relative"];
  return e;
}

fs::path evolutionModels() { return models() / "evolution"; }

TEST(Evolution, Fig15WebContainsTheGuidesWithHorizontalRingsAndGeodesics) {
  TempDir dir;
  const Evolved e = runEvolution(
      models() / "jobs/fig15_evolution.json", evolutionModels() / "fig15_base.json",
      {evolutionModels() / "fig15_guide_a.json", evolutionModels() / "fig15_guide_b.json"}, dir);
  // A cylinder web, 72 around, rows chosen for near-equilateral triangles up to 14 m: the
  // guides rise 14 and 15 m, the web reaches the height both reach.
  EXPECT_EQ(e.period, 72);
  EXPECT_EQ(e.rings, 19);
  EXPECT_TRUE(e.ringsRise);
  EXPECT_NEAR(e.bottom, 0.0, 0.05);
  // Nothing holds the last rim but the guides' top ends, which must lie on the web: it ends at
  // or a little past the height both guides reach (measured 14.3 m).
  EXPECT_GT(e.top, 13.9);
  EXPECT_LT(e.top, 15.0);
  // Issue 13 part 3: guides within 1e-3 of the diagonal, the horizontal family within 1e-3,
  // max κg·D <= 0.1; the start was far from geodesic.
  EXPECT_LT(e.guides / e.D, 1e-3);
  EXPECT_LT(e.horizontal / e.D, 1e-3);
  EXPECT_LT(e.kappaG * e.D, 0.1);
  EXPECT_GT(e.initialKappaG, 0.5);
  EXPECT_LT(e.base / e.D, 1e-3);  // the first rim follows the base curve
}

TEST(Evolution, UntunedThreeGuideEvolutionGetsTheSameQuality) {
  TempDir dir;
  const Evolved e = runEvolution(
      fs::path(HEXWEB_SOURCE_DIR) / "tests/apps/evolution/trefoil_job.json",
      evolutionModels() / "trefoil_base.json",
      {evolutionModels() / "trefoil_guide_a.json", evolutionModels() / "trefoil_guide_b.json",
       evolutionModels() / "trefoil_guide_c.json"},
      dir);
  EXPECT_EQ(e.period, 60);
  EXPECT_TRUE(e.ringsRise);
  EXPECT_GT(e.top, 9.9);
  EXPECT_LT(e.top, 11.0);
  EXPECT_LT(e.guides / e.D, 1e-3);
  EXPECT_LT(e.horizontal / e.D, 2e-3);  // measured 0.94e-3: three guides pull the rings more
  EXPECT_LT(e.kappaG * e.D, 0.1);
  EXPECT_GT(e.initialKappaG, 0.5);
  EXPECT_LT(e.base / e.D, 2e-3);
}

// A job of the bundled curves, changed by `edit`, must exit 2 with `message` and write nothing.
void expectRefused(const std::function<void(json&)>& edit, const std::string& message) {
  TempDir dir;
  json job = readJson(models() / "jobs/fig15_evolution.json");
  job["reference"]["base"] = (evolutionModels() / "fig15_base.json").string();
  job["reference"]["guides"] = {(evolutionModels() / "fig15_guide_a.json").string(),
                                (evolutionModels() / "fig15_guide_b.json").string()};
  edit(job);
  write(dir / "job.json", job.dump());
  const Result r = run("run " + (dir / "job.json").string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Evolution, BadInputsNameTheField) {
  expectRefused([](json& j) { j["reference"]["guides"][0] = "/nonexistent/guide.json"; },
                "reference.guides[0]: expected an existing file");
  expectRefused([](json& j) { j["reference"]["guides"] = json::array(); },
                "reference.guides: expected a non-empty array of curve files");
  expectRefused([](json& j) { j["reference"].erase("guides"); }, "reference.guides");
  // An open base curve, a guide that starts away from the base curve, one in the base plane.
  const TempDir curves;
  write(curves / "open.json", R"({"points": [[0,0,0],[10,0,0],[10,10,0]], "closed": false})");
  write(curves / "away.json", R"({"points": [[0,0,0],[0,0,10]]})");
  write(curves / "flat.json", R"({"points": [[-12.6,0,0],[-16,0,0]]})");
  expectRefused([&](json& j) { j["reference"]["base"] = (curves / "open.json").string(); },
                "reference.base: open.json: the base curve must be closed");
  expectRefused([&](json& j) { j["reference"]["guides"][1] = (curves / "away.json").string(); },
                "reference.guides[1]: away.json: guide 1 starts");
  expectRefused([&](json& j) { j["reference"]["guides"][1] = (curves / "flat.json").string(); },
                "reference.guides[1]: flat.json: guide 1 does not rise");
  // Contradictions with the other keys.
  expectRefused(
      [](json& j) { j["reference"]["surface"] = (models() / "surfaces/hill.ply").string(); },
      "reference.surface: expected no surface with reference.base");
  expectRefused([](json& j) { j["lattice"]["domain"] = "footprint"; },
                "lattice.domain: expected \"cylinder\" with reference.base");
  expectRefused(
      [](json& j) {
        j["init"] = {{"method", "closest"}};
      },
      "init.method: expected \"sweep\" or \"file\" with reference.base");
  expectRefused(
      [](json& j) {
        j["boundary"] = {{"mode", "on-web"}};
      },
      "boundary.mode: expected \"closest\" or \"tangent\" with reference.base");
  expectRefused([](json& j) { j["lattice"]["size"] = {72, 1}; }, "lattice.size");
  expectRefused([](json& j) { j["guides"] = {{"weight", -1}}; }, "guides.weight");
}

TEST(Evolution, GuidesBlockWithoutGuidesIsRefused) {
  TempDir dir;
  write(dir / "job.json", R"({"format": "hexweb-job/1",
    "reference": {"surface": ")" +
                              (models() / "surfaces/hill.ply").string() + R"("},
    "lattice": {"vertices": 200}, "guides": {"weight": 2}})");
  const Result r = run("run " + (dir / "job.json").string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("guides: expected no guides block without reference.guides"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
