#include "io/pipeline/planar.h"

#include <Eigen/LU>
#include <string>

#include "io/output_dir.h"
#include "io/report.h"
#include "io/report_html.h"
#include "io/web_io.h"
#include "kernel/planar/cor4_constraints.h"
#include "kernel/planar/plane_web.h"

namespace hexweb::pipeline {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

Json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// Prop. 3 sampled denominator and, for curve webs, the Cor. 4 report.
Json constraintsJson(const io::PlanarFile& P, const std::optional<planar::PlanarWebSurface>& web,
                     int samples) {
  Json j = {{"format", "hexweb-planar-constraints/1"}};
  const planar::ParameterDomain& D = P.domain;
  if (!web) {
    // Plane families only: the determinant of the unit normals (no Cor. 4).
    double lo = 1e300, hi = -1e300;
    int count = 0;
    for (int a = 0; a < samples; ++a)
      for (int b = 0; b < samples; ++b) {
        const double u = D.u[0] + (D.u[1] - D.u[0]) * a / (samples - 1);
        const double v = D.v[0] + (D.v[1] - D.v[0]) * b / (samples - 1);
        if (!D.contains(u, v)) continue;
        Eigen::Matrix3d A;
        A.row(0) = P.planes.families[0](u).n;
        A.row(1) = P.planes.families[1](v).n;
        A.row(2) = P.planes.families[2](D.c - u - v).n;
        const double d = A.determinant();
        lo = std::min(lo, d), hi = std::max(hi, d), ++count;
      }
    j["denominator"] = {{"samples", count},
                        {"min", lo},
                        {"max", hi},
                        {"sign_change", lo <= 0 && hi >= 0},
                        {"of", "unit plane normals"}};
    j["cor4"] = nullptr;
    return j;
  }
  const planar::DenominatorSample S = planar::sampleDenominator(*web, D, samples);
  j["denominator"] = {{"samples", S.samples},
                      {"min", S.min},
                      {"max", S.max},
                      {"sign_change", S.signChange},
                      {"min_abs", S.minAbs},
                      {"min_abs_at", {S.argMinAbs[0], S.argMinAbs[1]}},
                      {"of", "det(c1'(u), c2'(v), c3'(c-u-v))"}};
  const planar::Cor4Constraints C(*web, D);
  const planar::Cor4Report R = C.report(web->poleVector());
  Json cor4 = {{"triples", R.numTriples},
               {"sign", R.sign},
               {"satisfied", R.satisfied},
               {"min_signed_det", R.minSignedDet},
               {"max_signed_det", R.maxSignedDet}};
  if (R.firstOffending)
    cor4["first_offending"] = {{"j", R.firstOffending->j},
                               {"k", R.firstOffending->k},
                               {"l", R.firstOffending->l},
                               {"det", R.offendingDet}};
  else
    cor4["first_offending"] = nullptr;
  j["cor4"] = cor4;
  return j;
}

// `q` is measureQuality of `web` (its triviality test is the one of every report).
Json qualityJson(const lattice::Web& web, const analysis::QualityReport& q) {
  const planar::PlanarityReport Q = planar::webPlanarity(web);
  Json fam = Json::array();
  for (int r = 0; r < 3; ++r) {
    const auto& F = Q.family[r];
    fam.push_back({{"family", r + 1},
                   {"polylines", F.polylines},
                   {"planarity", {{"absolute", F.maxToFitPlane}, {"relative", F.relToFitPlane}}},
                   {"distance_to_exact_plane",
                    {{"absolute", F.maxToExactPlane}, {"relative", F.relToExactPlane}}}});
  }
  return {{"format", "hexweb-planar-quality/1"},
          {"vertices", web.lattice.numVertices()},
          {"bbox_diagonal", Q.bboxDiagonal},
          {"families", fam},
          {"triviality", io::trivialityJson(q.triviality)}};
}

// The common files of a planar web into `out`.
void addWebFiles(io::OutputDir& out, const PlanarResult& r) {
  const io::PlanarFile& P = r.planar;
  out.add("web.json", io::webToJson(r.web));
  out.add("web.obj", io::webToObj(r.web));
  if (P.surface)
    out.add("curves.json", io::planarToJson(*P.surface, P.domain, P.h, P.name, P.units));
  out.add("constraints.json", r.constraints.dump(1) + "\n");
  out.add("quality.json", r.qualityJson.dump(1) + "\n");
  // The picture beside the numbers: the sampled web coloured by its planarity.
  out.add("report.html", io::reportHtml(r.web, r.quality, nullptr, nullptr,
                                        P.name.empty() ? P.file.filename().string() : P.name));
}

}  // namespace

PlanarResult planarWeb(const io::PlanarFile& P) {
  PlanarResult r;
  r.planar = P;
  r.web = planar::sampleWeb(P.planes, P.domain, P.h);
  r.constraints = constraintsJson(P, P.surface, 101);
  r.quality = analysis::measureQuality(r.web, {});
  r.qualityJson = qualityJson(r.web, r.quality);
  return r;
}

DeformResult deformWeb(const io::DeformFile& F) {
  const deform::Deformation def(*F.planar.surface, F.planar.domain, F.targets, F.options);
  DeformResult D;
  deform::Summary& S = D.summary;
  const planar::PlanarWebSurface result = def.solve(&S);
  io::PlanarFile P = F.planar;
  P.surface = result;
  P.planes = planar::PlaneWeb::fromSurface(result);
  D.result = planarWeb(P);
  Json targets = Json::array();
  for (size_t i = 0; i < F.targets.size(); ++i)
    targets.push_back({{"uv", {F.targets[i].uv[0], F.targets[i].uv[1]}},
                       {"target", vec(F.targets[i].point)},
                       {"reached", vec(result.point(F.targets[i].uv[0], F.targets[i].uv[1]))},
                       {"distance", S.targetDistances[i]}});
  const Json& quality = D.result.qualityJson;
  const double diag = quality["bbox_diagonal"].get<double>();
  D.summaryJson = {{"format", "hexweb-deform-summary/1"},
                   {"termination", S.termination},
                   {"algorithm", S.algorithm},
                   {"success", S.success},
                   {"message", S.message},
                   {"evaluations", S.evaluations},
                   {"iterations", S.iterations},
                   {"frozen_directions", S.frozenDirections},
                   {"time_s", S.timeS},
                   {"initial_energy", S.initialEnergy},
                   {"final_energy", S.finalEnergy},
                   {"fairing_energy", S.fairingEnergy},
                   {"epsilon", S.epsilon},
                   {"constraints", S.numConstraints},
                   {"active_constraints", S.activeConstraints},
                   {"rounds", S.rounds},
                   {"constraints_satisfied", S.constraintsSatisfied},
                   {"min_constraint_margin", S.minConstraintMargin},
                   {"weights", deform::toString(F.options.weightMode)},
                   {"auxiliary_targets", def.allTargets().size() - F.targets.size()},
                   {"fairing_samples", def.numFairingSamples()},
                   {"variables", result.numVariables()},
                   {"targets", targets},
                   {"max_auxiliary_displacement", S.maxAuxiliaryDisplacement},
                   {"max_far_displacement", S.maxFarDisplacement},
                   {"bbox_diagonal", diag},
                   {"triviality", quality["triviality"]}};
  return D;
}

void writePlanarOutputs(const PlanarResult& r, const fs::path& dir) {
  io::OutputDir out(dir);
  addWebFiles(out, r);
  out.commit();
}

void writeDeformOutputs(const DeformResult& r, const fs::path& dir) {
  io::OutputDir out(dir);
  addWebFiles(out, r.result);
  out.add("summary.json", r.summaryJson.dump(1) + "\n");
  out.commit();
}

}  // namespace hexweb::pipeline
