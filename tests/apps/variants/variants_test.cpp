// `hexweb variants` end to end: a 3x3 grid against each variant run alone, a failing variant,
// resume after an interruption, shards merged against one run, bad sweep files.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = HEXWEB_SOURCE_DIR;
const fs::path kHexweb = fs::path(HEXWEB_BINARY_DIR) / "bin" / "hexweb";
const fs::path kCli = kHexweb;  // `hexweb variants`
const fs::path kBaseJob = kSource / "tests/apps/variants/data/saddle_job.json";

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeFile(const fs::path& p, const std::string& s) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << s;
}

struct Result {
  int code = -1;
  std::string err;
};

std::string quote(const std::string& s) { return "'" + s + "'"; }

// Runs `args` (the first being the program) with HEXWEB_BIN set to the built hexweb.
Result run(const std::vector<std::string>& args, const fs::path& errFile) {
  std::string cmd = "HEXWEB_BIN=" + quote(kHexweb.string());
  for (const std::string& a : args) cmd += " " + quote(a);
  cmd += " >/dev/null 2>" + quote(errFile.string());
  const int st = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = readFile(errFile);
  return r;
}

class Variants : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kHexweb)) << kHexweb;
    ASSERT_TRUE(fs::exists(kCli)) << kCli;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("hexweb_variants_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  fs::path sweepFile(const json& sweep, const std::string& name = "sweep.json") {
    const fs::path p = dir_ / name;
    writeFile(p, sweep.dump(2));
    return p;
  }
  Result variants(const std::vector<std::string>& extra) {
    std::vector<std::string> args = {kCli.string(), "variants"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args, dir_ / "stderr.txt");
  }

  fs::path dir_;
};

// summary.csv as rows of column -> text (no field of these sweeps needs CSV quoting).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
};

Csv readCsv(const fs::path& p) {
  Csv csv;
  std::istringstream in(readFile(p));
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    if (first) {
      csv.header = cells;
      first = false;
      continue;
    }
    std::map<std::string, std::string> row;
    for (size_t k = 0; k < csv.header.size(); ++k)
      row[csv.header[k]] = k < cells.size() ? cells[k] : "";
    csv.rows.push_back(row);
  }
  return csv;
}

json baseWithAbsolutePaths() {
  json job = json::parse(readFile(kBaseJob));
  job["reference"]["surface"] = (kBaseJob.parent_path() / "saddle.obj").string();
  return job;
}

const std::vector<std::string> kFigures = {"planarity", "fairness_iii", "proximity"};

TEST_F(Variants, GridOfNineMatchesEachVariantRunAlone) {
  const json sweep = {
      {"format", "hexweb-sweep/1"},
      {"base", kBaseJob.string()},
      {"grid", {{"lattice.vertices", {300, 400, 500}}, {"properties[2].every", {1, 2, 3}}}}};
  const fs::path out = dir_ / "out";
  const Result r = variants({sweepFile(sweep).string(), "-o", out.string(), "-j", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("9/9 done"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ETA"), std::string::npos) << r.err;
  const Csv csv = readCsv(out / "summary.csv");
  ASSERT_EQ(csv.rows.size(), 9u);
  for (const char* col : {"variant", "status", "lattice.vertices", "properties[2].every",
                          "planarity", "fairness_iii", "proximity", "max_kappa_g", "time_s"})
    EXPECT_NE(std::find(csv.header.begin(), csv.header.end(), col), csv.header.end()) << col;
  EXPECT_TRUE(fs::exists(out / "summary.md"));

  for (int k = 0; k < 9; ++k) {
    const auto& row = csv.rows[static_cast<size_t>(k)];
    char id[8];
    std::snprintf(id, sizeof id, "v%04d", k);
    ASSERT_EQ(row.at("variant"), id);
    EXPECT_EQ(row.at("status"), "ok");
    // First grid key slowest.
    const int vertices = std::vector<int>{300, 400, 500}[static_cast<size_t>(k / 3)];
    const int every = k % 3 + 1;
    EXPECT_EQ(row.at("lattice.vertices"), std::to_string(vertices));
    EXPECT_EQ(row.at("properties[2].every"), std::to_string(every));
    EXPECT_TRUE(fs::exists(out / id / "job.json"));
    EXPECT_TRUE(fs::exists(out / id / "web.json"));

    // The same variant made by hand and run alone with `hexweb run`.
    json job = baseWithAbsolutePaths();
    job["lattice"]["vertices"] = vertices;
    job["properties"][2]["every"] = every;
    const fs::path alone = dir_ / ("alone_" + std::string(id));
    writeFile(alone / "job.json", job.dump(2));
    // Single-threaded like the sweep's workers (the threaded solver is not bitwise reproducible).
    const Result a = run({"taskset", "-c", "0", kHexweb.string(), "run",
                          (alone / "job.json").string(), "-o", (alone / "out").string(), "--quiet"},
                         dir_ / "alone_stderr.txt");
    ASSERT_EQ(a.code, 0) << a.err;
    const json q = json::parse(readFile(alone / "out" / "quality.json"));
    for (const std::string& f : kFigures) {
      ASSERT_TRUE(q["figures"][f].is_object()) << f;
      const double expected = q["figures"][f]["relative"].get<double>();
      const double got = std::stod(row.at(f));  // written with 10 significant digits
      EXPECT_NEAR(got, expected, 1e-9 * std::abs(expected)) << id << " " << f;
    }
    EXPECT_EQ(row.at("iterations"), std::to_string(q["solver"]["iterations"].get<int>())) << id;
  }

  // A rerun has nothing to do and only sorts the summary again.
  const auto before = fs::last_write_time(out / "v0004" / "quality.json");
  const Result sorted =
      variants({sweepFile(sweep).string(), "-o", out.string(), "--sort", "-planarity"});
  ASSERT_EQ(sorted.code, 0) << sorted.err;
  EXPECT_NE(sorted.err.find("9 already done"), std::string::npos) << sorted.err;
  EXPECT_EQ(fs::last_write_time(out / "v0004" / "quality.json"), before);
  const Csv s = readCsv(out / "summary.csv");
  ASSERT_EQ(s.rows.size(), 9u);
  for (size_t k = 1; k < s.rows.size(); ++k)
    EXPECT_GE(std::stod(s.rows[k - 1].at("planarity")), std::stod(s.rows[k].at("planarity")));
}

TEST_F(Variants, FailingVariantIsRecordedAndTheOthersFinish) {
  const json sweep = {{"format", "hexweb-sweep/1"},
                      {"base", kBaseJob.string()},
                      {"variants",
                       {{{"lattice.vertices", 300}},
                        {{"lattice.vertices", 7}},  // valid job, but no interior vertex to solve
                        {{"lattice.vertices", 350}}}}};
  const fs::path out = dir_ / "out";
  const Result r = variants({sweepFile(sweep).string(), "-o", out.string(), "-j", "2"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("1 failed"), std::string::npos) << r.err;
  const Csv csv = readCsv(out / "summary.csv");
  ASSERT_EQ(csv.rows.size(), 3u);
  EXPECT_EQ(csv.rows[0].at("status"), "ok");
  EXPECT_EQ(csv.rows[1].at("status"), "failed");
  EXPECT_FALSE(csv.rows[1].at("message").empty());
  EXPECT_EQ(csv.rows[2].at("status"), "ok");
  EXPECT_FALSE(fs::exists(out / "v0001" / "quality.json"));
  const json rec = json::parse(readFile(out / "v0001" / "variant.json"));
  EXPECT_EQ(rec["status"], "failed");
  EXPECT_NE(readFile(out / "summary.md").find("failed"), std::string::npos);
}

// The interrupt is deterministic, not timed: HEXWEB_TEST_PAUSE_AFTER_VARIANTS=2 (a test hook
// of `hexweb variants`, documented in apps/hexweb/variants_command.cpp) makes the sweep start
// only 2 variants and, once both have finished, wait for a signal. The test sends SIGINT after
// the sweep says it paused, so exactly 2 variants are done and the other 4 are reported as not
// run, however fast or loaded the machine is (also under `taskset -c 0`).
TEST_F(Variants, RerunAfterInterruptionSkipsFinishedVariants) {
  const json sweep = {{"format", "hexweb-sweep/1"},
                      {"base", kBaseJob.string()},
                      {"grid", {{"lattice.vertices", {300, 350, 400, 450, 500, 550}}}}};
  const fs::path file = sweepFile(sweep);
  const fs::path out = dir_ / "out";
  const fs::path err = dir_ / "interrupted_stderr.txt";
  constexpr int kPauseAfter = 2, kTotal = 6;
  // Two workers: both first variants run at once; the hook still starts no third one.
  const std::vector<std::string> args = {
      kCli.string(), "variants", file.string(), "-o", out.string(), "-j", "2"};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<std::string> env = {
      "HEXWEB_BIN=" + kHexweb.string(),
      "HEXWEB_TEST_PAUSE_AFTER_VARIANTS=" + std::to_string(kPauseAfter)};
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    if (kv.rfind("HEXWEB_BIN=", 0) != 0 && kv.rfind("HEXWEB_TEST_PAUSE_AFTER_VARIANTS=", 0) != 0)
      env.push_back(kv);
  }
  std::vector<char*> envp;
  for (const std::string& kv : env) envp.push_back(const_cast<char*>(kv.c_str()));
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  ASSERT_EQ(::posix_spawn_file_actions_init(&actions), 0);
  ASSERT_EQ(::posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0),
            0);
  ASSERT_EQ(::posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                               O_WRONLY | O_CREAT | O_TRUNC, 0644),
            0);
  pid_t pid = 0;
  const int spawned =
      ::posix_spawn(&pid, kCli.c_str(), &actions, nullptr, argv.data(), envp.data());
  ::posix_spawn_file_actions_destroy(&actions);
  ASSERT_EQ(spawned, 0);
  // Wait for the pause (no time limit: ctest's timeout bounds a hang); a sweep that exits
  // instead of pausing fails the test.
  const std::string pausedLine = "paused after " + std::to_string(kPauseAfter) +
                                 " variants (HEXWEB_TEST_PAUSE_AFTER_VARIANTS)";
  int st = 0;
  while (readFile(err).find(pausedLine) == std::string::npos) {
    if (::waitpid(pid, &st, WNOHANG) == pid)
      FAIL() << "the sweep exited (status " << st << ") before pausing:\n" << readFile(err);
    ::usleep(10000);
  }
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  ASSERT_EQ(::waitpid(pid, &st, 0), pid);
  ASSERT_TRUE(WIFEXITED(st));
  ASSERT_EQ(WEXITSTATUS(st), 130) << readFile(err);
  EXPECT_NE(readFile(err).find("interrupted after"), std::string::npos) << readFile(err);
  EXPECT_NE(readFile(err).find("with " + std::to_string(kPauseAfter) + "/" +
                               std::to_string(kTotal) + " done"),
            std::string::npos)
      << readFile(err);

  // Exactly the first kPauseAfter variants finished; the others never started.
  std::map<std::string, fs::file_time_type> stamps;
  for (int k = 0; k < kTotal; ++k) {
    char id[8];
    std::snprintf(id, sizeof id, "v%04d", k);
    EXPECT_EQ(fs::exists(out / id / "variant.json"), k < kPauseAfter) << id;
    EXPECT_EQ(fs::exists(out / id / "quality.json"), k < kPauseAfter) << id;
    if (k < kPauseAfter) stamps[id] = fs::last_write_time(out / id / "quality.json");
  }
  // The interrupted run's summary lists them as ok and the rest as not run ("pending").
  const Csv interrupted = readCsv(out / "summary.csv");
  ASSERT_EQ(interrupted.rows.size(), static_cast<size_t>(kTotal));
  for (int k = 0; k < kTotal; ++k)
    EXPECT_EQ(interrupted.rows[static_cast<size_t>(k)].at("status"),
              k < kPauseAfter ? "ok" : "pending")
        << interrupted.rows[static_cast<size_t>(k)].at("variant");
  EXPECT_NE(readFile(out / "summary.md").find("2 ok, 0 failed, 4 not run"), std::string::npos)
      << readFile(out / "summary.md");

  const Result r = variants({file.string(), "-o", out.string(), "-j", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("2 already done, 4 to run"), std::string::npos) << r.err;
  for (const auto& [id, stamp] : stamps)
    EXPECT_EQ(fs::last_write_time(out / id / "quality.json"), stamp) << id << " was run again";
  const Csv csv = readCsv(out / "summary.csv");
  ASSERT_EQ(csv.rows.size(), static_cast<size_t>(kTotal));
  for (const auto& row : csv.rows) EXPECT_EQ(row.at("status"), "ok") << row.at("variant");
}

TEST_F(Variants, TwoShardsMergedEqualOneRun) {
  const json sweep = {
      {"format", "hexweb-sweep/1"},
      {"base", kBaseJob.string()},
      {"grid", {{"lattice.vertices", {300, 400}}, {"fairing[0].weight", {0.01, 0.1}}}},
      {"variants", {{{"properties[1].weight", 2}}}}};
  const fs::path file = sweepFile(sweep);
  const fs::path one = dir_ / "one", a = dir_ / "a", b = dir_ / "b", merged = dir_ / "merged";
  ASSERT_EQ(variants({file.string(), "-o", one.string(), "-j", "2"}).code, 0);
  ASSERT_EQ(variants({file.string(), "-o", a.string(), "--shard", "1/2"}).code, 0);
  ASSERT_EQ(variants({file.string(), "-o", b.string(), "--shard", "2/2"}).code, 0);
  const Csv ca = readCsv(a / "summary.csv"), cb = readCsv(b / "summary.csv");
  ASSERT_EQ(ca.rows.size(), 3u);  // v0000 v0002 v0004
  ASSERT_EQ(cb.rows.size(), 2u);  // v0001 v0003
  EXPECT_EQ(ca.rows[1].at("variant"), "v0002");
  EXPECT_EQ(cb.rows[0].at("variant"), "v0001");
  EXPECT_FALSE(fs::exists(a / "v0001"));

  // Unfinished: one shard alone cannot be merged.
  const Result partial = variants({"--merge", a.string(), "-o", (dir_ / "partial").string()});
  EXPECT_EQ(partial.code, 2);
  EXPECT_NE(partial.err.find("v0001"), std::string::npos) << partial.err;
  EXPECT_FALSE(fs::exists(dir_ / "partial"));

  const Result m = variants({"--merge", a.string(), b.string(), "-o", merged.string()});
  ASSERT_EQ(m.code, 0) << m.err;
  const Csv c1 = readCsv(one / "summary.csv"), cm = readCsv(merged / "summary.csv");
  ASSERT_EQ(c1.header, cm.header);
  ASSERT_EQ(c1.rows.size(), 5u);
  ASSERT_EQ(cm.rows.size(), 5u);
  for (size_t k = 0; k < 5; ++k)
    for (const std::string& col : c1.header) {
      if (col == "time_s" || col == "solver_time_s") continue;  // wall clocks differ
      EXPECT_EQ(cm.rows[k].at(col), c1.rows[k].at(col)) << k << " " << col;
    }
  // The merged folder holds every variant like a single run's.
  for (const char* id : {"v0000", "v0001", "v0002", "v0003", "v0004"})
    EXPECT_TRUE(fs::exists(merged / id / "quality.json")) << id;
}

TEST_F(Variants, BadSweepFilesAreRejectedBeforeAnythingRuns) {
  struct Case {
    const char* what;
    json sweep;
    std::vector<std::string> expect;  // substrings of the message
  };
  const std::string base = kBaseJob.string();
  const std::vector<Case> cases = {
      {"unknown key",
       {{"format", "hexweb-sweep/1"}, {"base", base}, {"grid", {{"lattice.vertexes", {300}}}}},
       {"lattice.vertexes", "not in the base job", "unknown key"}},
      {"unknown object",
       {{"format", "hexweb-sweep/1"}, {"base", base}, {"grid", {{"lattices.vertices", {300}}}}},
       {"grid.\"lattices.vertices\"", "not in the base job"}},
      {"index out of range",
       {{"format", "hexweb-sweep/1"}, {"base", base}, {"variants", {{{"properties[5].every", 2}}}}},
       {"variants[0].\"properties[5].every\"", "3 elements"}},
      {"wrong type",
       {{"format", "hexweb-sweep/1"},
        {"base", base},
        {"grid", {{"lattice.vertices", {300, "many"}}}}},
       {"grid.\"lattice.vertices\"[1]", "expected a number", "\"many\""}},
      {"bad value",
       {{"format", "hexweb-sweep/1"}, {"base", base}, {"grid", {{"lattice.vertices", {300, 5}}}}},
       {"variant v0001", "lattice.vertices"}},
      {"empty grid",
       {{"format", "hexweb-sweep/1"}, {"base", base}, {"grid", json::object()}},
       {"grid", "empty"}},
      {"empty variants",
       {{"format", "hexweb-sweep/1"}, {"base", base}, {"variants", json::array()}},
       {"variants", "empty"}},
      {"empty value list",
       {{"format", "hexweb-sweep/1"},
        {"base", base},
        {"grid", {{"lattice.vertices", json::array()}}}},
       {"grid.\"lattice.vertices\"", "non-empty array"}},
      {"missing base",
       {{"format", "hexweb-sweep/1"},
        {"base", "no_such_job.json"},
        {"grid", {{"lattice.vertices", {300}}}}},
       {"base", "no_such_job.json", "no such file"}},
      {"no grid nor variants", {{"format", "hexweb-sweep/1"}, {"base", base}}, {"grid"}},
      {"wrong format",
       {{"format", "hexweb-sweep/2"}, {"base", base}, {"grid", {{"lattice.vertices", {300}}}}},
       {"format", "hexweb-sweep/1"}},
  };
  for (const Case& c : cases) {
    const fs::path out = dir_ / "out";
    const fs::path file = sweepFile(c.sweep, "bad_sweep.json");
    const Result r = variants({file.string(), "-o", out.string()});
    EXPECT_EQ(r.code, 2) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find("bad_sweep.json"), std::string::npos) << c.what << ": " << r.err;
    for (const std::string& s : c.expect)
      EXPECT_NE(r.err.find(s), std::string::npos)
          << c.what << ": expected '" << s << "' in " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.what << ": something was written";
  }
  // Bad options too.
  const json good = {
      {"format", "hexweb-sweep/1"}, {"base", base}, {"grid", {{"lattice.vertices", {300}}}}};
  const fs::path file = sweepFile(good);
  for (const auto& extra : std::vector<std::vector<std::string>>{
           {"--shard", "3/2"}, {"--shard", "x"}, {"--sort", "planarityy"}, {"-j", "0"}}) {
    const Result r = variants({file.string(), "-o", (dir_ / "out").string(), extra[0], extra[1]});
    EXPECT_EQ(r.code, 2) << extra[0] << " " << extra[1] << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
  }
}

// The same through the hexweb binary itself, once `hexweb variants` is wired into it.
TEST_F(Variants, HexwebBinaryRunsASweep) {
  run({kHexweb.string(), "--help"}, dir_ / "help.txt");
  if (readFile(dir_ / "help.txt").find("variants") == std::string::npos &&
      std::system((quote(kHexweb.string()) + " --help | grep -q variants").c_str()) != 0)
    GTEST_SKIP() << "`hexweb variants` is not part of this hexweb binary yet";
  const json sweep = {{"format", "hexweb-sweep/1"},
                      {"base", kBaseJob.string()},
                      {"grid", {{"lattice.vertices", {300, 350}}}}};
  const fs::path out = dir_ / "out";
  const Result r =
      run({kHexweb.string(), "variants", sweepFile(sweep).string(), "-o", out.string(), "-j", "2"},
          dir_ / "stderr.txt");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(readCsv(out / "summary.csv").rows.size(), 2u);
}

}  // namespace
