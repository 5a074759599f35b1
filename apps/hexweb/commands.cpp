#include "apps/hexweb/commands.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/hexweb/planar_commands.h"
#include "io/pipeline/run.h"
#include "io/report.h"
#include "io/web_io.h"

namespace hexweb::app {

using pipeline::assignProperties;
using pipeline::dofOf;
using pipeline::initialWeb;
using pipeline::isTrimmedResult;
using pipeline::LoadedJob;
using pipeline::loadJob;
using pipeline::qualityRequest;
using pipeline::runJob;
using pipeline::RunResult;
using pipeline::trimmedQualityRequest;
using pipeline::writeRunOutputs;

namespace {

void printFigures(const analysis::QualityReport& q) {
  for (const analysis::Figure* f : q.figures())
    if (f->applies())
      std::fprintf(stderr, "  %-13s relative %.4g  absolute %.4g\n", f->name.c_str(),
                   *f->relative(), *f->overall);
  // Not a Fig. 11 column, but the figure a congruence job asks for.
  if (q.congruence.applies())
    std::fprintf(stderr, "  %-13s relative %.4g  absolute %.4g%s\n", "congruence",
                 *q.congruence.relative(), *q.congruence.overall,
                 q.congruenceDegenerateMaster ? "  (an \"each-other\" master degenerated)" : "");
}

}  // namespace

int cmdRun(const std::string& jobFile, const std::string& outDir, const CommonFlags& flags) {
  const LoadedJob lj = loadJob(jobFile);
  if (std::filesystem::exists(outDir) && !std::filesystem::is_directory(outDir))
    throw io::InputError(outDir + ": output path exists and is not a folder");
  if (!flags.quiet)
    std::fprintf(stderr, "hexweb: %s: reference loaded in %.2f s\n", lj.job.name.c_str(),
                 lj.loadSeconds);
  if (!flags.quiet)
    for (const std::string& d : lj.job.chosenDefaults)
      std::fprintf(stderr, "hexweb: default %s\n", d.c_str());
  auto progress = [&](const solve::IterationInfo& it, const std::vector<std::string>& names) {
    if (flags.quiet) return;
    std::fprintf(stderr, "iter %3d  %s  E %.6e  mu %.2e  %.3f s |", it.iteration,
                 it.accepted ? "ok " : "rej", it.energy, it.mu, it.elapsedS);
    for (size_t k = 0; k < names.size() && k < it.termEnergies.size(); ++k)
      std::fprintf(stderr, " %s %.3e", names[k].c_str(), it.termEnergies[k]);
    std::fprintf(stderr, "\n");
  };
  const RunResult r = runJob(lj, {progress});
  if (!flags.quiet && lj.job.solver.levels == 0)
    std::fprintf(stderr, "hexweb: default solver.levels: %d (from %d vertices, io::levelsFor)\n",
                 r.levels, r.initial.lattice.numVertices());
  writeRunOutputs(lj, r, outDir);
  // The result: the trimmed web when the job trims (web.json), as in quality.json.
  const analysis::QualityReport& q = r.trimmed ? r.trimmedQuality : r.quality;
  if (!flags.quiet) {
    std::fprintf(stderr, "hexweb: %s after %d iterations in %.3f s; %d vertices",
                 solve::toString(r.summary.termination), r.summary.iterations, r.summary.timeTotal,
                 q.numVertices);
    if (r.trimmed)
      std::fprintf(stderr, " trimmed to the curve (%d before trimming: web-untrimmed.json)",
                   r.quality.numVertices);
    std::fprintf(stderr, "\n");
    printFigures(q);
    std::fprintf(stderr, "  %s\n", io::trivialityLine(q.triviality).c_str());
    // A trivial planar web exists on every surface (paper Sec. 2): say so, not just in a figure.
    if (q.triviality && q.triviality->trivial)
      std::fprintf(stderr, "hexweb: %s\n", io::trivialityWarning(*q.triviality).c_str());
    std::fprintf(stderr, "hexweb: wrote %s\n", outDir.c_str());
  }
  if (flags.json)
    std::cout << io::qualityToJson(q, &r.initialQuality, &r.summary, &r.dof, lj.job.name,
                                   r.trimmed ? &r.quality : nullptr);
  return 0;
}

int cmdCheck(const std::string& webFile, const std::string& jobFile, const CommonFlags& flags) {
  const LoadedJob lj = loadJob(jobFile);
  lattice::Web web = io::readWeb(webFile);
  assignProperties(lj.job, web);
  // A trimming job's result (web.json, inside the curve) is measured as `run` measured it: the
  // curve to its rim, not the curve on it; the untrimmed web (web-untrimmed.json) as the solve.
  const bool trimmed = isTrimmedResult(lj, web);
  if (trimmed && !flags.quiet)
    std::fprintf(stderr, "hexweb: %s lies inside the boundary curve: measured as the trimmed web\n",
                 webFile.c_str());
  const analysis::QualityReport q =
      analysis::measureQuality(web, trimmed ? trimmedQualityRequest(lj) : qualityRequest(lj));
  const analysis::DofCount d = dofOf(lj.job, web.lattice);
  if (flags.json) {
    std::cout << io::qualityToJson(q, nullptr, nullptr, &d, lj.job.name);
  } else {
    std::cout << io::reportMarkdown(q, nullptr, nullptr, &d, lj.job.name, jobFile);
  }
  return 0;
}

int cmdDof(const std::string& jobFile, const CommonFlags& flags) {
  const LoadedJob lj = loadJob(jobFile);
  const lattice::Web web = initialWeb(lj);
  const analysis::DofCount d = dofOf(lj.job, web.lattice);
  if (flags.json) {
    nlohmann::json j = {{"vertices", web.lattice.numVertices()},
                        {"interior_vertices", web.lattice.numInterior()},
                        {"variables", d.variables},
                        {"conditions", d.conditions()},
                        {"remaining", d.remaining()}};
    for (const auto& l : d.lines)
      j["by_property"].push_back(
          {{"property", l.what}, {"polylines", l.polylines}, {"conditions", l.conditions}});
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << lj.job.name << ": " << web.lattice.numVertices() << " vertices ("
              << web.lattice.numInterior() << " interior)\n"
              << io::dofText(d);
  }
  return 0;
}

int cmdPlanar(const std::string& file, const std::string& outDir, const CommonFlags& flags) {
  return runPlanarCommand(file, outDir, flags.quiet, flags.json);
}

int cmdDeform(const std::string& file, const std::string& outDir, const CommonFlags& flags) {
  return runDeformCommand(file, outDir, flags.quiet, flags.json);
}

}  // namespace hexweb::app
