// quality.json ("hexweb-quality/1") and report.md of a run: the Fig. 11 columns (absolute and
// relative, per family), the Fig. 4 triviality test, the solver summary and the d.o.f. count.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "kernel/analysis/dof.h"
#include "kernel/analysis/quality.h"
#include "kernel/solve/levenberg_marquardt.h"

namespace hexweb::io {

// Optional parts may be null. `untrimmed`: q is of the web trimmed to the boundary curve (the
// result) and this is of the optimized web reaching past it (quality.json's "untrimmed",
// report.md's section "Before trimming"); `initial` is the start of the optimized web.
std::string qualityToJson(const analysis::QualityReport& q, const analysis::QualityReport* initial,
                          const solve::Summary* summary, const analysis::DofCount* dof,
                          const std::string& jobName,
                          const analysis::QualityReport* untrimmed = nullptr);
std::string reportMarkdown(const analysis::QualityReport& q, const analysis::QualityReport* initial,
                           const solve::Summary* summary, const analysis::DofCount* dof,
                           const std::string& jobName, const std::string& jobFile,
                           const analysis::QualityReport* untrimmed = nullptr);
std::string dofText(const analysis::DofCount& dof);
// The "triviality" object of quality.json (null when the test does not apply); the same object
// in every report (`hexweb run`, `check`, `planar`, `deform`).
nlohmann::json trivialityJson(const std::optional<planar::TrivialityReport>& t);
// One line for a summary: "Fig. 4 triviality test: not trivial (...)", "... TRIVIAL (...)" or
// "... does not apply (...)".
std::string trivialityLine(const std::optional<planar::TrivialityReport>& t);
// The warning for a trivial web: a projection of a line web, which exists on every surface.
std::string trivialityWarning(const planar::TrivialityReport& t);
// The paper's column name of a quality figure (Fig. 11): "planarity" -> "m_planar".
const char* figureLabel(const std::string& name);

}  // namespace hexweb::io
