// Sweep file "hexweb-sweep/1" (ARCHITECTURE.md, "Sweep file"): a base job and the values to try
// for job fields named by JSON path, as a grid (the product of the value lists) and/or a list of
// explicit variants. parseSweep checks everything before anything runs: the base job, every path
// against the base job, every value's JSON type against the base value, and every resulting job
// with io::parseJob. Errors are io::InputError "SWEEP: field: what".
//
//   { "format": "hexweb-sweep/1", "base": "jobs/fig06_planar_web.json",
//     "grid": { "lattice.vertices": [3000, 6000], "properties[2].every": [4, 6] },
//     "variants": [ { "fairing[0].weight": 0.1 } ] }
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/job.h"

namespace hexweb::io {

// One step of a JSON path: an object key or an array index.
struct JsonPathStep {
  std::string key;  // empty for an index step
  int index = -1;   // >= 0 for an index step
};

// "lattice.vertices" -> {lattice}{vertices}; "properties[2].every" -> {properties}{2}{every}.
// Throws io::InputError "`where`: ..." on a malformed path.
std::vector<JsonPathStep> parseJsonPath(const std::string& path, const std::string& where);

// Sets the value at `path` inside `doc`. Every step but the last must exist in `doc`; the last
// may be a new object key (the job parser decides whether the job accepts it). An existing
// value must keep its JSON type (numbers are one type). `where` prefixes messages.
// Returns true when the path existed.
bool setJsonPath(nlohmann::ordered_json& doc, const std::string& path,
                 const nlohmann::ordered_json& value, const std::string& where);

struct SweepEdit {
  std::string path;              // JSON path into the job, e.g. "properties[2].every"
  nlohmann::ordered_json value;  // the value put there
};

struct SweepVariant {
  int index = 0;                 // 0-based, grid product first (first key slowest), then variants
  std::string id;                // "v0003": the variant's folder name
  std::vector<SweepEdit> edits;  // in the order of `Sweep::parameters`
  // The variant's job file text (hexweb-job/1): the base job with the edits applied, its file
  // paths made absolute (so it runs from any folder) and its name suffixed with the id.
  std::string jobText;
  JobSpec job;  // jobText parsed (paths resolved against the base job's folder)
};

struct Sweep {
  std::filesystem::path file;           // the sweep file (absolute)
  std::filesystem::path baseJob;        // the base job file (absolute)
  std::vector<std::string> parameters;  // every edited path, first appearance first
  std::vector<SweepVariant> variants;
};

// Reads and validates a sweep file; `base` is relative to the sweep file's folder.
Sweep readSweep(const std::filesystem::path& file);
// Same from text; `file` is used for messages and to resolve `base`.
Sweep parseSweep(const std::string& text, const std::filesystem::path& file);

// Id of the variant with this index in a sweep of `count` variants: "v" + zero-padded index
// (at least 4 digits).
std::string variantId(int index, int count);

}  // namespace hexweb::io
