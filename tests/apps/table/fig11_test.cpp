// The paper's Fig. 11 reproduced (issue 3, "what it must show" 1): `hexweb table` on the bundled
// manifest models/fig11.json runs every row's job; each row must have at least the paper's
// vertex count, a figure at or below the paper's in every column the paper gives (relative), the
// paper's weights, figures equal to the row's own quality.json, and non-trivial planar rows
// (Fig. 4). Every row runs twice, to its own stop and to the paper's figures: about 60 s.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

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
  for (const json& row : table["rows"]) {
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
