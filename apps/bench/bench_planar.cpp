// Issue 4, item 5: median time of one deformation solve for each Fig. 12 setup (paper: 6 s and
// 3 s on a 2.4 GHz laptop; target here <= 50 ms), and of sampling + writing a 100x100 web.
//   build/bin/hexweb-bench-planar --benchmark_repetitions=9 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "io/output_dir.h"
#include "io/planar_file.h"
#include "io/web_io.h"
#include "kernel/deform/deformation.h"
#include "kernel/planar/plane_web.h"

namespace {

using namespace hexweb;

std::filesystem::path model(const std::string& name) {
  return std::filesystem::path(HEXWEB_SOURCE_DIR) / "models" / "planar" / name;
}

void deformSolve(benchmark::State& state, const std::string& file) {
  const io::DeformFile F = io::readDeformFile(model(file));
  const deform::Deformation def(*F.planar.surface, F.planar.domain, F.targets, F.options);
  deform::Summary S;
  for (auto _ : state) {
    const planar::PlanarWebSurface out = def.solve(&S);
    benchmark::DoNotOptimize(out.c());
  }
  state.counters["evaluations"] = S.evaluations;
  state.counters["variables"] = F.planar.surface->numVariables();
  state.counters["targets"] = static_cast<double>(def.allTargets().size());
  state.counters["fairing_samples"] = def.numFairingSamples();
  state.counters["target_distance"] = S.targetDistances.at(0);
  state.counters["success"] = S.success;
}

// Setup alone (bases at every sample, weights, constraints): what a drag costs up front.
void deformSetup(benchmark::State& state, const std::string& file) {
  const io::DeformFile F = io::readDeformFile(model(file));
  for (auto _ : state) {
    const deform::Deformation def(*F.planar.surface, F.planar.domain, F.targets, F.options);
    benchmark::DoNotOptimize(def.epsilon());
  }
}

// One evaluation of eq. 12 with its gradient (what each SLSQP step costs besides its QP).
void deformEvaluate(benchmark::State& state, const std::string& file) {
  const io::DeformFile F = io::readDeformFile(model(file));
  const deform::Deformation def(*F.planar.surface, F.planar.domain, F.targets, F.options);
  const Eigen::VectorXd x = F.planar.surface->poleVector();
  Eigen::VectorXd g;
  for (auto _ : state) benchmark::DoNotOptimize(def.energy(x, &g));
}

void sampleAndWrite100(benchmark::State& state) {
  const io::DeformFile F = io::readDeformFile(model("fig13_b1_euclidean.json"));
  const planar::PlaneWeb web = planar::PlaneWeb::fromSurface(*F.planar.surface);
  const auto& D = F.planar.domain;  // the unit square: 100 x 100 samples
  const double h = (D.u[1] - D.u[0]) / 99.0;
  const auto dir = std::filesystem::temp_directory_path() / "hexweb-bench-planar";
  int vertices = 0;
  for (auto _ : state) {
    const lattice::Web W = planar::sampleWeb(web, D, h);
    vertices = W.lattice.numVertices();
    io::OutputDir out(dir);
    out.add("web.json", io::webToJson(W));
    out.commit();
  }
  state.counters["vertices"] = vertices;
  std::filesystem::remove_all(dir);
}

BENCHMARK_CAPTURE(deformSolve, fig12_row1_15cp, std::string("fig13_b1_euclidean.json"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(deformSolve, fig12_row1_15cp_parametric, std::string("fig13_c1_parametric.json"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(deformSolve, fig12_row2_21cp, std::string("fig13_b2_euclidean.json"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(deformSolve, fig12_row2_21cp_parametric, std::string("fig13_c2_parametric.json"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(deformSetup, fig12_row1_15cp, std::string("fig13_b1_euclidean.json"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(deformEvaluate, fig12_row1_15cp, std::string("fig13_b1_euclidean.json"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(deformEvaluate, fig12_row2_21cp, std::string("fig13_b2_euclidean.json"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(sampleAndWrite100)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
