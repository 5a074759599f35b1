// The main job (ARCHITECTURE.md "Data flow of the main job"): job file -> reference ->
// lattice and initial web -> Problem of terms -> Levenberg-Marquardt -> Web -> quality.
// The pipeline library (hexweb::pipeline, io/pipeline/): `hexweb run`, `hexweb check`,
// `hexweb dof`, `hexweb table`, the Python module, the benchmarks and the tests run jobs here.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>

#include "io/job.h"
#include "kernel/analysis/dof.h"
#include "kernel/analysis/quality.h"
#include "kernel/lattice/web.h"
#include "kernel/reference/guided_sweep.h"
#include "kernel/reference/surface.h"
#include "kernel/solve/levenberg_marquardt.h"

namespace hexweb::pipeline {

// A job with its reference geometry loaded.
struct LoadedJob {
  io::JobSpec job;
  std::unique_ptr<reference::Surface> surface;         // null for a boundary-only job
  std::unique_ptr<reference::BoundaryCurve> boundary;  // null without boundary
  // "surface-boundary" of a reference with several boundary loops (a cylinder's two rims): all
  // of them (`boundary` is the first). Empty otherwise.
  std::vector<reference::BoundaryCurve> boundaryLoops;
  // Per job.properties entry: the master curve of a "congruent" property with a curve file
  // (io::readMasterCurve); null elsewhere ("each-other" included).
  std::vector<std::shared_ptr<const reference::BoundaryCurve>> congruenceCurves;
  // An evolution (reference.base): `boundary` is the base curve, `sweep` the start's stack of
  // its copies along the guides, `guides` each guide's part up to the height the web reaches.
  std::unique_ptr<reference::GuidedSweep> sweep;
  std::vector<reference::BoundaryCurve> guides;
  double loadSeconds = 0.0;
};

struct RunResult {
  lattice::Web initial;
  lattice::Web web;
  solve::Summary summary;
  analysis::QualityReport initialQuality;
  analysis::QualityReport quality;
  analysis::DofCount dof;
  double initSeconds = 0.0;
  double solveSeconds = 0.0;  // every level's solve and the final quality figures
  int levels = 1;             // nested iteration levels solved (solver.levels, or chosen from #V)
  // RunControl::cancel was set: the solve stopped early (summary.termination UserStopped) and
  // `web` is where it was then (the coarse level's web prolonged, if it stopped there).
  bool cancelled = false;
  // boundary.trim: the web cut to the boundary curve (paper Fig. 7) and its figures, measured
  // as for a web that ends at the curve (its vertices to the reference, the curve to its rim).
  bool trimmed = false;
  lattice::Web trimmedWeb;
  analysis::QualityReport trimmedQuality;
};

// What runJob reports while it works, and how its caller stops it.
using Progress =
    std::function<void(const solve::IterationInfo&, const std::vector<std::string>& termNames)>;
struct RunControl {
  Progress progress;  // after each iteration of each level (may be empty); same thread as runJob
  // Read after each iteration: once true the solve stops (RunResult::cancelled). May be null.
  const std::atomic<bool>* cancel = nullptr;
  // 0: the solve's parallel loops use every core; n > 0: at most n threads (a tbb::task_arena).
  // Solves run side by side in one process (variants in a thread pool) go fastest with 1: an
  // arena of the whole machine per solve makes them wait for each other's stolen work.
  int threads = 0;
  bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
};

// Once per process, before any solve, by the programs that own the process (the CLI's main, the
// Python module at import): glibc malloc keeps freed memory for reuse (the solver builds large
// temporary arrays per level and iteration; returning them to the system and faulting fresh
// pages in cost 15-20% of a 13k-vertex run on a VM), and OpenCASCADE's translators print no
// statistics on stdout (stdout belongs to `--json` and to a script).
void prepareProcess();

// Reads and validates the job and its reference files (io::InputError on bad input).
LoadedJob loadJob(const std::filesystem::path& jobFile);
// The same for a job given as hexweb-job/1 JSON text (a job built in memory): `origin` stands
// for its file. Relative paths in it are resolved against origin's folder and messages name it.
LoadedJob loadJobText(const std::string& text, const std::filesystem::path& origin);
// The lattice of the job's domain with its initial positions and per-polyline properties.
// Throws io::InputError when the domain cannot be built (e.g. no interior vertex).
lattice::Web initialWeb(const LoadedJob& job);
// Sets web.info[*][*].properties from the job's properties. indexScale: polyline index c of
// web's lattice is index indexScale·c of the job's lattice (a coarse level of nested iteration).
void assignProperties(const io::JobSpec& job, lattice::Web& web, int indexScale = 1);
analysis::QualityRequest qualityRequest(const LoadedJob& job);
analysis::DofCount dofOf(const io::JobSpec& job, const lattice::Lattice& L);
// The vertices of `web` inside `curve` (seen in the curve's best-fit plane) that make up whole
// triangles; properties re-assigned from the job, fits dropped. Throws io::InputError if none.
lattice::Web trimToCurve(const io::JobSpec& job, const lattice::Web& web,
                         const reference::BoundaryCurve& curve);
// The request a trimmed web is measured with: its vertices to the reference, the curve to its
// rim (not the curve on the web, nor the reference on the web: the web ends at the curve).
analysis::QualityRequest trimmedQualityRequest(const LoadedJob& job);
// True when the job trims (boundary.trim) and every vertex of `web` lies inside the curve seen
// in its best-fit plane: a trimmed result (web.json of a trimming job), not the web reaching
// past the curve (web-untrimmed.json). `hexweb check` measures such a web as runJob does.
bool isTrimmedResult(const LoadedJob& job, const lattice::Web& web);
// Optimizes: the initial web, nested iteration, the trimmed web and the figures. Throws
// io::InputError (a selection the lattice cannot hold) and io::SolveError (a failed solve).
RunResult runJob(const LoadedJob& job, const RunControl& control = {});
// web.json, web.obj, quality.json, report.md, report.html (and the export block's files) into
// dir, all or nothing. When the job trims, these are of the trimmed web and web-untrimmed.json,
// web-untrimmed.obj, quality-untrimmed.json hold the optimized web that reaches past the curve.
void writeRunOutputs(const LoadedJob& job, const RunResult& result,
                     const std::filesystem::path& dir);

}  // namespace hexweb::pipeline
