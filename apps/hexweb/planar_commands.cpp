#include "apps/hexweb/planar_commands.h"

#include <Eigen/LU>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "io/job.h"
#include "io/output_dir.h"
#include "io/planar_file.h"
#include "io/report.h"
#include "io/report_html.h"
#include "io/web_io.h"
#include "kernel/analysis/quality.h"
#include "kernel/deform/deformation.h"
#include "kernel/planar/cor4_constraints.h"
#include "kernel/planar/plane_web.h"

namespace hexweb::app {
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

// Writes the common files of a planar web into `out`.
void addWebFiles(io::OutputDir& out, const io::PlanarFile& P,
                 const std::optional<planar::PlanarWebSurface>& surface, const lattice::Web& web,
                 Json* constraints, Json* quality,
                 std::optional<planar::TrivialityReport>* triviality) {
  *constraints = constraintsJson(P, surface, 101);
  const analysis::QualityReport q = analysis::measureQuality(web, {});
  *quality = qualityJson(web, q);
  out.add("web.json", io::webToJson(web));
  out.add("web.obj", io::webToObj(web));
  if (surface) out.add("curves.json", io::planarToJson(*surface, P.domain, P.h, P.name, P.units));
  out.add("constraints.json", constraints->dump(1) + "\n");
  out.add("quality.json", quality->dump(1) + "\n");
  // The picture beside the numbers: the sampled web coloured by its planarity.
  out.add("report.html", io::reportHtml(web, q, nullptr, nullptr,
                                        P.name.empty() ? P.file.filename().string() : P.name));
  *triviality = q.triviality;
}

// The common files of the planar web P, sampled, as the folder `dir` (written whole).
void writeWebFolder(const io::PlanarFile& P, const fs::path& dir, Json* constraints, Json* quality,
                    std::optional<planar::TrivialityReport>* triviality) {
  const lattice::Web web = planar::sampleWeb(P.planes, P.domain, P.h);
  io::OutputDir out(dir);
  addWebFiles(out, P, P.surface, web, constraints, quality, triviality);
  out.commit();
}

template <class F>
int guarded(const char* command, const fs::path& file, F&& body) {
  try {
    return body();
  } catch (const io::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {  // the kernel rejected the input's geometry
    std::cerr << file.string() << ": " << e.what() << "\n";
    return 2;
  } catch (const std::domain_error& e) {  // a point at infinity in the given web
    std::cerr << file.string() << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hexweb " << command << ": internal error: " << e.what() << "\n";
    return 1;
  }
}

void printSummary(const char* what, const Json& constraints, const Json& quality,
                  const std::optional<planar::TrivialityReport>& triviality) {
  const Json& d = constraints["denominator"];
  std::fprintf(stderr, "%s: %d vertices, denominator in [%.4g, %.4g]%s\n", what,
               quality["vertices"].get<int>(), d["min"].get<double>(), d["max"].get<double>(),
               d["sign_change"].get<bool>() ? " (SIGN CHANGE)" : "");
  if (!constraints["cor4"].is_null()) {
    const Json& c = constraints["cor4"];
    std::fprintf(stderr, "  Cor. 4: %d triples, %s, min sign*det %.4g\n", c["triples"].get<int>(),
                 c["satisfied"].get<bool>() ? "satisfied" : "VIOLATED",
                 c["min_signed_det"].get<double>());
  }
  for (const auto& f : quality["families"])
    std::fprintf(stderr, "  family %d: %d polylines, planarity relative %.3g\n",
                 f["family"].get<int>(), f["polylines"].get<int>(),
                 f["planarity"]["relative"].get<double>());
  std::fprintf(stderr, "  %s\n", io::trivialityLine(triviality).c_str());
  if (triviality && triviality->trivial)
    std::fprintf(stderr, "  %s\n", io::trivialityWarning(*triviality).c_str());
}

}  // namespace

int runPlanarCommand(const fs::path& file, const fs::path& outDir, bool quiet, bool json) {
  return guarded("planar", file, [&] {
    const io::PlanarFile P = io::readPlanarFile(file);
    Json constraints, quality;
    std::optional<planar::TrivialityReport> triviality;
    writeWebFolder(P, outDir, &constraints, &quality, &triviality);
    if (!quiet) printSummary("hexweb planar", constraints, quality, triviality);
    if (json) std::cout << Json{{"constraints", constraints}, {"quality", quality}}.dump(1) << "\n";
    return 0;
  });
}

int runDeformCommand(const fs::path& file, const fs::path& outDir, bool quiet, bool json) {
  if (outDir.empty()) {
    std::cerr << "hexweb deform: --output is required (except with --drag)\n";
    return 2;
  }
  return guarded("deform", file, [&] {
    const io::DeformFile F = io::readDeformFile(file);
    const deform::Deformation def(*F.planar.surface, F.planar.domain, F.targets, F.options);
    deform::Summary S;
    const planar::PlanarWebSurface result = def.solve(&S);
    io::PlanarFile P = F.planar;
    P.surface = result;
    P.planes = planar::PlaneWeb::fromSurface(result);
    const lattice::Web web = planar::sampleWeb(P.planes, P.domain, P.h);
    Json targets = Json::array();
    for (size_t i = 0; i < F.targets.size(); ++i)
      targets.push_back({{"uv", {F.targets[i].uv[0], F.targets[i].uv[1]}},
                         {"target", vec(F.targets[i].point)},
                         {"reached", vec(result.point(F.targets[i].uv[0], F.targets[i].uv[1]))},
                         {"distance", S.targetDistances[i]}});
    io::OutputDir out(outDir);
    Json constraints, quality;
    std::optional<planar::TrivialityReport> triviality;
    addWebFiles(out, P, P.surface, web, &constraints, &quality, &triviality);
    const double diag = quality["bbox_diagonal"].get<double>();
    Json summary = {{"format", "hexweb-deform-summary/1"},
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
    out.add("summary.json", summary.dump(1) + "\n");
    out.commit();
    if (!quiet) {
      std::fprintf(stderr, "hexweb deform: %s (%.1f ms)\n", S.message.c_str(), S.timeS * 1e3);
      for (const auto& t : targets)
        std::fprintf(stderr, "  target at (%g, %g): distance %.4g (%.3g of bbox)\n",
                     t["uv"][0].get<double>(), t["uv"][1].get<double>(),
                     t["distance"].get<double>(), t["distance"].get<double>() / diag);
      printSummary("  deformed web", constraints, quality, triviality);
    }
    if (json) std::cout << summary.dump(1) << "\n";
    if (!S.success) {
      // Valid input the solve cannot satisfy (exit 3): the files are written, marked
      // "success": false in summary.json, so that what failed can be looked at.
      std::cerr << "hexweb deform: could not solve: " << S.message
                << (S.constraintsSatisfied
                        ? ""
                        : "; the Cor. 4 support-box constraints cannot all be met: lower "
                          "epsilon, move the targets less far or give them lower weights")
                << "\n";
      return 3;
    }
    return 0;
  });
}

namespace {

// One drag request of `hexweb deform --drag`: {"points": [[x, y, z], ...]} with one point per
// dragged target of the file, optional "id" (echoed) and "reset" (start from the initial web).
struct DragRequest {
  std::vector<Eigen::Vector3d> points;
  Json id;  // null when absent
  bool reset = false;
};

// Throws io::InputError "line N: FIELD: expected WHAT, got WHAT".
DragRequest parseDragLine(const std::string& text, int line, int numTargets) {
  auto fail = [&](const std::string& field, const std::string& expected, const Json* got) {
    std::ostringstream s;
    s << "line " << line << ": " << field << ": expected " << expected;
    if (got) {
      std::string g = got->dump();
      if (g.size() > 60) g = g.substr(0, 57) + "...";
      s << ", got " << g;
    }
    throw io::InputError(s.str());
  };
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::exception& e) {  // syntax, or a number that overflows a double
    std::ostringstream s;
    s << "line " << line << ": not valid JSON (" << e.what() << ")";
    throw io::InputError(s.str());
  }
  if (!j.is_object())
    throw io::InputError("line " + std::to_string(line) +
                         ": expected an object {\"points\": [[x, y, z], ...]}, got " +
                         j.dump().substr(0, 60));
  DragRequest r;
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "points" && it.key() != "id" && it.key() != "reset")
      throw io::InputError("line " + std::to_string(line) + ": " + it.key() +
                           ": unknown key (the keys are points, id, reset)");
  if (j.contains("id")) r.id = j["id"];
  if (j.contains("reset")) {
    if (!j["reset"].is_boolean()) fail("reset", "true or false", &j["reset"]);
    r.reset = j["reset"].get<bool>();
  }
  if (!j.contains("points"))
    fail("points",
         "an array of " + std::to_string(numTargets) + " points [x, y, z] (one per target)",
         nullptr);
  const Json& P = j["points"];
  if (!P.is_array() || static_cast<int>(P.size()) != numTargets)
    fail("points",
         "an array of " + std::to_string(numTargets) + " point" + (numTargets == 1 ? "" : "s") +
             " [x, y, z] (one per target of the file)",
         &P);
  for (size_t i = 0; i < P.size(); ++i) {
    const std::string field = "points[" + std::to_string(i) + "]";
    if (!P[i].is_array() || P[i].size() != 3) fail(field, "[x, y, z]", &P[i]);
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) {
      const Json& v = P[i][a];
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        fail(field + "[" + std::to_string(a) + "]", "a finite number", &v);
      p[a] = v.get<double>();
    }
    r.points.push_back(p);
  }
  return r;
}

// True when every number in j is finite (the answer lines never carry NaN or infinity).
bool allFinite(const nlohmann::ordered_json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_array() || j.is_object()) {
    for (const auto& e : j)
      if (!allFinite(e)) return false;
  }
  return true;
}

}  // namespace

int runDeformDragCommand(const fs::path& file, const fs::path& outDir, bool quiet) {
  return guarded("deform", file, [&] {
    io::DeformFile F = io::readDeformFile(file);
    deform::Deformation def(*F.planar.surface, F.planar.domain, F.targets, F.options);
    const int numTargets = static_cast<int>(F.targets.size());
    planar::PlanarWebSurface current = *F.planar.surface;
    bool solvedOnce = false, badLine = false, failedSolve = false;
    std::string text;
    int line = 0;
    while (std::getline(std::cin, text)) {
      ++line;
      if (text.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank: no answer
      nlohmann::ordered_json answer;
      try {
        const DragRequest R = parseDragLine(text, line, numTargets);
        def.setDraggedPoints(R.points);
        deform::Summary S;
        const planar::PlanarWebSurface result =
            def.solve(&S, R.reset || !solvedOnce ? nullptr : &current);
        nlohmann::ordered_json targets = nlohmann::ordered_json::array();
        for (int i = 0; i < numTargets; ++i) {
          const auto& uv = F.targets[i].uv;
          targets.push_back({{"uv", {uv[0], uv[1]}},
                             {"target", vec(R.points[i])},
                             {"reached", vec(result.point(uv[0], uv[1]))},
                             {"distance", S.targetDistances[i]}});
        }
        const auto curves = nlohmann::ordered_json::parse(io::planarToJson(
            result, F.planar.domain, F.planar.h, F.planar.name, F.planar.units))["curves"];
        answer = {{"line", line},
                  {"id", R.id},
                  {"success", S.success},
                  {"termination", S.termination},
                  {"message", S.message},
                  {"warm_start", S.warmStart},
                  {"iterations", S.iterations},
                  {"evaluations", S.evaluations},
                  {"time_s", S.timeS},
                  {"curves", curves},
                  {"quality",
                   {{"energy", S.finalEnergy},
                    {"fairing_energy", S.fairingEnergy},
                    {"targets", targets},
                    {"max_auxiliary_displacement", S.maxAuxiliaryDisplacement},
                    {"max_far_displacement", S.maxFarDisplacement},
                    {"constraints_satisfied", S.constraintsSatisfied},
                    {"min_constraint_margin", S.minConstraintMargin},
                    {"epsilon", S.epsilon}}}};
        if (!allFinite(answer))
          throw io::SolveError("the solve gave a non-finite figure; the web is unchanged");
        if (S.success) {
          current = result;
          solvedOnce = true;
        } else {
          failedSolve = true;
        }
      } catch (const io::InputError& e) {
        badLine = true;
        answer = {{"line", line}, {"error", e.what()}};
      } catch (const io::SolveError& e) {
        failedSolve = true;
        answer = {{"line", line}, {"error", e.what()}};
      } catch (const std::invalid_argument& e) {  // the kernel refused the points
        badLine = true;
        answer = {{"line", line}, {"error", "line " + std::to_string(line) + ": " + e.what()}};
      }
      if (answer.contains("error") && !quiet)
        std::cerr << "hexweb deform --drag: " << answer["error"].get<std::string>() << "\n";
      std::cout << answer.dump() << std::endl;  // one line per drag, flushed
    }
    if (!outDir.empty()) {
      // The last accepted drag's web as `hexweb deform` writes it.
      io::PlanarFile P = F.planar;
      P.surface = current;
      P.planes = planar::PlaneWeb::fromSurface(current);
      Json constraints, quality;
      std::optional<planar::TrivialityReport> triviality;
      writeWebFolder(P, outDir, &constraints, &quality, &triviality);
    }
    return badLine ? 2 : failedSolve ? 3 : 0;
  });
}

}  // namespace hexweb::app
