#include "apps/hexweb/variants_command.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "io/job.h"
#include "io/json_reader.h"
#include "io/output_dir.h"
#include "io/sweep.h"

namespace hexweb::app {

namespace fs = std::filesystem;
using OJson = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

// quality.json figure names in the order of the paper's Fig. 11 columns; others follow.
const std::vector<std::string> kFigureOrder = {"max_kappa_g", "planarity",    "circularity",
                                               "fairness_ii", "fairness_iii", "proximity",
                                               "boundary"};
const char* const kManifest = "variants.json";  // the sweep's variant list, per output folder
const char* const kRecord = "variant.json";     // one variant's status and time

// ---------------------------------------------------------------- manifest and records

struct ManifestVariant {
  std::string id;
  OJson edits = OJson::object();  // path -> value
};

struct Manifest {
  std::string sweepFile;
  std::string baseJob;
  std::vector<std::string> parameters;
  std::vector<ManifestVariant> variants;
};

OJson manifestJson(const Manifest& m, const std::string& shard) {
  OJson j = {{"format", "hexweb-variants/1"},
             {"sweep", m.sweepFile},
             {"base", m.baseJob},
             {"shard", shard.empty() ? OJson(nullptr) : OJson(shard)},
             {"parameters", m.parameters},
             {"variants", OJson::array()}};
  for (const ManifestVariant& v : m.variants)
    j["variants"].push_back({{"id", v.id}, {"edits", v.edits}});
  return j;
}

Manifest readManifest(const fs::path& dir) {
  const fs::path file = dir / kManifest;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw io::InputError(dir.string() + ": not the output folder of `hexweb variants` (no " +
                         kManifest + ")");
  OJson j;
  try {
    j = OJson::parse(io::readTextFile(file, "a readable variants manifest"));
    Manifest m;
    m.sweepFile = j.at("sweep").get<std::string>();
    m.baseJob = j.at("base").get<std::string>();
    m.parameters = j.at("parameters").get<std::vector<std::string>>();
    for (const OJson& v : j.at("variants"))
      m.variants.push_back({v.at("id").get<std::string>(), v.at("edits")});
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw io::InputError(file.string() + ": not a hexweb-variants/1 manifest (" + e.what() + ")");
  }
}

Manifest manifestOf(const io::Sweep& sweep) {
  Manifest m;
  m.sweepFile = sweep.file.string();
  m.baseJob = sweep.baseJob.string();
  m.parameters = sweep.parameters;
  for (const io::SweepVariant& v : sweep.variants) {
    ManifestVariant mv{v.id, OJson::object()};
    for (const io::SweepEdit& e : v.edits) mv.edits[e.path] = e.value;
    m.variants.push_back(std::move(mv));
  }
  return m;
}

std::optional<OJson> readJsonFile(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return OJson::parse(ss.str());
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

std::string readAll(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---------------------------------------------------------------- summary rows

struct Row {
  int index = 0;
  std::string id;
  std::string status;  // ok, failed, pending
  OJson edits;
  std::map<std::string, std::optional<double>> figures;  // relative values
  std::optional<double> iterations, solverTime, wallTime;
  std::string termination, message;
};

// A finished variant: "ok" with its quality.json, "failed" with its message; else "pending".
Row loadRow(const fs::path& vdir, int index, const ManifestVariant& mv) {
  Row r;
  r.index = index;
  r.id = mv.id;
  r.edits = mv.edits;
  r.status = "pending";
  const std::optional<OJson> rec = readJsonFile(vdir / kRecord);
  const std::optional<OJson> q = readJsonFile(vdir / "quality.json");
  if (rec && rec->value("status", "") == "failed") {
    r.status = "failed";
    r.message = rec->value("message", "");
    if (rec->contains("time_s") && (*rec)["time_s"].is_number())
      r.wallTime = (*rec)["time_s"].get<double>();
    return r;
  }
  if (!q) return r;
  r.status = "ok";
  if (q->contains("figures") && (*q)["figures"].is_object())
    for (auto it = (*q)["figures"].begin(); it != (*q)["figures"].end(); ++it) {
      std::optional<double> v;
      if (it.value().is_object() && it.value().contains("relative") &&
          it.value()["relative"].is_number())
        v = it.value()["relative"].get<double>();
      r.figures[it.key()] = v;
    }
  if (q->contains("solver") && (*q)["solver"].is_object()) {
    const OJson& s = (*q)["solver"];
    if (s.contains("iterations") && s["iterations"].is_number())
      r.iterations = s["iterations"].get<double>();
    r.termination = s.value("termination", "");
    if (s.contains("time_s") && s["time_s"].is_object() && s["time_s"].contains("total") &&
        s["time_s"]["total"].is_number())
      r.solverTime = s["time_s"]["total"].get<double>();
  }
  if (rec && rec->contains("time_s") && (*rec)["time_s"].is_number())
    r.wallTime = (*rec)["time_s"].get<double>();
  else
    r.wallTime = r.solverTime;  // finished just before an interruption: no record yet
  return r;
}

struct Cell {
  std::optional<double> number;
  std::string text;
  bool empty() const { return !number && text.empty(); }
};

struct Columns {
  std::vector<std::string> names;
  std::vector<std::string> parameters;
  std::vector<std::string> figures;
};

Columns columnsFor(const std::vector<std::string>& parameters, const std::vector<Row>& rows) {
  Columns c;
  c.parameters = parameters;
  c.figures = kFigureOrder;
  for (const Row& r : rows)
    for (const auto& [name, value] : r.figures)
      if (std::find(c.figures.begin(), c.figures.end(), name) == c.figures.end())
        c.figures.push_back(name);
  c.names = {"variant", "status"};
  c.names.insert(c.names.end(), c.parameters.begin(), c.parameters.end());
  c.names.insert(c.names.end(), c.figures.begin(), c.figures.end());
  for (const char* n : {"iterations", "termination", "solver_time_s", "time_s", "message"})
    c.names.push_back(n);
  return c;
}

Cell cellOf(const Row& r, const Columns& c, const std::string& column) {
  Cell cell;
  if (column == "variant") {
    cell.text = r.id;
  } else if (column == "status") {
    cell.text = r.status;
  } else if (column == "iterations") {
    cell.number = r.iterations;
  } else if (column == "termination") {
    cell.text = r.termination;
  } else if (column == "solver_time_s") {
    cell.number = r.solverTime;
  } else if (column == "time_s") {
    cell.number = r.wallTime;
  } else if (column == "message") {
    cell.text = r.message;
  } else if (std::find(c.parameters.begin(), c.parameters.end(), column) != c.parameters.end()) {
    if (r.edits.contains(column)) {
      const OJson& v = r.edits[column];
      if (v.is_number())
        cell.number = v.get<double>();
      else
        cell.text = v.is_string() ? v.get<std::string>() : v.dump();
    }
  } else {
    const auto it = r.figures.find(column);
    if (it != r.figures.end()) cell.number = it->second;
  }
  return cell;
}

std::string formatNumber(double v, int digits) {
  if (std::floor(v) == v && std::abs(v) < 1e15) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string mdField(std::string s) {
  std::string out;
  for (char ch : s)
    out += ch == '|' ? std::string("\\|") : ch == '\n' ? std::string(" ") : std::string(1, ch);
  return out;
}

struct SortKey {
  std::string column;
  bool descending = false;
};

SortKey parseSort(const std::string& sortBy, const std::vector<std::string>& parameters) {
  SortKey key;
  if (sortBy.empty()) {
    key.column = "variant";
    return key;
  }
  key.column = sortBy;
  if (key.column[0] == '-') {
    key.descending = true;
    key.column.erase(0, 1);
  }
  const Columns c = columnsFor(parameters, {});
  if (std::find(c.names.begin(), c.names.end(), key.column) == c.names.end())
    throw io::InputError("--sort: expected one of the summary columns " +
                         io::listChoices(c.names, false) +
                         " (\"-\" in front for descending), got \"" + sortBy + "\"");
  return key;
}

// Empty cells last in both directions; ties keep variant order.
void sortRows(std::vector<Row>& rows, const Columns& c, const SortKey& key) {
  std::stable_sort(rows.begin(), rows.end(), [&](const Row& a, const Row& b) {
    const Cell x = cellOf(a, c, key.column), y = cellOf(b, c, key.column);
    if (x.empty() != y.empty()) return y.empty();
    if (x.empty()) return a.index < b.index;
    int cmp = 0;
    if (x.number && y.number)
      cmp = *x.number < *y.number ? -1 : *x.number > *y.number ? 1 : 0;
    else
      cmp = (x.number ? formatNumber(*x.number, 17) : x.text)
                .compare(y.number ? formatNumber(*y.number, 17) : y.text);
    if (cmp == 0) return a.index < b.index;
    return key.descending ? cmp > 0 : cmp < 0;
  });
}

void writeSummary(const fs::path& outDir, const Manifest& m, std::vector<Row> rows,
                  const SortKey& key, const std::string& shard) {
  const Columns c = columnsFor(m.parameters, rows);
  sortRows(rows, c, key);
  std::string csv;
  for (size_t k = 0; k < c.names.size(); ++k) csv += (k ? "," : "") + csvField(c.names[k]);
  csv += "\n";
  int ok = 0, failed = 0, pending = 0;
  for (const Row& r : rows) {
    (r.status == "ok" ? ok : r.status == "failed" ? failed : pending)++;
    for (size_t k = 0; k < c.names.size(); ++k) {
      const Cell cell = cellOf(r, c, c.names[k]);
      csv += (k ? "," : "") + csvField(cell.number ? formatNumber(*cell.number, 10) : cell.text);
    }
    csv += "\n";
  }

  std::string md = "# Sweep " + fs::path(m.sweepFile).filename().string() + "\n\n";
  md += "Base job: `" + m.baseJob + "`" + (shard.empty() ? "" : ", shard " + shard) + ". ";
  md += std::to_string(rows.size()) + " variants: " + std::to_string(ok) + " ok, " +
        std::to_string(failed) + " failed" +
        (pending ? ", " + std::to_string(pending) + " not run" : std::string()) + ". ";
  md += "Figures are relative (bounding-box diagonal 1); time_s is the wall time of the run; " +
        std::string("sorted by ") + key.column + (key.descending ? " (descending)" : "") + ".\n\n|";
  for (const std::string& n : c.names) md += " " + mdField(n) + " |";
  md += " report |\n|";
  for (size_t k = 0; k <= c.names.size(); ++k) md += "---|";
  md += "\n";
  std::error_code ec;
  for (const Row& r : rows) {
    md += "|";
    for (const std::string& n : c.names) {
      const Cell cell = cellOf(r, c, n);
      md += " " + mdField(cell.number ? formatNumber(*cell.number, 4) : cell.text) + " |";
    }
    // Each variant's 3D report, with its thumbnail when one was rendered (--thumbnails).
    std::string link;
    if (fs::is_regular_file(outDir / r.id / "report.html", ec)) {
      link = fs::is_regular_file(outDir / r.id / "thumb.png", ec)
                 ? "[![" + r.id + "](" + r.id + "/thumb.png)](" + r.id + "/report.html)"
                 : "[report](" + r.id + "/report.html)";
    }
    md += " " + link + " |\n";
  }
  io::writeFileAtomic(outDir / "summary.csv", csv);
  io::writeFileAtomic(outDir / "summary.md", md);
}

// ---------------------------------------------------------------- child processes

volatile sig_atomic_t gStop = 0;
extern "C" void onStopSignal(int) { gStop = 1; }

// Catches SIGINT/SIGTERM while the sweep runs, restores the previous handlers after.
class StopSignals {
 public:
  StopSignals() {
    gStop = 0;
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &oldInt_);
    sigaction(SIGTERM, &sa, &oldTerm_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &oldInt_, nullptr);
    sigaction(SIGTERM, &oldTerm_, nullptr);
  }

 private:
  struct sigaction oldInt_ {
  }, oldTerm_{};
};

fs::path hexwebBinary() {
  if (const char* env = std::getenv("HEXWEB_BIN"); env && *env) {
    if (::access(env, X_OK) != 0)
      throw io::InputError(std::string("HEXWEB_BIN=") + env + ": not an executable file");
    return env;
  }
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the hexweb executable (/proc/self/exe)");
  return self;
}

std::vector<int> allowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof set, &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

// Worker `slot` runs on one CPU of its own. The solver's threaded reductions are not bitwise
// reproducible, a single-threaded run is: pinned (TBB sizes its pool by the affinity mask), a
// variant's figures do not depend on -j, on the shard or on the other workers' load.
std::vector<int> cpusOfSlot(const std::vector<int>& cpus, int slot) {
  if (cpus.empty()) return {};
  return {cpus[static_cast<size_t>(slot) % cpus.size()]};
}

pid_t spawnRun(const fs::path& exe, const fs::path& vdir, const std::vector<int>& cpus) {
  const std::vector<std::string> args = {exe.string(), "run", (vdir / "job.json").string(), "-o",
                                         vdir.string()};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int log =
      ::open((vdir / "run.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int devnull = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (log < 0 || devnull < 0) {
    if (log >= 0) ::close(log);
    if (devnull >= 0) ::close(devnull);
    throw io::InputError((vdir / "run.log").string() + ": cannot create the file");
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c : cpus) CPU_SET(c, &set);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!cpus.empty()) sched_setaffinity(0, sizeof set, &set);
    ::dup2(devnull, STDOUT_FILENO);
    ::dup2(log, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    const char msg[] = "hexweb: cannot start the hexweb binary\n";
    (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(log);
  ::close(devnull);
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  return pid;
}

// The reason a run failed: its last "hexweb: ..." line on stderr.
std::string failureMessage(const fs::path& log, int status) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("hexweb: ", 0) == 0) last = line.substr(8);
  std::string how;
  if (WIFSIGNALED(status))
    how = "killed by signal " + std::to_string(WTERMSIG(status));
  else if (WIFEXITED(status))
    how = "exit code " + std::to_string(WEXITSTATUS(status));
  if (last.empty()) return how;
  return last + " (" + how + ")";
}

bool isFinished(const fs::path& vdir, const std::string& jobText) {
  std::error_code ec;
  if (!fs::is_regular_file(vdir / "quality.json", ec) || readAll(vdir / "job.json") != jobText)
    return false;
  const std::optional<OJson> rec = readJsonFile(vdir / kRecord);
  return !rec || rec->value("status", "") == "ok";
}

void removeStaging(const fs::path& outDir, const std::string& id) {
  std::error_code ec;
  const std::string prefix = ".hexweb-staging-" + id + "-";
  for (const auto& e : fs::directory_iterator(outDir, ec))
    if (e.path().filename().string().rfind(prefix, 0) == 0) fs::remove_all(e.path(), ec);
}

std::string clockText(double s) {
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

std::pair<int, int> parseShard(const std::string& shard) {
  if (shard.empty()) return {1, 1};
  int i = 0, n = 0;
  char rest = 0;
  if (std::sscanf(shard.c_str(), "%d/%d%c", &i, &n, &rest) != 2 || n < 1 || i < 1 || i > n)
    throw io::InputError("--shard: expected i/n with 1 <= i <= n (e.g. 2/4), got \"" + shard +
                         "\"");
  return {i, n};
}

std::vector<Row> rowsOf(const fs::path& outDir, const Manifest& m,
                        const std::vector<size_t>& which) {
  std::vector<Row> rows;
  for (size_t k : which)
    rows.push_back(loadRow(outDir / m.variants[k].id, static_cast<int>(k), m.variants[k]));
  return rows;
}

// ---------------------------------------------------------------- the two modes

// Renders DIR/vNNNN/thumb.png (iso view, coloured like the report) for finished variants that
// have a report.html and no thumbnail yet, with the hexweb-render program next to this binary
// (headless Chromium). A variant whose thumbnail fails keeps its plain link.
void renderThumbnails(const fs::path& outDir, const std::vector<Row>& rows, bool quiet) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path renderer = self.parent_path() / "hexweb-render";
  if (ec || !fs::is_regular_file(renderer, ec)) {
    if (!quiet)
      std::fprintf(stderr, "hexweb variants: no hexweb-render beside hexweb: no thumbnails\n");
    return;
  }
  for (const Row& r : rows) {
    const fs::path vdir = outDir / r.id;
    if (r.status != "ok" || !fs::is_regular_file(vdir / "report.html", ec) ||
        fs::is_regular_file(vdir / "thumb.png", ec))
      continue;
    const std::string cmd = "'" + renderer.string() + "' '" + (vdir / "report.html").string() +
                            "' '" + (vdir / "thumb.png").string() +
                            "' --views iso --size 320x240 >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0 && !quiet)
      std::fprintf(stderr, "hexweb variants: %s: thumbnail failed\n", r.id.c_str());
  }
}

int runSweep(const fs::path& sweepFile, const fs::path& outDir, int jobs, const std::string& shard,
             const std::string& sortBy, bool quiet, bool thumbnails) {
  if (jobs < 1) throw io::InputError("-j: expected at least 1 worker, got " + std::to_string(jobs));
  const auto [shardIndex, shardCount] = parseShard(shard);
  const io::Sweep sweep = io::readSweep(sweepFile);
  const SortKey key = parseSort(sortBy, sweep.parameters);
  std::error_code ec;
  if (fs::exists(outDir, ec) && !fs::is_directory(outDir, ec))
    throw io::InputError(outDir.string() + ": output path exists and is not a folder");
  const fs::path exe = hexwebBinary();

  const Manifest manifest = manifestOf(sweep);
  std::vector<size_t> mine, todo;
  for (size_t k = 0; k < sweep.variants.size(); ++k)
    if (static_cast<int>(k % static_cast<size_t>(shardCount)) == shardIndex - 1) mine.push_back(k);
  fs::create_directories(outDir, ec);
  if (ec)
    throw io::InputError(outDir.string() + ": cannot create the folder (" + ec.message() + ")");
  io::writeFileAtomic(outDir / kManifest, manifestJson(manifest, shard).dump(2) + "\n");
  for (size_t k : mine)
    if (!isFinished(outDir / sweep.variants[k].id, sweep.variants[k].jobText)) todo.push_back(k);

  const int total = static_cast<int>(mine.size());
  int done = total - static_cast<int>(todo.size()), failed = 0;
  if (!quiet)
    std::fprintf(stderr,
                 "hexweb variants: %zu variants%s, %d already done, %zu to run on %d worker%s\n",
                 sweep.variants.size(),
                 shard.empty() ? "" : (", shard " + shard + ": " + std::to_string(total)).c_str(),
                 done, todo.size(), jobs, jobs == 1 ? "" : "s");

  struct Running {
    pid_t pid;
    size_t variant;
    int slot;
    Clock::time_point start;
  };
  std::vector<Running> running;
  std::vector<bool> slotBusy(static_cast<size_t>(jobs), false);
  // Test hook (tests/apps/variants/variants_test.cpp, RerunAfterInterruptionSkipsFinishedVariants):
  // HEXWEB_TEST_PAUSE_AFTER_VARIANTS=N starts at most N variants in this run and, once they have
  // finished, waits for SIGINT/SIGTERM instead of starting more, so an interrupt test knows
  // exactly how many variants finished without racing the clock. Unset: no effect.
  size_t startLimit = todo.size();
  if (const char* pause = std::getenv("HEXWEB_TEST_PAUSE_AFTER_VARIANTS"); pause && *pause) {
    char* end = nullptr;
    const long n = std::strtol(pause, &end, 10);
    if (*end != '\0' || n < 0)
      throw io::InputError(std::string("HEXWEB_TEST_PAUSE_AFTER_VARIANTS=") + pause +
                           ": expected a count >= 0");
    startLimit = std::min(startLimit, static_cast<size_t>(n));
  }
  bool paused = false;
  const std::vector<int> cpus = allowedCpus();
  const Clock::time_point t0 = Clock::now();
  double sumTimes = 0.0;
  int timed = 0;
  size_t next = 0;
  bool interrupted = false;
  Clock::time_point lastReport = t0;

  const auto report = [&](const std::string& event) {
    if (quiet) return;
    const int remaining = total - done;
    std::string eta = "?";
    if (timed > 0 && remaining > 0) {
      const double mean = sumTimes / timed;
      const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
      // The observed throughput once every worker has finished one; before, the mean time of a
      // variant spread over the workers.
      const double est =
          timed >= jobs ? wall / timed * remaining : mean * remaining / std::min(jobs, remaining);
      eta = clockText(est);
    } else if (remaining == 0) {
      eta = "0:00";
    }
    std::fprintf(stderr, "hexweb variants: %d/%d done, %zu running, %d failed, ETA %s%s%s\n", done,
                 total, running.size(), failed, eta.c_str(), event.empty() ? "" : " | ",
                 event.c_str());
    lastReport = Clock::now();
  };

  {
    StopSignals signals;
    while (next < todo.size() || !running.empty()) {
      if (gStop) {
        interrupted = true;
        for (const Running& r : running) ::kill(r.pid, SIGTERM);
        for (const Running& r : running) {
          int st = 0;
          ::waitpid(r.pid, &st, 0);
          removeStaging(outDir, sweep.variants[r.variant].id);
        }
        running.clear();
        break;
      }
      while (running.size() < static_cast<size_t>(jobs) && next < startLimit) {
        const io::SweepVariant& v = sweep.variants[todo[next++]];
        const fs::path vdir = outDir / v.id;
        fs::remove_all(vdir, ec);
        removeStaging(outDir, v.id);
        fs::create_directories(vdir, ec);
        io::writeFileAtomic(vdir / "job.json", v.jobText);
        const int slot =
            static_cast<int>(std::find(slotBusy.begin(), slotBusy.end(), false) - slotBusy.begin());
        slotBusy[static_cast<size_t>(slot)] = true;
        running.push_back({spawnRun(exe, vdir, cpusOfSlot(cpus, slot)),
                           static_cast<size_t>(v.index), slot, Clock::now()});
      }
      bool reaped = false;
      for (auto it = running.begin(); it != running.end();) {
        int st = 0;
        if (::waitpid(it->pid, &st, WNOHANG) != it->pid) {
          ++it;
          continue;
        }
        reaped = true;
        const io::SweepVariant& v = sweep.variants[it->variant];
        const fs::path vdir = outDir / v.id;
        slotBusy[static_cast<size_t>(it->slot)] = false;
        const double secs = std::chrono::duration<double>(Clock::now() - it->start).count();
        it = running.erase(it);
        if (gStop && WIFSIGNALED(st)) continue;  // stopped by the interrupt, not failed
        const bool ok =
            WIFEXITED(st) && WEXITSTATUS(st) == 0 && fs::is_regular_file(vdir / "quality.json", ec);
        OJson rec = {{"format", "hexweb-variant/1"},
                     {"id", v.id},
                     {"status", ok ? "ok" : "failed"},
                     {"exit_code", WIFEXITED(st) ? WEXITSTATUS(st) : -1},
                     {"time_s", secs}};
        if (!ok) rec["message"] = failureMessage(vdir / "run.log", st);
        io::writeFileAtomic(vdir / kRecord, rec.dump(2) + "\n");
        ++done;
        sumTimes += secs;
        ++timed;
        if (!ok) ++failed;
        char buf[64];
        std::snprintf(buf, sizeof buf, " %.1f s", secs);
        report(v.id + (ok ? " ok" : " FAILED: " + rec["message"].get<std::string>()) + buf);
      }
      if (next == startLimit && next < todo.size() && running.empty() && !paused) {
        paused = true;  // the test hook above: announce it, then only wait for the signal
        std::fprintf(stderr,
                     "hexweb variants: paused after %zu variants "
                     "(HEXWEB_TEST_PAUSE_AFTER_VARIANTS)\n",
                     next);
      }
      if (!reaped) {
        std::this_thread::sleep_for(std::chrono::milliseconds(40));
        if (Clock::now() - lastReport > std::chrono::seconds(15)) report("");
      }
    }
  }

  const std::vector<Row> rows = rowsOf(outDir, manifest, mine);
  if (thumbnails) renderThumbnails(outDir, rows, quiet);
  writeSummary(outDir, manifest, rows, key, shard);
  const int failedAll = static_cast<int>(
      std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.status == "failed"; }));
  if (!quiet) {
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if (interrupted)
      std::fprintf(stderr,
                   "hexweb variants: interrupted after %.1f s with %d/%d done; rerun the same "
                   "command to resume\n",
                   wall, done, total);
    else
      std::fprintf(stderr, "hexweb variants: %d variants in %.1f s, %d failed; wrote %s\n", total,
                   wall, failedAll, (outDir / "summary.csv").c_str());
  }
  if (interrupted) return 130;
  return failedAll > 0 ? 1 : 0;
}

int mergeShards(const fs::path& outDir, const std::vector<fs::path>& inputs,
                const std::string& sortBy, bool quiet) {
  if (inputs.empty())
    throw io::InputError("--merge: expected the output folders of the shards to merge, got none");
  std::vector<Manifest> manifests;
  for (const fs::path& in : inputs) manifests.push_back(readManifest(in));
  const Manifest& m = manifests.front();
  const OJson ref = manifestJson(m, "")["variants"];
  for (size_t k = 1; k < inputs.size(); ++k)
    if (manifests[k].parameters != m.parameters ||
        manifestJson(manifests[k], "")["variants"] != ref)
      throw io::InputError(inputs[k].string() + ": its variants differ from those of " +
                           inputs[0].string() + " (not shards of the same sweep)");
  const SortKey key = parseSort(sortBy, m.parameters);
  std::error_code ec;
  if (fs::exists(outDir, ec) && !fs::is_directory(outDir, ec))
    throw io::InputError(outDir.string() + ": output path exists and is not a folder");

  // Each variant from the folder where it finished (ok preferred over failed).
  std::vector<fs::path> source(m.variants.size());
  for (size_t k = 0; k < m.variants.size(); ++k) {
    std::string best;
    for (const fs::path& in : inputs) {
      const Row r = loadRow(in / m.variants[k].id, static_cast<int>(k), m.variants[k]);
      if (r.status == "ok" || (r.status == "failed" && best.empty())) {
        source[k] = in;
        best = r.status;
        if (best == "ok") break;
      }
    }
    if (best.empty())
      throw io::InputError("--merge: variant " + m.variants[k].id +
                           " has not finished in any of the merged folders (is a shard missing "
                           "or unfinished?)");
  }
  fs::create_directories(outDir, ec);
  if (ec)
    throw io::InputError(outDir.string() + ": cannot create the folder (" + ec.message() + ")");
  const fs::path outAbs = fs::weakly_canonical(outDir);
  std::vector<size_t> all;
  for (size_t k = 0; k < m.variants.size(); ++k) {
    all.push_back(k);
    if (fs::weakly_canonical(source[k]) == outAbs) continue;
    const fs::path to = outDir / m.variants[k].id;
    fs::remove_all(to, ec);
    fs::copy(source[k] / m.variants[k].id, to, fs::copy_options::recursive, ec);
    if (ec)
      throw io::InputError(to.string() + ": cannot copy the variant folder (" + ec.message() + ")");
  }
  io::writeFileAtomic(outDir / kManifest, manifestJson(m, "").dump(2) + "\n");
  const std::vector<Row> rows = rowsOf(outDir, m, all);
  writeSummary(outDir, m, rows, key, "");
  const int failed = static_cast<int>(
      std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.status == "failed"; }));
  if (!quiet)
    std::fprintf(stderr, "hexweb variants: merged %zu folders, %zu variants, %d failed; wrote %s\n",
                 inputs.size(), rows.size(), failed, (outDir / "summary.csv").c_str());
  return failed > 0 ? 1 : 0;
}

}  // namespace

int runVariantsCommand(const fs::path& sweep, const fs::path& outDir, int jobs,
                       const std::string& shard, bool merge,
                       const std::vector<fs::path>& mergeInputs, const std::string& sortBy,
                       bool quiet, bool thumbnails) {
  if (merge) {
    if (!shard.empty()) throw io::InputError("--merge and --shard cannot be used together");
    return mergeShards(outDir, mergeInputs, sortBy, quiet);
  }
  if (!mergeInputs.empty()) throw io::InputError("folders to merge given without --merge");
  return runSweep(sweep, outDir, jobs, shard, sortBy, quiet, thumbnails);
}

}  // namespace hexweb::app
