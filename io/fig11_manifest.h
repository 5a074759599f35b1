// Fig. 11 manifest "hexweb-fig11/1" (models/fig11.json, format in models/README.md): the rows of
// the paper's Fig. 11 table, each a job file and the paper's figures for it. Read by
// `hexweb table`. Every problem throws io::InputError "FILE: json.path: ..." (io/README.md).
//
//   { "format": "hexweb-fig11/1", "description": "...",
//     "rows": [ { "figure": "4, 6", "job": "jobs/fig06_planar_web.json", "what": "...",
//                 "paper": { "vertices": 5155, "seconds": 66, "planarity": 0.009 },
//                 "paper_weights": { "planarity": 9 } } ] }
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hexweb::io {

// The quality figures of the table in the paper's column order (quality.json names).
const std::vector<std::string>& fig11Figures();

struct Fig11Row {
  std::string figure;                     // "4, 6"
  std::string jobText;                    // the "job" value as written
  std::filesystem::path job;              // resolved against the manifest's folder (not checked)
  std::string what;                       // free text
  std::optional<int> vertices;            // paper.vertices
  std::optional<double> seconds;          // paper.seconds
  std::map<std::string, double> figures;  // paper relative figures by quality.json name
  std::map<std::string, double> weights;  // paper_weights by quality.json name
  // The figure numbers of `figure` ("4, 6" -> {"4", "6"}).
  std::vector<std::string> figureNumbers() const;
};

struct Fig11Manifest {
  std::string file;  // as given, for messages
  std::string description;
  std::vector<Fig11Row> rows;
  // JSON path of row k for messages: "rows[k]".
  static std::string rowPath(size_t k) { return "rows[" + std::to_string(k) + "]"; }
};

// Reads and validates the manifest (structure, types, keys); does not open the job files.
Fig11Manifest readFig11Manifest(const std::filesystem::path& file);
Fig11Manifest parseFig11Manifest(const std::string& text, const std::filesystem::path& file);

// The rows selected by `spec`: a comma-separated list of figure numbers ("1,7" selects the row
// of Fig. 1 and the row "7, 8"), in manifest order, each row once; empty: all rows. Throws
// io::InputError "--rows: ..." for an empty item or a figure no row has.
std::vector<size_t> selectFig11Rows(const Fig11Manifest& manifest, const std::string& spec);

}  // namespace hexweb::io
