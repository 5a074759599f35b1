// Issue 4, item 5 and issue 15, part 1: median time of one deformation solve for each Fig. 12
// setup (paper: 6 s and 3 s on a 2.4 GHz laptop; issue 15 targets: row 1 <= 20 ms, row 2 <= 33
// ms), by the Gauss-Newton SQP (default) and by SLSQP, of a warm-started drag of the interactive
// loop, and of sampling + writing a 100x100 web.
//   build/bin/hexweb-bench-planar --benchmark_repetitions=9 --benchmark_report_aggregates_only
//   build/bin/hexweb-bench-planar --compare   # one solve per setup and solver variant: time,
//                                             # evaluations, energy, fairing, target distance
#include <benchmark/benchmark.h>

#include <cstdio>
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

void deformSolve(benchmark::State& state, const std::string& file,
                 deform::Algorithm algorithm = deform::Algorithm::kGaussNewton) {
  const io::DeformFile F = io::readDeformFile(model(file));
  deform::Options o = F.options;
  o.algorithm = algorithm;
  const deform::Deformation def(*F.planar.surface, F.planar.domain, F.targets, o);
  deform::Summary S;
  for (auto _ : state) {
    const planar::PlanarWebSurface out = def.solve(&S);
    benchmark::DoNotOptimize(out.c());
  }
  state.counters["evaluations"] = S.evaluations;
  state.counters["iterations"] = S.iterations;
  state.counters["energy"] = S.finalEnergy;
  state.counters["variables"] = F.planar.surface->numVariables();
  state.counters["targets"] = static_cast<double>(def.allTargets().size());
  state.counters["fairing_samples"] = def.numFairingSamples();
  state.counters["target_distance"] = S.targetDistances.at(0);
  state.counters["success"] = S.success;
}

// The interactive drag loop (`hexweb deform --drag`): the dragged point moves from its place on
// the initial web to the file's target in kDragSteps drags, each solve warm-started from the
// previous result. One benchmark iteration is one drag; ->Iterations(kDragSteps) makes each
// repetition one whole sequence, so the reported time is the mean per drag of a sequence.
constexpr int kDragSteps = 10;

void deformDragSequence(benchmark::State& state, const std::string& file,
                        deform::Algorithm algorithm) {
  const io::DeformFile F = io::readDeformFile(model(file));
  deform::Options o = F.options;
  o.algorithm = algorithm;
  deform::Deformation def(*F.planar.surface, F.planar.domain, F.targets, o);
  const Eigen::Vector3d from = F.planar.surface->point(F.targets[0].uv[0], F.targets[0].uv[1]);
  const Eigen::Vector3d to = F.targets[0].point;
  planar::PlanarWebSurface web = *F.planar.surface;
  deform::Summary S;
  int step = 0, evaluations = 0;
  bool allSucceeded = true;
  for (auto _ : state) {
    step = step % kDragSteps + 1;
    if (step == 1) web = *F.planar.surface;  // each sequence starts on the initial web
    def.setDraggedPoints({from + (to - from) * (static_cast<double>(step) / kDragSteps)});
    web = def.solve(&S, &web);
    evaluations += S.evaluations;
    allSucceeded = allSucceeded && S.success;
  }
  state.counters["evaluations_per_drag"] =
      benchmark::Counter(evaluations, benchmark::Counter::kAvgIterations);
  state.counters["last_target_distance"] = S.targetDistances.at(0);
  state.counters["last_energy"] = S.finalEnergy;
  state.counters["success"] = allSucceeded;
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

// One model Hessian of the Gauss-Newton SQP (Options::hessianStride sub-lattice), and the Cor. 4
// values with their Jacobian: the per-iteration costs besides the evaluations and the QP.
void deformModelHessian(benchmark::State& state, const std::string& file) {
  const io::DeformFile F = io::readDeformFile(model(file));
  deform::Options o = F.options;
  o.hessianStride = static_cast<int>(state.range(0));
  const deform::Deformation def(*F.planar.surface, F.planar.domain, F.targets, o);
  const Eigen::VectorXd x = F.planar.surface->poleVector();
  for (auto _ : state) benchmark::DoNotOptimize(def.modelHessian(x).data());
}

void deformConstraints(benchmark::State& state, const std::string& file) {
  const io::DeformFile F = io::readDeformFile(model(file));
  const deform::Deformation def(*F.planar.surface, F.planar.domain, F.targets, F.options);
  const Eigen::VectorXd x = F.planar.surface->poleVector();
  Eigen::MatrixXd J;
  for (auto _ : state) benchmark::DoNotOptimize(def.constraintValues(x, &J).data());
  state.counters["constraints"] = def.constraints().size();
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
BENCHMARK_CAPTURE(deformSolve, fig12_row1_15cp_slsqp, std::string("fig13_b1_euclidean.json"),
                  deform::Algorithm::kSlsqp)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(deformSolve, fig12_row1_15cp_parametric_slsqp,
                  std::string("fig13_c1_parametric.json"), deform::Algorithm::kSlsqp)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(deformSolve, fig12_row2_21cp_slsqp, std::string("fig13_b2_euclidean.json"),
                  deform::Algorithm::kSlsqp)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(deformSolve, fig12_row2_21cp_parametric_slsqp,
                  std::string("fig13_c2_parametric.json"), deform::Algorithm::kSlsqp)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(deformDragSequence, fig12_row1_15cp, std::string("fig13_b1_euclidean.json"),
                  deform::Algorithm::kGaussNewton)
    ->Iterations(kDragSteps)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(deformDragSequence, fig12_row2_21cp, std::string("fig13_b2_euclidean.json"),
                  deform::Algorithm::kGaussNewton)
    ->Iterations(kDragSteps)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(deformDragSequence, fig12_row2_21cp_parametric,
                  std::string("fig13_c2_parametric.json"), deform::Algorithm::kGaussNewton)
    ->Iterations(kDragSteps)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(deformSetup, fig12_row1_15cp, std::string("fig13_b1_euclidean.json"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(deformEvaluate, fig12_row1_15cp, std::string("fig13_b1_euclidean.json"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(deformEvaluate, fig12_row2_21cp, std::string("fig13_b2_euclidean.json"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(deformModelHessian, fig12_row2_21cp, std::string("fig13_b2_euclidean.json"))
    ->Arg(1)
    ->Arg(3)
    ->Arg(6)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(deformConstraints, fig12_row2_21cp, std::string("fig13_b2_euclidean.json"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(sampleAndWrite100)->Unit(benchmark::kMillisecond);

}  // namespace

// --compare: one solve per setup and solver variant, with the figures the result must keep.
int compare() {
  using namespace hexweb;
  struct Variant {
    const char* name;
    deform::Algorithm algorithm;
    int stride;
    double nullTolerance;
  };
  const deform::Options defaults;
  const Variant variants[] = {
      {"slsqp", deform::Algorithm::kSlsqp, 1, 0.0},
      {"gn-exact", deform::Algorithm::kGaussNewton, 1, defaults.nullSpaceTolerance},
      {"gn-stride2", deform::Algorithm::kGaussNewton, 2, defaults.nullSpaceTolerance},
      {"gn-stride3", deform::Algorithm::kGaussNewton, 3, defaults.nullSpaceTolerance},
      {"gn-stride4", deform::Algorithm::kGaussNewton, 4, defaults.nullSpaceTolerance},
      {"gn-stride6", deform::Algorithm::kGaussNewton, 6, defaults.nullSpaceTolerance},
      {"gn-s3-null0", deform::Algorithm::kGaussNewton, 3, 0.0},
      {"gn-s3-null-9", deform::Algorithm::kGaussNewton, 3, 1e-9},
      {"gn-s3-null-8", deform::Algorithm::kGaussNewton, 3, 1e-8},
      {"gn-s3-null-7", deform::Algorithm::kGaussNewton, 3, 1e-7}};
  std::printf("%-26s %-11s %8s %6s %5s %12s %12s %12s %10s %s\n", "setup", "solver", "ms", "evals",
              "iter", "energy", "fairing", "target_dist", "margin",
              "ms_to_slsqp_energy termination");
  for (const char* file : {"fig13_b1_euclidean.json", "fig13_c1_parametric.json",
                           "fig13_b2_euclidean.json", "fig13_c2_parametric.json"}) {
    const io::DeformFile F = io::readDeformFile(model(file));
    double slsqpEnergy = 0.0;
    for (const Variant& v : variants) {
      deform::Options o = F.options;
      o.algorithm = v.algorithm;
      o.hessianStride = v.stride;
      o.nullSpaceTolerance = v.nullTolerance;
      const deform::Deformation def(*F.planar.surface, F.planar.domain, F.targets, o);
      deform::Summary S;
      def.solve(&S);
      if (v.algorithm == deform::Algorithm::kSlsqp) slsqpEnergy = S.finalEnergy;
      // When the Gauss-Newton iterate first got to SLSQP's final energy (+0.1%), if it did.
      double reached = -1.0;
      for (size_t k = 0; k < S.energyHistory.size() && reached < 0; ++k)
        if (S.energyHistory[k] <= slsqpEnergy * 1.001) reached = S.timeHistory[k] * 1e3;
      std::printf("%-26s %-11s %8.2f %6d %5d %12.6g %12.6g %12.6g %10.3g %8.2f %s\n", file, v.name,
                  S.timeS * 1e3, S.evaluations, S.iterations, S.finalEnergy, S.fairingEnergy,
                  S.targetDistances.at(0), S.minConstraintMargin, reached, S.termination.c_str());
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--compare") return compare();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
