// hexweb-bench: medians of the main job's solve (paper Fig. 11 row "4, 6") and a scaling run.
//   hexweb-bench [JOB] [--repeat N] [--scaling 1000,5000,20000,80000]
// Prints the median wall time of runJob (lattice, init, optimization, quality), the iterations
// and the split between term evaluation, assembly, factorization and solve, and for the scaling
// run the time per iteration with the fitted exponent of #V.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "io/pipeline/run.h"

using namespace hexweb;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Sample {
  double wall, solve, update, evaluate, assemble, analyze, factorize, tsolve;
  int iterations, vertices;
  double planarity, fairness, proximity;
};

Sample runOnce(const pipeline::LoadedJob& lj) {
  const auto t0 = std::chrono::steady_clock::now();
  const pipeline::RunResult r = pipeline::runJob(lj, {});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& s = r.summary;
  auto rel = [](const analysis::Figure& f) { return f.applies() ? *f.relative() : NAN; };
  return {wall,
          s.timeTotal,
          s.timeUpdate,
          s.timeEvaluate,
          s.timeAssemble,
          s.timeAnalyze,
          s.timeFactorize,
          s.timeSolve,
          s.iterations,
          r.quality.numVertices,
          rel(r.quality.planarity),
          rel(r.quality.fairnessIII),
          rel(r.quality.proximity)};
}

}  // namespace

int main(int argc, char** argv) {
  std::string job = std::string(HEXWEB_SOURCE_DIR) + "/models/jobs/fig06_planar_web.json";
  int repeat = 7;
  std::vector<int> scaling;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--repeat") && k + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++k]));
    } else if (!std::strcmp(argv[k], "--scaling") && k + 1 < argc) {
      std::string list = argv[++k];
      size_t p = 0;
      while (p < list.size()) {
        const size_t q = list.find(',', p);
        scaling.push_back(std::atoi(list.substr(p, q - p).c_str()));
        p = q == std::string::npos ? list.size() : q + 1;
      }
    } else {
      job = argv[k];
    }
  }
  try {
    pipeline::LoadedJob lj = pipeline::loadJob(job);
    std::printf("job %s: reference loaded in %.3f s (not included below)\n", job.c_str(),
                lj.loadSeconds);
    std::vector<Sample> runs;
    for (int k = 0; k < repeat; ++k) runs.push_back(runOnce(lj));
    auto med = [&](double Sample::*m) {
      std::vector<double> v;
      for (const auto& s : runs) v.push_back(s.*m);
      return median(v);
    };
    const Sample& last = runs.back();
    std::printf("fig06: %d vertices, %d iterations, %d repeats\n", last.vertices, last.iterations,
                repeat);
    std::printf("  median wall (init + solve + quality) %.3f s, solve %.3f s\n", med(&Sample::wall),
                med(&Sample::solve));
    std::printf(
        "  median split: update (closest points) %.3f, evaluate %.3f, assemble %.3f, "
        "analyze %.3f, factorize %.3f, solve %.3f s\n",
        med(&Sample::update), med(&Sample::evaluate), med(&Sample::assemble), med(&Sample::analyze),
        med(&Sample::factorize), med(&Sample::tsolve));
    std::printf("  quality (relative): planarity %.4g, fairness III %.4g, proximity %.4g\n",
                last.planarity, last.fairness, last.proximity);
    if (!scaling.empty()) {
      std::printf(
          "scaling (median of 3 runs of 5 iterations, no targets; time per iteration = "
          "solve time incl. analysis / iterations):\n");
      std::vector<double> lx, ly;
      // Fixed work per size: no quality targets, a few iterations.
      lj.job.solver.targets.clear();
      lj.job.solver.maxIterations = 5;
      lj.job.solver.functionTolerance = 1e-12;
      for (int n : scaling) {
        lj.job.lattice.vertices = n;
        lj.job.lattice.edge = 0.0;
        std::vector<Sample> rs;
        for (int k = 0; k < 3; ++k) rs.push_back(runOnce(lj));
        std::vector<double> per, wall;
        for (const auto& s : rs) per.push_back(s.solve / std::max(1, s.iterations));
        for (const auto& s : rs) wall.push_back(s.wall);
        const double tpi = median(per);
        std::vector<double> solves;
        for (const auto& s : rs) solves.push_back(s.solve);
        std::printf("  #V %7d  iterations %3d  solve %.3f s  per iteration %.4f s  wall %.3f s\n",
                    rs.back().vertices, rs.back().iterations, median(solves), tpi, median(wall));
        // The phase split of that time, per iteration (medians; the analysis once per solve).
        auto perIteration = [&](double Sample::*phase) {
          std::vector<double> v;
          for (const auto& s : rs) v.push_back(s.*phase / std::max(1, s.iterations));
          return median(v);
        };
        std::printf(
            "           per iteration: update %.4f  evaluate %.4f  assemble %.4f  analyze %.4f  "
            "factorize %.4f  solve %.4f s\n",
            perIteration(&Sample::update), perIteration(&Sample::evaluate),
            perIteration(&Sample::assemble), perIteration(&Sample::analyze),
            perIteration(&Sample::factorize), perIteration(&Sample::tsolve));
        lx.push_back(std::log(rs.back().vertices));
        ly.push_back(std::log(tpi));
      }
      if (lx.size() >= 2) {
        double mx = 0, my = 0;
        for (size_t k = 0; k < lx.size(); ++k) mx += lx[k], my += ly[k];
        mx /= lx.size(), my /= ly.size();
        double sxy = 0, sxx = 0;
        for (size_t k = 0; k < lx.size(); ++k)
          sxy += (lx[k] - mx) * (ly[k] - my), sxx += (lx[k] - mx) * (lx[k] - mx);
        std::printf("  time per iteration grows as #V^%.2f (least-squares fit)\n", sxy / sxx);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexweb-bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
