// Continuous planar webs (paper Sec. 2) and their deformation (Sec. 4) as the pipeline library
// runs them for `hexweb planar`, `hexweb deform` (and --drag) and the Python module: a
// hexweb-planar/1 file sampled into a discrete web with its Prop. 3 / Cor. 4 report and
// planarity figures; a hexweb-deform/1 file solved, sampled and summarized. The JSON objects
// are the files' contents (io/README.md, "hexweb planar" and "hexweb deform").
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "io/planar_file.h"
#include "kernel/analysis/quality.h"
#include "kernel/deform/deformation.h"
#include "kernel/lattice/web.h"

namespace hexweb::pipeline {

struct PlanarResult {
  io::PlanarFile planar;            // the web (for a deformation: the deformed curves)
  lattice::Web web;                 // sampled with planar.h
  analysis::QualityReport quality;  // measureQuality(web, {}): the Fig. 4 triviality test
  nlohmann::json constraints;       // constraints.json (hexweb-planar-constraints/1)
  nlohmann::json qualityJson;       // quality.json (hexweb-planar-quality/1)
};

struct DeformResult {
  PlanarResult result;         // the deformed web
  deform::Summary summary;     // summary.success false: the solve could not satisfy the input
  nlohmann::json summaryJson;  // summary.json (hexweb-deform-summary/1)
};

// Samples and measures P. Throws std::invalid_argument / std::domain_error when the kernel
// rejects the geometry (a degenerate curve, a point at infinity).
PlanarResult planarWeb(const io::PlanarFile& P);
// Solves F's deformation (eq. 12 under the Cor. 4 constraints) and measures the result.
DeformResult deformWeb(const io::DeformFile& F);

// web.json, web.obj, curves.json (curve webs), constraints.json, quality.json, report.html;
// for a deformation also summary.json. All or nothing (io::OutputDir).
void writePlanarOutputs(const PlanarResult& r, const std::filesystem::path& dir);
void writeDeformOutputs(const DeformResult& r, const std::filesystem::path& dir);

}  // namespace hexweb::pipeline
