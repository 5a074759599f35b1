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
#include "io/pipeline/planar.h"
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
    const pipeline::PlanarResult r = pipeline::planarWeb(io::readPlanarFile(file));
    pipeline::writePlanarOutputs(r, outDir);
    const Json& constraints = r.constraints;
    const Json& quality = r.qualityJson;
    const std::optional<planar::TrivialityReport>& triviality = r.quality.triviality;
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
    const pipeline::DeformResult D = pipeline::deformWeb(F);
    pipeline::writeDeformOutputs(D, outDir);
    const deform::Summary& S = D.summary;
    const Json& summary = D.summaryJson;
    const Json& targets = summary["targets"];
    const double diag = summary["bbox_diagonal"].get<double>();
    if (!quiet) {
      std::fprintf(stderr, "hexweb deform: %s (%.1f ms)\n", S.message.c_str(), S.timeS * 1e3);
      for (const auto& t : targets)
        std::fprintf(stderr, "  target at (%g, %g): distance %.4g (%.3g of bbox)\n",
                     t["uv"][0].get<double>(), t["uv"][1].get<double>(),
                     t["distance"].get<double>(), t["distance"].get<double>() / diag);
      printSummary("  deformed web", D.result.constraints, D.result.qualityJson,
                   D.result.quality.triviality);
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
      pipeline::writePlanarOutputs(pipeline::planarWeb(P), outDir);
    }
    return badLine ? 2 : failedSolve ? 3 : 0;
  });
}

}  // namespace hexweb::app
