#include "apps/hexweb/table_command.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "io/fig11_manifest.h"
#include "io/job.h"
#include "io/output_dir.h"
#include "io/pipeline/run.h"
#include "io/report.h"

namespace hexweb::app {

using pipeline::initialWeb;
using pipeline::LoadedJob;
using pipeline::loadJob;
using pipeline::runJob;
using pipeline::RunResult;
using pipeline::writeRunOutputs;

namespace fs = std::filesystem;
using OJson = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kVersion = "0.1.0";

// ---------------------------------------------------------------- numbers

// 3 significant digits: 0.0012, 3.4e-05, 12.3.
std::string sig3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Seconds: 3 significant digits, whole seconds from 100 s on (1002, not 1e+03).
std::string secondsText(double s) {
  if (s >= 100) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", s);
    return buf;
  }
  return sig3(s);
}

// A ratio: 3 significant digits, whole numbers from 100 on.
std::string ratioText(double r) { return secondsText(r); }

std::string weightsText(const std::vector<double>& w) {
  std::string s;
  for (size_t k = 0; k < w.size(); ++k) s += (k ? "/" : "") + sig3(w[k]);
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string mdCell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

// ---------------------------------------------------------------- the machine

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon == std::string::npos) break;
      const size_t a = line.find_first_not_of(" \t", colon + 1);
      return a == std::string::npos ? "unknown" : line.substr(a);
    }
  return "unknown";
}

// MemTotal in bytes (0 if unknown).
double ramBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  double kb = 0;
  while (in >> key >> kb >> unit)
    if (key == "MemTotal:") return kb * 1024.0;
  return 0.0;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

// ---------------------------------------------------------------- rows

struct Failing {
  std::string column;          // "vertices" or a figure name
  std::optional<double> ours;  // absent: we have no such figure
  double paper = 0.0;
};

struct RowResult {
  size_t index = 0;  // in the manifest
  const io::Fig11Row* row = nullptr;
  std::string stem;             // output folder DIR/<stem>/
  std::vector<double> seconds;  // load + init + solve of the job as it is (to its own stop)
  double medianSeconds = 0.0;
  // The same job stopped at the paper's figures (solver.targets = this row of Fig. 11), and
  // whether the start web already meets them (the thresholds are loose: a start that does is
  // no optimization at all).
  std::vector<double> secondsToPaper;
  double medianToPaper = 0.0;
  bool startMeetsPaper = false;
  int vertices = 0;
  std::map<std::string, std::optional<double>> figures;  // relative, by quality.json name
  std::map<std::string, std::vector<double>> weights;    // distinct job weights per column
  // The Fig. 4 test where it applies: a planar row met by a trivial planar web (a projection of
  // a line web, which exists on every surface) does not reproduce the paper.
  std::optional<planar::TrivialityReport> triviality;
  std::vector<Failing> failing;
  bool meets() const { return failing.empty(); }
};

// The job's weight of the term behind each column (distinct values, in job order).
std::map<std::string, std::vector<double>> jobWeights(const io::JobSpec& job) {
  std::map<std::string, std::vector<double>> w;
  const auto put = [&](const std::string& column, double value) {
    auto& v = w[column];
    if (std::find(v.begin(), v.end(), value) == v.end()) v.push_back(value);
  };
  for (const io::PropertySpec& p : job.properties) {
    if (p.property == "geodesic") put("max_kappa_g", p.weight);
    if (p.property == "planar" || p.property == "horizontal" || p.property == "vertical")
      put("planarity", p.weight);
    if (p.property == "circular") put("circularity", p.weight);
  }
  for (const io::FairingSpec& f : job.fairing)
    put(f.order == 2 ? "fairness_ii" : "fairness_iii", f.weight);
  if (job.boundary.enabled) put("boundary", job.boundary.weight);
  if (job.proximity.enabled) put("proximity", job.proximity.weight);
  return w;
}

void compare(RowResult& r) {
  const io::Fig11Row& p = *r.row;
  if (p.vertices && r.vertices < *p.vertices)
    r.failing.push_back({"vertices", static_cast<double>(r.vertices), double(*p.vertices)});
  for (const std::string& name : io::fig11Figures()) {
    const auto paper = p.figures.find(name);
    if (paper == p.figures.end()) continue;
    const auto ours = r.figures.find(name);
    const std::optional<double> v = ours == r.figures.end() ? std::nullopt : ours->second;
    if (!v || *v > paper->second) r.failing.push_back({name, v, paper->second});
  }
  if (r.triviality && r.triviality->trivial)
    r.failing.push_back({"fig4", r.triviality->quantileSpread, r.triviality->tolerance});
}

// The Fig. 4 cell: the verdict and the homogeneous spread it was judged by.
std::string fig4Text(const RowResult& r) {
  if (!r.triviality) return "";
  return std::string(r.triviality->trivial ? "TRIVIAL" : "not trivial") + " (" +
         sig3(r.triviality->quantileSpread) + ")";
}

std::string columnLabel(const std::string& column) {
  return column == "vertices" ? "#V" : io::figureLabel(column);
}

std::string verdict(const RowResult& r) {
  if (r.meets())
    return std::string("meets the paper in every column") +
           (r.startMeetsPaper ? " (so does its start web, before any iteration)" : "");
  std::string s = "does not meet the paper in ";
  for (size_t k = 0; k < r.failing.size(); ++k) {
    const Failing& f = r.failing[k];
    s += k ? ", " : "";
    if (f.column == "vertices")
      s += "#V (" + std::to_string(r.vertices) + " < " + std::to_string(*r.row->vertices) + ")";
    else if (f.column == "fig4")
      s += "Fig. 4: a trivial planar web (homogeneous spread " + sig3(*f.ours) +
           " <= " + sig3(f.paper) + ")";
    else if (!f.ours)
      s += columnLabel(f.column) + " (not measured; paper " + sig3(f.paper) + ")";
    else
      s += columnLabel(f.column) + " (" + sig3(*f.ours) + " > " + sig3(f.paper) + ")";
  }
  return s;
}

// ---------------------------------------------------------------- outputs

struct Header {
  std::string date, cpu, command, manifest;
  unsigned cores = 0;
  double ram = 0.0;
  int repeat = 1;
};

std::string markdown(const Header& h, const std::vector<RowResult>& rows) {
  std::ostringstream o;
  o << "# Fig. 11 of Deng, Pottmann, Wallner (2011), reproduced by hexweb\n\n";
  char ram[32];
  std::snprintf(ram, sizeof ram, "%.1f GiB", h.ram / (1024.0 * 1024.0 * 1024.0));
  o << "- date: " << h.date << "\n";
  o << "- machine: " << h.cpu << ", " << h.cores << " cores, " << (h.ram > 0 ? ram : "? GiB")
    << " RAM\n";
  o << "- hexweb " << kVersion << "\n";
  o << "- command: `" << h.command << "`\n";
  o << "- manifest: `" << h.manifest << "`; " << h.repeat << (h.repeat == 1 ? " run" : " runs")
    << " per row\n\n";
  o << "Figures are relative (the web scaled to bounding-box diagonal 1), w is the normalized "
       "weight of the term behind each column. \"ours\": this run, T the median wall time of "
       "load + init + solve of the job as it is (to its own stop: the figures shown), T paper "
       "the same job stopped as soon as it meets the paper's figures (\"(start)\": the start web "
       "already does, the thresholds being loose; \"not reached\": it converged or hit a limit "
       "first); \"paper\": the paper's Fig. 11 (2011 "
       "hardware). speed-up = the paper's T / our T. Fig. 4: the triviality test of planar webs "
       "(paper Sec. 2) with the "
       "homogeneous spread of 90% of the planes; a trivial planar web (all planes through one "
       "point or one direction: a projected line web, which exists on every surface) meets the "
       "figures without showing what the paper shows, so such a row does not count as met.\n\n";
  o << "| Fig | | #V | T [s] | T paper [s] |";
  for (const std::string& name : io::fig11Figures()) o << " " << io::figureLabel(name) << " | w |";
  o << " Fig. 4 | speed-up |\n|---|---|---:|---:|---:|";
  for (size_t k = 0; k < io::fig11Figures().size(); ++k) o << "---:|---:|";
  o << "---|---:|\n";
  for (const RowResult& r : rows) {
    const io::Fig11Row& p = *r.row;
    o << "| " << mdCell(p.figure) << " | ours | " << r.vertices << " | "
      << secondsText(r.medianSeconds) << " | "
      << (std::isnan(r.medianToPaper)
              ? std::string("not reached")
              : secondsText(r.medianToPaper) + (r.startMeetsPaper ? " (start)" : ""))
      << " |";
    for (const std::string& name : io::fig11Figures()) {
      const auto f = r.figures.find(name);
      const auto w = r.weights.find(name);
      o << " " << (f != r.figures.end() && f->second ? sig3(*f->second) : "") << " | "
        << (w != r.weights.end() ? weightsText(w->second) : "") << " |";
    }
    o << " " << fig4Text(r) << " | "
      << (p.seconds && r.medianSeconds > 0 ? ratioText(*p.seconds / r.medianSeconds) + "×" : "")
      << " |\n";
    o << "| " << mdCell(p.figure) << " | paper | "
      << (p.vertices ? std::to_string(*p.vertices) : "") << " | "
      << (p.seconds ? secondsText(*p.seconds) : "") << " | |";
    for (const std::string& name : io::fig11Figures()) {
      const auto f = p.figures.find(name);
      const auto w = p.weights.find(name);
      o << " " << (f != p.figures.end() ? sig3(f->second) : "") << " | "
        << (w != p.weights.end() ? sig3(w->second) : "") << " |";
    }
    o << " |  |\n";
  }
  o << "\n";
  for (const RowResult& r : rows)
    o << "- Fig. " << r.row->figure << " (`" << r.stem << "`, [report](" << r.stem
      << "/report.html)): " << verdict(r) << ".\n";
  return o.str();
}

OJson optionalJson(const std::optional<double>& v) { return v ? OJson(*v) : OJson(nullptr); }

// Times to the paper's figures, null for a run that did not reach them.
OJson toPaperJson(const std::vector<double>& t) {
  OJson a = OJson::array();
  for (double x : t) a.push_back(std::isnan(x) ? OJson(nullptr) : OJson(x));
  return a;
}

std::string tableJson(const Header& h, const std::vector<RowResult>& rows) {
  OJson j = {{"format", "hexweb-fig11-table/1"},
             {"date_utc", h.date},
             {"machine", {{"cpu", h.cpu}, {"cores", h.cores}, {"ram_bytes", h.ram}}},
             {"hexweb_version", kVersion},
             {"command", h.command},
             {"manifest", h.manifest},
             {"repeat", h.repeat},
             {"columns", io::fig11Figures()},
             {"rows", OJson::array()}};
  for (const RowResult& r : rows) {
    const io::Fig11Row& p = *r.row;
    OJson ours = {{"vertices", r.vertices},
                  {"seconds", r.medianSeconds},
                  {"figures", OJson::object()},
                  {"weights", OJson::object()}};
    OJson paper = {{"vertices", p.vertices ? OJson(*p.vertices) : OJson(nullptr)},
                   {"seconds", optionalJson(p.seconds)},
                   {"figures", OJson::object()},
                   {"weights", OJson::object()}};
    for (const std::string& name : io::fig11Figures()) {
      const auto f = r.figures.find(name);
      ours["figures"][name] = f != r.figures.end() ? optionalJson(f->second) : OJson(nullptr);
      const auto w = r.weights.find(name);
      ours["weights"][name] = w != r.weights.end() ? OJson(w->second) : OJson(nullptr);
      const auto pf = p.figures.find(name);
      paper["figures"][name] = pf != p.figures.end() ? OJson(pf->second) : OJson(nullptr);
      const auto pw = p.weights.find(name);
      paper["weights"][name] = pw != p.weights.end() ? OJson(pw->second) : OJson(nullptr);
    }
    OJson failing = OJson::array();
    for (const Failing& f : r.failing)
      failing.push_back({{"column", f.column}, {"ours", optionalJson(f.ours)}, {"paper", f.paper}});
    j["rows"].push_back(
        {{"figure", p.figure},
         {"job", p.jobText},
         {"what", p.what},
         {"output", r.stem},
         {"ours", ours},
         {"paper", paper},
         {"median_seconds", r.medianSeconds},
         {"median_seconds_to_paper",
          std::isnan(r.medianToPaper) ? OJson(nullptr) : OJson(r.medianToPaper)},
         {"run_seconds_to_paper", toPaperJson(r.secondsToPaper)},
         {"start_meets_paper", r.startMeetsPaper},
         {"run_seconds", r.seconds},
         {"speedup",
          p.seconds && r.medianSeconds > 0 ? OJson(*p.seconds / r.medianSeconds) : OJson(nullptr)},
         {"triviality", r.triviality ? OJson{{"trivial", r.triviality->trivial},
                                             {"quantile_spread", r.triviality->quantileSpread},
                                             {"tolerance", r.triviality->tolerance}}
                                     : OJson(nullptr)},
         {"meets", r.meets()},
         {"failing", failing},
         {"verdict", verdict(r)}});
  }
  return j.dump(2) + "\n";
}

// Writes one row's run outputs into the staging folder of `out` under `stem`/ and registers
// every file, so that they appear in DIR/<stem>/ only when the whole table is committed.
void stageRowOutputs(io::OutputDir& out, const std::string& stem, const LoadedJob& lj,
                     const RunResult& r) {
  const fs::path dir = out.stagePath(stem + "/web.json").parent_path();
  writeRunOutputs(lj, r, dir);
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) {
      const std::string rel = fs::relative(e.path(), dir).generic_string();
      if (rel != "web.json") names.push_back(rel);
    }
  std::sort(names.begin(), names.end());
  for (const std::string& n : names) out.stagePath(stem + "/" + n);
}

}  // namespace

std::string commandLine(int argc, char** argv) {
  std::string s;
  for (int k = 0; k < argc; ++k) {
    std::string a = argv[k];
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLM"
                                         "NOPQRSTUVWXYZ0123456789_./=,:+-@%") == std::string::npos;
    if (!plain) {
      std::string q = "'";
      for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
      a = q + "'";
    }
    s += (k ? " " : "") + a;
  }
  return s;
}

int runTableCommand(const TableOptions& opt) {
  if (opt.repeat < 1)
    throw io::InputError("--repeat: expected a number of runs >= 1, got " +
                         std::to_string(opt.repeat));
  const io::Fig11Manifest manifest = io::readFig11Manifest(opt.manifest);
  const std::vector<size_t> selected = io::selectFig11Rows(manifest, opt.rows);

  // Everything a user can get wrong, before the first (long) run.
  std::vector<RowResult> rows;
  std::map<std::string, size_t> stems = {{"fig11.md", SIZE_MAX}, {"fig11.json", SIZE_MAX}};
  for (size_t k : selected) {
    const io::Fig11Row& row = manifest.rows[k];
    const std::string where = manifest.file + ": " + io::Fig11Manifest::rowPath(k) + ".job: ";
    std::error_code ec;
    if (!fs::is_regular_file(row.job, ec))
      throw io::InputError(where + "file not found: " + row.job.string());
    RowResult r;
    r.index = k;
    r.row = &row;
    r.stem = row.job.stem().string();
    std::string lower = r.stem;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const auto [it, fresh] = stems.emplace(lower, k);
    if (!fresh)
      throw io::InputError(where +
                           "expected a job whose file name gives its own output folder, "
                           "got \"" +
                           r.stem + "\" " +
                           (it->second == SIZE_MAX
                                ? std::string("(the name of a table file)")
                                : "again (as " + io::Fig11Manifest::rowPath(it->second) + ".job)"));
    try {
      const LoadedJob lj = loadJob(row.job);
      (void)initialWeb(lj);
      r.weights = jobWeights(lj.job);
    } catch (const io::InputError& e) {
      throw io::InputError(where + e.what());
    }
    rows.push_back(std::move(r));
  }
  io::OutputDir out(opt.outDir);  // checks now that DIR can be written

  for (size_t n = 0; n < rows.size(); ++n) {
    RowResult& r = rows[n];
    const io::Fig11Row& row = *r.row;
    std::optional<LoadedJob> last;
    std::optional<RunResult> lastRun;
    for (int rep = 0; rep < opt.repeat; ++rep) {
      last.reset();
      lastRun.reset();
      try {
        const Clock::time_point t0 = Clock::now();
        last.emplace(loadJob(row.job));
        lastRun.emplace(runJob(*last, {}));
        r.seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        // Again from the loaded reference, stopped at the paper's figures.
        // The figures rule is off there: only the paper's figures (or a limit) end that run.
        const auto own = last->job.solver.targets;
        const bool ownStop = last->job.solver.stopWhenFiguresStall;
        last->job.solver.targets.assign(row.figures.begin(), row.figures.end());
        last->job.solver.stopWhenFiguresStall = false;
        const Clock::time_point t1 = Clock::now();
        const RunResult toPaper = runJob(*last, {});
        const double t = std::chrono::duration<double>(Clock::now() - t1).count();
        last->job.solver.targets = own;
        last->job.solver.stopWhenFiguresStall = ownStop;
        // A run that ended otherwise (converged short of them, a limit) did not reach them.
        const bool reached = toPaper.summary.message.rfind("quality targets reached", 0) == 0;
        r.secondsToPaper.push_back(reached ? last->loadSeconds + t
                                           : std::numeric_limits<double>::quiet_NaN());
        r.startMeetsPaper = true;
        for (const analysis::Figure* f : toPaper.initialQuality.figures()) {
          const auto paper = row.figures.find(f->name);
          if (paper != row.figures.end() && (!f->applies() || *f->relative() > paper->second))
            r.startMeetsPaper = false;
        }
      } catch (const io::InputError& e) {
        throw io::InputError(manifest.file + ": " + io::Fig11Manifest::rowPath(r.index) +
                             " (Fig. " + row.figure + "): " + e.what());
      } catch (const std::exception& e) {
        throw std::runtime_error(manifest.file + ": " + io::Fig11Manifest::rowPath(r.index) +
                                 " (Fig. " + row.figure + "): " + e.what());
      }
      if (!opt.quiet)
        std::fprintf(stderr, "hexweb table: [%zu/%zu] Fig. %s (%s) run %d/%d: %.2f s, %s\n", n + 1,
                     rows.size(), row.figure.c_str(), r.stem.c_str(), rep + 1, opt.repeat,
                     r.seconds.back(), solve::toString(lastRun->summary.termination));
    }
    r.medianSeconds = median(r.seconds);
    r.medianToPaper = std::any_of(r.secondsToPaper.begin(), r.secondsToPaper.end(),
                                  [](double x) { return std::isnan(x); })
                          ? std::numeric_limits<double>::quiet_NaN()
                          : median(r.secondsToPaper);
    r.vertices = lastRun->quality.numVertices;
    r.triviality = lastRun->quality.triviality;
    for (const analysis::Figure* f : lastRun->quality.figures())
      r.figures[f->name] = f->applies() ? f->relative() : std::nullopt;
    compare(r);
    stageRowOutputs(out, r.stem, *last, *lastRun);
  }

  Header h;
  h.date = utcNow();
  h.cpu = cpuModel();
  h.cores = std::thread::hardware_concurrency();
  h.ram = ramBytes();
  h.command = opt.commandLine;
  h.manifest = opt.manifest.string();
  h.repeat = opt.repeat;
  const std::string md = markdown(h, rows);
  const std::string js = tableJson(h, rows);
  out.add("FIG11.md", md);
  out.add("fig11.json", js);
  out.commit();
  if (opt.json)
    std::cout << js;
  else if (!opt.quiet)
    std::cout << md;
  if (!opt.quiet) {
    const auto meets =
        std::count_if(rows.begin(), rows.end(), [](const RowResult& r) { return r.meets(); });
    std::fprintf(stderr, "hexweb table: %zu rows, %ld meet the paper; wrote %s\n", rows.size(),
                 static_cast<long>(meets), (out.dir() / "FIG11.md").c_str());
  }
  return 0;
}

}  // namespace hexweb::app
