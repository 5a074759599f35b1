// `hexweb table` end to end: the real binary on a two-row Fig. 11 manifest written by the test
// (a planar footprint web on the bundled saddle and a small geodesic hexagon web), with the
// paper's figures chosen so that one row meets them and the other does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kHexweb = std::string(HEXWEB_BINARY_DIR) + "/bin/hexweb";
const fs::path kSaddle = fs::path(HEXWEB_SOURCE_DIR) / "models" / "surfaces" / "saddle.obj";

struct Result {
  int code;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result runHexweb(const std::string& args) {
  static int counter = 0;
  const fs::path base = fs::temp_directory_path() / ("hexweb_table_" + std::to_string(::getpid()) +
                                                     "_" + std::to_string(counter++));
  const fs::path o = base.string() + ".out", e = base.string() + ".err";
  const int status =
      std::system((kHexweb + " " + args + " >" + o.string() + " 2>" + e.string()).c_str());
  Result r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(o), slurp(e)};
  fs::remove(o);
  fs::remove(e);
  return r;
}

void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

std::string sig3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> lines;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// The cells of a Markdown table line "| a | b |" (trimmed, without the outer bars).
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (size_t k = 1; k < line.size(); ++k) {
    if (line[k] == '|') {
      const size_t a = cur.find_first_not_of(' '), b = cur.find_last_not_of(' ');
      out.push_back(a == std::string::npos ? "" : cur.substr(a, b - a + 1));
      cur.clear();
    } else {
      cur += line[k];
    }
  }
  return out;
}

// The table line of row `figure`, `who` = "ours" or "paper".
std::vector<std::string> tableLine(const std::string& md, const std::string& figure,
                                   const std::string& who) {
  for (const std::string& l : splitLines(md))
    if (l.rfind("| " + figure + " | " + who + " |", 0) == 0) return cells(l);
  return {};
}

std::string verdictLine(const std::string& md, const std::string& figure) {
  for (const std::string& l : splitLines(md))
    if (l.rfind("- Fig. " + figure + " ", 0) == 0) return l;
  return "";
}

// Fig. 11 column order of FIG11.md, after Fig, who, #V, T: (figure, weight) pairs, speed-up.
const std::vector<std::string> kFigures = {"max_kappa_g", "planarity",    "circularity",
                                           "fairness_ii", "fairness_iii", "boundary",
                                           "proximity"};

class Table : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hexweb_table_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write(dir_ / "planar_job.json", R"({ "format": "hexweb-job/1", "name": "table-planar",
      "reference": { "surface": ")" + kSaddle.string() +
                                        R"(" },
      "lattice": { "domain": "footprint", "vertices": 300 },
      "properties": [ { "family": 1, "property": "planar", "weight": 9 },
                      { "family": 2, "property": "planar", "weight": 9 },
                      { "family": 3, "property": "planar", "weight": 9 } ],
      "fairing": [ { "family": [1, 2, 3], "order": 3, "weight": 0.01 } ],
      "proximity": { "mode": "web-to-reference", "weight": 1 } })");
    write(dir_ / "geodesic_job.json", R"({ "format": "hexweb-job/1", "name": "table-geodesic",
      "reference": { "surface": ")" + kSaddle.string() +
                                          R"(" },
      "lattice": { "domain": "hexagon", "size": [8], "spacing": 1.0 },
      "properties": [ { "family": 1, "property": "geodesic", "weight": 0.001 },
                      { "family": 2, "property": "geodesic", "weight": 0.001 },
                      { "family": 3, "property": "geodesic", "weight": 0.002 } ],
      "fairing": [ { "family": [1, 2, 3], "order": 2, "weight": 0.1 } ],
      "proximity": { "mode": "web-to-reference", "weight": 1 } })");
    write(dir_ / "fig11.json", manifest());
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Row "1": generous paper figures (met); row "2": a tiny max κg, more vertices and a
  // boundary figure the job does not measure (not met).
  static std::string manifest(const std::string& firstRowExtra = "") {
    return R"({ "format": "hexweb-fig11/1", "description": "test",
      "rows": [
        { "figure": "1", "job": "planar_job.json", "what": "planar web",)" +
           firstRowExtra + R"(
          "paper": { "vertices": 200, "seconds": 30,
                     "planarity": 0.009, "fairness_iii": 0.01, "proximity": 0.002 },
          "paper_weights": { "planarity": 9, "fairness_iii": 0.01, "proximity": 1 } },
        { "figure": "2, 3", "job": "geodesic_job.json", "what": "geodesic web",
          "paper": { "vertices": 7563, "seconds": 100,
                     "max_kappa_g": 1e-9, "fairness_ii": 0.5, "boundary": 0.0001 },
          "paper_weights": { "max_kappa_g": 6e-6, "fairness_ii": 0.1 } } ] })";
  }

  fs::path dir_;
};

TEST_F(Table, TwoRowsGiveATableWithOursAndPaperLines) {
  const fs::path out = dir_ / "out";
  const Result r =
      runHexweb("table " + (dir_ / "fig11.json").string() + " -o " + out.string() + " --repeat 3");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string md = slurp(out / "FIG11.md");
  EXPECT_EQ(r.out, md) << "the Markdown goes to stdout";
  for (const char* f : {"web.json", "web.obj", "quality.json", "report.md", "report.html"}) {
    EXPECT_TRUE(fs::is_regular_file(out / "planar_job" / f)) << f;
    EXPECT_TRUE(fs::is_regular_file(out / "geodesic_job" / f)) << f;
  }
  // Header.
  EXPECT_NE(md.find("hexweb 0.1.0"), std::string::npos);
  EXPECT_NE(md.find(" UTC"), std::string::npos);
  EXPECT_NE(md.find("cores"), std::string::npos);
  EXPECT_NE(md.find("--repeat 3"), std::string::npos) << "the command line";
  EXPECT_NE(md.find("| Fig | | #V | T [s] | T paper [s] | max κg | w | m_planar | w |"),
            std::string::npos);

  const json table = json::parse(slurp(out / "fig11.json"));
  ASSERT_EQ(table["rows"].size(), 2u);
  const struct {
    std::string figure, folder;
    std::vector<std::string> weights;  // per figure column of our line
  } rows[] = {{"1", "planar_job", {"", "9", "", "", "0.01", "", "1"}},
              {"2, 3", "geodesic_job", {"0.001/0.002", "", "", "0.1", "", "", "1"}}};
  for (size_t k = 0; k < 2; ++k) {
    SCOPED_TRACE(rows[k].figure);
    const std::vector<std::string> ours = tableLine(md, rows[k].figure, "ours");
    const std::vector<std::string> paper = tableLine(md, rows[k].figure, "paper");
    ASSERT_EQ(ours.size(), 21u) << md;
    ASSERT_EQ(paper.size(), 21u) << md;
    const json q = json::parse(slurp(out / rows[k].folder / "quality.json"));
    EXPECT_EQ(ours[2], std::to_string(q["vertices"].get<int>()));
    const json& row = table["rows"][k];
    for (size_t c = 0; c < kFigures.size(); ++c) {
      const json& f = q["figures"][kFigures[c]];
      EXPECT_EQ(ours[5 + 2 * c], f.is_null() ? "" : sig3(f["relative"].get<double>()))
          << kFigures[c];
      EXPECT_EQ(ours[6 + 2 * c], rows[k].weights[c]) << kFigures[c];
      // fig11.json has the same numbers, unrounded.
      if (f.is_null())
        EXPECT_TRUE(row["ours"]["figures"][kFigures[c]].is_null()) << kFigures[c];
      else
        EXPECT_EQ(row["ours"]["figures"][kFigures[c]].get<double>(), f["relative"].get<double>())
            << kFigures[c];
    }
    // Three runs, the median in the middle.
    std::vector<double> t = row["run_seconds"].get<std::vector<double>>();
    ASSERT_EQ(t.size(), 3u);
    std::sort(t.begin(), t.end());
    EXPECT_EQ(row["median_seconds"].get<double>(), t[1]);
    EXPECT_EQ(ours[3], sig3(t[1]));
    EXPECT_FALSE(ours[20].empty()) << "speed-up";
    // The same job stopped at the paper's figures: three runs too; the median shown, or "not
    // reached" when a run ended otherwise (these toy rows ask for figures like κg 1e-9).
    const json& runs = row["run_seconds_to_paper"];
    ASSERT_EQ(runs.size(), 3u);
    const bool all =
        std::all_of(runs.begin(), runs.end(), [](const json& x) { return x.is_number(); });
    if (all) {
      std::vector<double> tp = runs.get<std::vector<double>>();
      std::sort(tp.begin(), tp.end());
      EXPECT_EQ(row["median_seconds_to_paper"].get<double>(), tp[1]);
      EXPECT_EQ(ours[4].substr(0, ours[4].find(' ')), sig3(tp[1]));
    } else {
      EXPECT_TRUE(row["median_seconds_to_paper"].is_null());
      EXPECT_EQ(ours[4], "not reached");
    }
  }
  // The paper's lines.
  const std::vector<std::string> p1 = tableLine(md, "1", "paper");
  EXPECT_EQ(p1[2], "200");
  EXPECT_EQ(p1[3], "30");
  EXPECT_EQ(p1[7], "0.009");
  EXPECT_EQ(p1[8], "9");
  EXPECT_EQ(p1[4], "");
  EXPECT_EQ(p1[5], "");
  const std::vector<std::string> p2 = tableLine(md, "2, 3", "paper");
  EXPECT_EQ(p2[5], "1e-09");
  EXPECT_EQ(p2[6], "6e-06");
  EXPECT_EQ(p2[15], "0.0001");
  EXPECT_EQ(p2[16], "");
  // Verdicts.
  EXPECT_NE(verdictLine(md, "1").find("meets the paper in every column"), std::string::npos) << md;
  const std::string v2 = verdictLine(md, "2, 3");
  EXPECT_EQ(v2.find("meets the paper in every column"), std::string::npos) << md;
  EXPECT_NE(v2.find("max κg"), std::string::npos) << v2;
  EXPECT_NE(v2.find("#V"), std::string::npos) << v2;
  EXPECT_NE(v2.find("m_bdry"), std::string::npos) << v2;
  EXPECT_EQ(v2.find("m_fair,II"), std::string::npos) << v2;  // 0.5 is met
  EXPECT_TRUE(table["rows"][0]["meets"].get<bool>());
  EXPECT_TRUE(table["rows"][0]["failing"].empty());
  EXPECT_FALSE(table["rows"][1]["meets"].get<bool>());
  std::vector<std::string> failing;
  for (const json& f : table["rows"][1]["failing"]) failing.push_back(f["column"]);
  EXPECT_EQ(failing, (std::vector<std::string>{"vertices", "max_kappa_g", "boundary"}));
}

TEST_F(Table, JsonAndRowsPrintASmallerTable) {
  const fs::path out = dir_ / "out";
  const Result r = runHexweb("table " + (dir_ / "fig11.json").string() + " -o " + out.string() +
                             " --rows 3 --json --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j, json::parse(slurp(out / "fig11.json")));
  EXPECT_EQ(j["format"], "hexweb-fig11-table/1");
  ASSERT_EQ(j["rows"].size(), 1u);
  EXPECT_EQ(j["rows"][0]["figure"], "2, 3");
  EXPECT_EQ(j["rows"][0]["run_seconds"].size(), 1u);
  EXPECT_TRUE(fs::is_directory(out / "geodesic_job"));
  EXPECT_FALSE(fs::exists(out / "planar_job"));
  EXPECT_TRUE(fs::is_regular_file(out / "FIG11.md"));
}

TEST_F(Table, BadManifestsExitTwoAndWriteNoTable) {
  struct Case {
    std::string name, content, args, expect;
  };
  std::string noJob = manifest();
  noJob.replace(noJob.find("\"job\": \"planar_job.json\","), 25, "");
  std::string missingJob = manifest();
  missingJob.replace(missingJob.find("geodesic_job.json"), 17, "nowhere_job.json");
  std::string badJob = R"({ "format": "hexweb-job/1", "reference": { "surface": "saddle.obj" },
    "lattice": { "domain": "footprint", "vertices": 300 } })";
  write(dir_ / "bad_job.json", badJob);
  std::string badJobRow = manifest();
  badJobRow.replace(badJobRow.find("geodesic_job.json"), 17, "bad_job.json");
  std::string badFigure = manifest();
  badFigure.replace(badFigure.find("\"max_kappa_g\": 1e-9"), 19, "\"max_kappa_g\": -1");
  const std::vector<Case> cases = {
      {"", "", "", "nothing.json"},  // no manifest file
      {"malformed.json", "{ \"format\": ", "", "malformed.json"},
      {"unknown.json", manifest(" \"colour\": 1,"), "", "rows[0].colour"},
      {"nojob.json", noJob, "", "rows[0].job"},
      {"missingjob.json", missingJob, "", "rows[1].job: file not found"},
      {"badjob.json", badJobRow, "", "bad_job.json"},
      {"badfigure.json", badFigure, "", "rows[1].paper.max_kappa_g"},
      {"rows.json", manifest(), "--rows 9", "--rows"},
      {"rows2.json", manifest(), "--rows 1,,3", "--rows"},
      {"repeat.json", manifest(), "--repeat 0", "--repeat"},
  };
  for (const Case& c : cases) {
    const fs::path file = dir_ / (c.name.empty() ? "nothing.json" : c.name);
    if (!c.name.empty()) write(file, c.content);
    const fs::path out = dir_ / "out";
    const Result r = runHexweb("table " + file.string() + " -o " + out.string() + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.name;
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().rfind(".hexweb-staging", 0), std::string::npos)
          << c.name << ": " << e.path();
  }
}

}  // namespace
