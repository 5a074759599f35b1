// `hexweb deform FILE --drag` (issue 15, part 1; io/README.md "hexweb deform --drag"): the
// interactive loop answers every non-blank stdin line with one JSON line on stdout — the updated
// curves and quality, warm-started from the previous drag — or, for a bad line, a JSON error
// line naming the line number and the field (also on stderr unless -q); no NaN ever. Exit 0,
// or 2 after a bad line (label cli).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const std::string kHexweb = std::string(HEXWEB_BINARY_DIR) + "/bin/hexweb";
const fs::path kModel =
    fs::path(HEXWEB_SOURCE_DIR) / "models" / "planar" / "fig13_b1_euclidean.json";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct DragRun {
  int code = -1;
  std::vector<std::string> lines;  // stdout, one per answer
  std::string err;
};

class DeformDrag : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hexweb_drag_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `hexweb deform MODEL --drag ARGS` with `input` on stdin (hang guard 120 s).
  DragRun drag(const std::string& input, const std::string& args = "") {
    std::ofstream(dir_ / "in.jsonl", std::ios::binary) << input;
    const std::string cmd = "timeout -s KILL 120 " + kHexweb + " deform " + kModel.string() +
                            " --drag " + args + " <" + (dir_ / "in.jsonl").string() + " >" +
                            (dir_ / "out").string() + " 2>" + (dir_ / "err").string();
    const int status = std::system(cmd.c_str());
    DragRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::istringstream out(slurp(dir_ / "out"));
    for (std::string l; std::getline(out, l);) r.lines.push_back(l);
    r.err = slurp(dir_ / "err");
    return r;
  }

  fs::path dir_;
};

// Every number in j is finite and none is null where a number belongs (nlohmann writes NaN as
// null): the answers never carry NaN.
void expectFinite(const json& j, const std::string& where) {
  if (j.is_number()) EXPECT_TRUE(std::isfinite(j.get<double>())) << where;
  if (j.is_array() || j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) expectFinite(*it, where);
}

// The file's target is [1.279217, 1.621702, 1.219803] at (u, v) = (0.5, 0.5); the point lies
// at about [1.2, 1.6, 1.2] on the initial web. Three drags towards the target.
const char* kDrags =
    "{\"points\": [[1.22, 1.61, 1.20]], \"id\": \"a\"}\n"
    "{\"points\": [[1.25, 1.615, 1.21]], \"id\": 2}\n"
    "\n"
    "{\"points\": [[1.279217, 1.621702, 1.219803]]}\n";

TEST_F(DeformDrag, AnswersEveryDragWarmStartedWithCurvesAndQuality) {
  const DragRun r = drag(kDrags, "-o " + (dir_ / "last").string());
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(r.lines.size(), 3u) << "one answer per non-blank line";
  const std::vector<int> lineNumbers = {1, 2, 4};
  double lastDistance = 0;
  for (size_t k = 0; k < r.lines.size(); ++k) {
    EXPECT_EQ(r.lines[k].find("NaN"), std::string::npos);
    const json a = json::parse(r.lines[k]);
    EXPECT_EQ(a["line"], lineNumbers[k]);
    EXPECT_FALSE(a.contains("error")) << r.lines[k].substr(0, 300);
    EXPECT_TRUE(a["success"].get<bool>()) << a["message"];
    EXPECT_EQ(a["warm_start"].get<bool>(), k > 0) << "drag " << k;
    ASSERT_EQ(a["curves"].size(), 3u);
    for (const auto& c : a["curves"]) {
      EXPECT_EQ(c["degree"], 3);
      EXPECT_EQ(c["poles"].size(), 5u);
    }
    const json& q = a["quality"];
    EXPECT_TRUE(q["constraints_satisfied"].get<bool>());
    EXPECT_GE(q["min_constraint_margin"].get<double>(), -1e-6 * q["epsilon"].get<double>());
    ASSERT_EQ(q["targets"].size(), 1u);
    const json& t = q["targets"][0];
    // The distance is the one between the reported target and reached points.
    double d2 = 0;
    for (int i = 0; i < 3; ++i) {
      const double e = t["reached"][i].get<double>() - t["target"][i].get<double>();
      d2 += e * e;
    }
    EXPECT_NEAR(std::sqrt(d2), t["distance"].get<double>(), 1e-9);
    expectFinite(a, "answer " + std::to_string(k));
    lastDistance = t["distance"].get<double>();
  }
  EXPECT_EQ(json::parse(r.lines[0])["id"], "a");
  EXPECT_EQ(json::parse(r.lines[1])["id"], 2);
  EXPECT_TRUE(json::parse(r.lines[2])["id"].is_null());
  // The last drag is the file's own target: reached as `hexweb deform` reaches it (Fig. 12
  // row 1: within 1% of the 2.2-unit web; the cold solve gets 0.0091).
  EXPECT_LT(lastDistance, 0.015);
  // -o: the last drag's web as hexweb deform writes it.
  const json curves = json::parse(slurp(dir_ / "last" / "curves.json"));
  EXPECT_EQ(curves["curves"], json::parse(r.lines[2])["curves"]);
  EXPECT_TRUE(fs::exists(dir_ / "last" / "web.json"));
}

TEST_F(DeformDrag, BadLinesGetAnErrorLineNamingLineAndField) {
  const std::string input =
      "{\"points\": [[1.22, 1.61, 1.20]]}\n"
      "{\"points\": [[1.2, \"x\", 1.2]]}\n"
      "not json\n"
      "{\"points\": [[1, 2, 3], [4, 5, 6]]}\n"
      "{\"point\": [[1, 2, 3]]}\n"
      "{\"points\": [[1e400, 0, 0]]}\n"
      "{\"points\": [[1, 2]]}\n"
      "[1, 2, 3]\n"
      "{\"points\": [[1.25, 1.615, 1.21]], \"reset\": \"yes\"}\n"
      "{\"points\": [[1.25, 1.615, 1.21]]}\n";
  const DragRun r = drag(input);
  EXPECT_EQ(r.code, 2) << "a bad line makes the exit code 2";
  ASSERT_EQ(r.lines.size(), 10u) << r.err;
  struct Expect {
    int line;
    const char* text;
  };
  const Expect bad[] = {{2, "line 2: points[0][1]: expected a finite number, got \"x\""},
                        {3, "line 3: not valid JSON"},
                        {4, "line 4: points: expected an array of 1 point"},
                        {5, "line 5: point: unknown key"},
                        {6, "line 6: not valid JSON"},
                        {7, "line 7: points[0]: expected [x, y, z], got [1,2]"},
                        {8, "line 8: expected an object"},
                        {9, "line 9: reset: expected true or false, got \"yes\""}};
  for (const Expect& e : bad) {
    const json a = json::parse(r.lines[e.line - 1]);
    EXPECT_EQ(a["line"], e.line);
    ASSERT_TRUE(a.contains("error")) << r.lines[e.line - 1].substr(0, 200);
    const std::string msg = a["error"].get<std::string>();
    EXPECT_EQ(msg.find(e.text), 0u) << msg;
    EXPECT_NE(r.err.find(msg), std::string::npos) << "also on stderr: " << r.err;
    EXPECT_FALSE(a.contains("curves"));
  }
  // Good lines around the bad ones are answered, the last one warm-started from the first.
  const json first = json::parse(r.lines[0]), last = json::parse(r.lines[9]);
  EXPECT_TRUE(first["success"].get<bool>());
  EXPECT_TRUE(last["success"].get<bool>());
  EXPECT_TRUE(last["warm_start"].get<bool>());
  for (const auto& l : r.lines) EXPECT_EQ(l.find("NaN"), std::string::npos);
  // -q: the error lines on stdout only.
  const DragRun quiet = drag(input, "-q");
  EXPECT_EQ(quiet.code, 2);
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;
  EXPECT_EQ(quiet.lines.size(), 10u);
}

TEST_F(DeformDrag, OutputFolderIsRequiredWithoutDrag) {
  const std::string cmd = kHexweb + " deform " + kModel.string() + " 2>" + (dir_ / "err").string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(slurp(dir_ / "err").find("--output is required"), std::string::npos);
  // An empty input answers nothing and exits 0.
  const DragRun r = drag("");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.lines.empty());
}

}  // namespace
