#include "io/report.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace hexweb::io {

namespace {

using nlohmann::json;

json figureJson(const analysis::Figure& f) {
  if (!f.applies()) return nullptr;
  json j = {{"absolute", *f.overall}, {"relative", *f.relative()}};
  json fam = json::object();
  for (int r = 0; r < 3; ++r)
    if (f.family[r])
      fam["L" + std::to_string(r + 1)] = {{"absolute", *f.family[r]},
                                          {"relative", *f.family[r] * f.scale}};
  if (!fam.empty()) j["per_family"] = fam;
  return j;
}

json figuresJson(const analysis::QualityReport& q) {
  json j = json::object();
  for (const analysis::Figure* f : q.figures()) j[f->name] = figureJson(*f);
  return j;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string cell(const analysis::Figure& f, bool relative) {
  if (!f.applies()) return "–";
  return num(relative ? *f.relative() : *f.overall);
}

std::string vec3(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.4g, %.4g, %.4g)", v.x(), v.y(), v.z());
  return buf;
}

json jsonVec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// "Fig. 4 triviality test" of report.md: the line, the warning, the start's verdict.
std::string trivialityMarkdown(const std::optional<planar::TrivialityReport>& t,
                               const std::optional<planar::TrivialityReport>* initial) {
  std::ostringstream o;
  o << "\n## Fig. 4 triviality test\n\n" << trivialityLine(t) << ".\n";
  if (t) {
    o << "\nSpread: e_P = n·z − d·w of the unit homogeneous Z = (z, w) fitted to the planes, "
         "in coordinates centred on the bounding box and scaled to diagonal 1 (for a finite Z "
         "near the web about its distance to plane P relative to the diagonal, for an ideal Z "
         "the sine of the angle between P and the direction). The verdict looks at the "
      << num(100.0 * t->quantile) << "% of the planes nearest Z.\n";
    if (t->trivial) o << "\n> **" << trivialityWarning(*t) << "**\n";
  }
  if (initial && *initial)
    o << "\nStart web: " << ((*initial)->trivial ? "TRIVIAL" : "not trivial") << " (spread of "
      << num(100.0 * (*initial)->quantile) << "% of the planes " << num((*initial)->quantileSpread)
      << ").\n";
  return o.str();
}

// Congruence to the master curve (paper Sec. 3.3): the figure and every polyline, worst first.
json congruenceJson(const analysis::QualityReport& q) {
  if (!q.congruence.applies()) return nullptr;
  json j = figureJson(q.congruence);
  j["what"] =
      "per polyline asked to be congruent: the largest distance of its vertices to the master "
      "curve after the best rigid fit (from scratch, independent of the optimizer's motions); "
      "worst first";
  json pls = json::array();
  for (const auto& d : q.congruenceDeviations)
    pls.push_back({{"polyline", "L" + std::to_string(d.family) + "(" + std::to_string(d.index) +
                                    (d.part > 0 ? ", part " + std::to_string(d.part) : "") + ")"},
                   {"family", d.family},
                   {"index", d.index},
                   {"part", d.part},
                   {"vertices", d.vertices},
                   {"master", d.master},
                   {"degenerate", d.degenerate},
                   {"absolute", d.deviation},
                   {"relative", d.deviation * q.congruence.scale}});
  j["polylines"] = pls;
  j["degenerate_master"] = q.congruenceDegenerateMaster;
  return j;
}

std::string congruenceMarkdown(const analysis::QualityReport& q) {
  if (!q.congruence.applies()) return "";
  std::ostringstream o;
  o << "\n## Congruence to the master curve (paper Sec. 3.3)\n\n"
    << "Largest distance of a polyline's vertices to the master curve after the best rigid fit "
       "(computed from scratch, not from the optimizer's motions): "
    << num(*q.congruence.relative()) << " relative, " << num(*q.congruence.overall)
    << " absolute, over " << q.congruenceDeviations.size() << " polylines.\n\n"
    << "| polyline | vertices | relative | absolute |\n|---|---|---|---|\n";
  const size_t shown = std::min<size_t>(q.congruenceDeviations.size(), 10);
  for (size_t k = 0; k < shown; ++k) {
    const auto& d = q.congruenceDeviations[k];
    o << "| L" << d.family << "(" << d.index
      << (d.part > 0 ? ", part " + std::to_string(d.part) : "") << ")"
      << (d.master ? (d.degenerate ? " (master, degenerate: its points coincide)" : " (master)")
                   : "")
      << " | " << d.vertices << " | " << num(d.deviation * q.congruence.scale) << " | "
      << num(d.deviation) << " |\n";
  }
  if (shown < q.congruenceDeviations.size())
    o << "\nThe worst " << shown << " of " << q.congruenceDeviations.size()
      << " polylines; quality.json \"congruence\" lists all.\n";
  return o.str();
}

}  // namespace

const char* figureLabel(const std::string& name) {
  if (name == "max_kappa_g") return "max κg";
  if (name == "planarity") return "m_planar";
  if (name == "circularity") return "m_circular";
  if (name == "fairness_ii") return "m_fair,II";
  if (name == "fairness_iii") return "m_fair,III";
  if (name == "proximity") return "m_prox";
  if (name == "boundary") return "m_bdry";
  if (name == "guides") return "m_guides";
  return name.c_str();
}

std::string qualityToJson(const analysis::QualityReport& q, const analysis::QualityReport* initial,
                          const solve::Summary* summary, const analysis::DofCount* dof,
                          const std::string& jobName, const analysis::QualityReport* untrimmed) {
  json j;
  j["format"] = "hexweb-quality/1";
  j["job"] = jobName;
  j["vertices"] = q.numVertices;
  j["triangles"] = q.numTriangles;
  j["bbox_diagonal"] = q.bboxDiagonal;
  j["mean_edge"] = q.meanEdge;
  j["relative_means"] =
      "lengths divided by bbox_diagonal, curvatures multiplied by it (web scaled to diagonal 1)";
  j["figures"] = figuresJson(q);
  j["triviality"] = trivialityJson(q.triviality);
  if (q.congruence.applies()) j["congruence"] = congruenceJson(q);
  if (untrimmed) {
    j["trimmed"] = true;
    j["untrimmed"] = {{"file", "web-untrimmed.json"},
                      {"vertices", untrimmed->numVertices},
                      {"triangles", untrimmed->numTriangles},
                      {"bbox_diagonal", untrimmed->bboxDiagonal},
                      {"figures", figuresJson(*untrimmed)},
                      {"triviality", trivialityJson(untrimmed->triviality)}};
  }
  if (initial) {
    j["initial_figures"] = figuresJson(*initial);
    j["initial_triviality"] = trivialityJson(initial->triviality);
    if (initial->congruence.applies()) j["initial_congruence"] = congruenceJson(*initial);
  }
  if (summary) {
    json s;
    s["termination"] = solve::toString(summary->termination);
    s["message"] = summary->message;
    s["iterations"] = summary->iterations;
    s["accepted_steps"] = summary->acceptedSteps;
    s["variables"] = summary->numVariables;
    s["residuals"] = summary->numResiduals;
    s["nonzeros"] = summary->nonZeros;
    s["factor_nonzeros"] = summary->factorNonZeros;
    s["linear_solver"] = summary->linearSolver;
    s["pcg_iterations"] = summary->pcgIterations;
    s["pcg_fallbacks"] = summary->pcgFallbacks;
    s["exact_finish_at"] = summary->exactFinishAt;
    s["initial_energy"] = summary->initialEnergy;
    s["final_energy"] = summary->finalEnergy;
    json terms = json::array();
    for (size_t k = 0; k < summary->termNames.size(); ++k)
      terms.push_back({{"term", summary->termNames[k]},
                       {"initial", summary->initialTermEnergies[k]},
                       {"final", summary->finalTermEnergies[k]}});
    s["terms"] = terms;
    s["time_s"] = {{"total", summary->timeTotal},       {"update", summary->timeUpdate},
                   {"evaluate", summary->timeEvaluate}, {"assemble", summary->timeAssemble},
                   {"analyze", summary->timeAnalyze},   {"factorize", summary->timeFactorize},
                   {"solve", summary->timeSolve}};
    j["solver"] = s;
  }
  if (dof) {
    json d;
    d["variables"] = dof->variables;
    d["conditions"] = dof->conditions();
    d["remaining"] = dof->remaining();
    json lines = json::array();
    for (const auto& l : dof->lines)
      lines.push_back(
          {{"property", l.what}, {"polylines", l.polylines}, {"conditions", l.conditions}});
    d["by_property"] = lines;
    j["dof"] = d;
  }
  return j.dump(2) + "\n";
}

json trivialityJson(const std::optional<planar::TrivialityReport>& t) {
  if (!t) return nullptr;
  json j;
  j["planes"] = t->planes;
  j["family_planes"] = t->familyPlanes;
  j["finite"] = t->finite;
  j["Z"] = t->finite ? jsonVec(t->Z) : json(nullptr);
  j["direction"] = t->finite ? json(nullptr) : jsonVec(t->direction);
  j["distance_diagonals"] = t->finite ? json(t->distanceInDiagonals) : json(nullptr);
  j["rms_spread"] = t->rmsSpread;
  j["max_spread"] = t->maxSpread;
  j["quantile"] = t->quantile;
  j["quantile_spread"] = t->quantileSpread;
  j["distance_to_planes"] =
      t->finite ? json{{"rms", *t->rmsDistance}, {"max", *t->maxDistance}} : json(nullptr);
  j["tolerance"] = t->tolerance;
  j["trivial"] = t->trivial;
  j["verdict"] = t->trivial ? "trivial" : "not trivial";
  return j;
}

std::string trivialityLine(const std::optional<planar::TrivialityReport>& t) {
  std::ostringstream o;
  o << "Fig. 4 triviality test: ";
  if (!t) {
    o << "does not apply (it needs the planes of polylines asked to be planar, horizontal or "
         "vertical in at least two families)";
    return o.str();
  }
  o << (t->trivial ? "TRIVIAL" : "not trivial") << ", " << t->planes << " planes (L1 "
    << t->familyPlanes[0] << ", L2 " << t->familyPlanes[1] << ", L3 " << t->familyPlanes[2]
    << "), ";
  if (t->finite)
    o << "best-fit Z " << vec3(t->Z) << " (" << num(t->distanceInDiagonals)
      << " diagonals from the web's centre)";
  else
    o << "best-fit Z at infinity, direction " << vec3(t->direction);
  o << "; homogeneous spread of " << num(100.0 * t->quantile) << "% of the planes "
    << num(t->quantileSpread) << (t->trivial ? " <= " : " > ") << "tolerance " << num(t->tolerance)
    << " (max " << num(t->maxSpread) << ", rms " << num(t->rmsSpread) << ")";
  if (t->finite)
    o << "; distance of Z to the planes max " << num(*t->maxDistance) << ", rms "
      << num(*t->rmsDistance);
  return o.str();
}

std::string trivialityWarning(const planar::TrivialityReport& t) {
  std::ostringstream o;
  o << "Warning: this is a trivial planar web (paper Sec. 2, Fig. 4): its planes ";
  if (t.finite) {
    o << "pass through one point Z " << vec3(t.Z)
      << ", so it is a web of lines projected from Z onto the surface";
    if (t.distanceInDiagonals > 10.0)
      o << " (Z is " << num(t.distanceInDiagonals)
        << " diagonals away: nearly a projection along one direction)";
  } else {
    o << "contain one direction " << vec3(t.direction)
      << ", so it is a web of lines projected along that direction onto the surface";
  }
  o << " - such a web exists on every surface.";
  return o.str();
}

std::string dofText(const analysis::DofCount& dof) {
  std::ostringstream o;
  o << "variables (3 #V): " << dof.variables << "\n";
  for (const auto& l : dof.lines)
    o << "  " << l.what << ": " << l.conditions << " conditions on " << l.polylines
      << " polylines\n";
  o << "conditions: " << dof.conditions() << "\n";
  o << "remaining d.o.f.: " << dof.remaining() << "\n";
  return o.str();
}

std::string reportMarkdown(const analysis::QualityReport& q, const analysis::QualityReport* initial,
                           const solve::Summary* summary, const analysis::DofCount* dof,
                           const std::string& jobName, const std::string& jobFile,
                           const analysis::QualityReport* untrimmed) {
  std::ostringstream o;
  o << "# hexweb run: " << jobName << "\n\n";
  o << "Job file `" << jobFile << "`; " << q.numVertices << " vertices, " << q.numTriangles
    << " triangles, bounding-box diagonal " << num(q.bboxDiagonal) << ", mean edge "
    << num(q.meanEdge) << ".\n\n";
  if (untrimmed)
    o << "Trimmed to the boundary curve (the result: web.json, the export): the optimized web "
         "reached past the curve with "
      << untrimmed->numVertices << " vertices (web-untrimmed.json, section \"Before trimming\"). "
      << "The column \"relative before\" is the start of the optimized web.\n\n";
  o << "## Quality (paper Fig. 11 columns)\n\n";
  o << "Relative figures: the web scaled to bounding-box diagonal 1.\n\n";
  o << "| figure | relative | absolute | L1 | L2 | L3 |";
  if (initial) o << " relative before |";
  o << "\n|---|---|---|---|---|---|" << (initial ? "---|" : "") << "\n";
  for (const analysis::Figure* f : q.figures()) {
    if (!f->applies()) continue;
    o << "| " << figureLabel(f->name) << " | " << cell(*f, true) << " | " << cell(*f, false);
    for (int r = 0; r < 3; ++r) o << " | " << (f->family[r] ? num(*f->family[r] * f->scale) : "–");
    if (initial) {
      for (const analysis::Figure* g : initial->figures())
        if (g->name == f->name) o << " | " << cell(*g, true);
    }
    o << " |\n";
  }
  o << trivialityMarkdown(q.triviality, initial ? &initial->triviality : nullptr);
  o << congruenceMarkdown(q);
  if (initial && initial->congruence.applies() && q.congruence.applies())
    o << "\nStart web: " << num(*initial->congruence.relative()) << " relative (worst "
      << "polyline).\n";
  if (untrimmed) {
    o << "\n## Before trimming\n\nThe optimized web reaching past the curve (web-untrimmed.json), "
      << untrimmed->numVertices << " vertices, bounding-box diagonal "
      << num(untrimmed->bboxDiagonal) << "; m_bdry here is the curve to this web.\n\n";
    o << "| figure | relative | absolute | L1 | L2 | L3 |\n|---|---|---|---|---|---|\n";
    for (const analysis::Figure* f : untrimmed->figures()) {
      if (!f->applies()) continue;
      o << "| " << figureLabel(f->name) << " | " << cell(*f, true) << " | " << cell(*f, false);
      for (int r = 0; r < 3; ++r)
        o << " | " << (f->family[r] ? num(*f->family[r] * f->scale) : "–");
      o << " |\n";
    }
  }
  if (summary) {
    o << "\n## Solver\n\n";
    o << "Levenberg-Marquardt: " << solve::toString(summary->termination) << " ("
      << summary->message << ") after " << summary->iterations << " iterations ("
      << summary->acceptedSteps << " accepted), " << num(summary->timeTotal) << " s; "
      << summary->numVariables << " variables, " << summary->numResiduals << " residuals.\n\n";
    o << "| term | energy before | energy after |\n|---|---|---|\n";
    for (size_t k = 0; k < summary->termNames.size(); ++k)
      o << "| " << summary->termNames[k] << " | " << num(summary->initialTermEnergies[k]) << " | "
        << num(summary->finalTermEnergies[k]) << " |\n";
    o << "\nTime per phase (s): update " << num(summary->timeUpdate) << ", evaluate "
      << num(summary->timeEvaluate) << ", assemble " << num(summary->timeAssemble) << ", analyze "
      << num(summary->timeAnalyze) << ", factorize " << num(summary->timeFactorize) << ", solve "
      << num(summary->timeSolve) << ".\n";
  }
  if (dof) o << "\n## Degrees of freedom (paper Sec. 3.1-3.3)\n\n```\n" << dofText(*dof) << "```\n";
  return o.str();
}

}  // namespace hexweb::io
