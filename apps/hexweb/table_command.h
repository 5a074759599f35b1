// `hexweb table` (the paper's Fig. 11 table): runs the job of every row of a Fig. 11 manifest
// (io/fig11_manifest.h, "hexweb-fig11/1") in-process N times, and writes DIR/FIG11.md (our line
// and the paper's line per row, the verdict per row), DIR/fig11.json and each row's run outputs
// (web.json, quality.json, report.html, ...) in DIR/<job stem>/.
#pragma once

#include <filesystem>
#include <string>

namespace hexweb::app {

struct TableOptions {
  std::filesystem::path manifest;
  std::filesystem::path outDir;
  int repeat = 1;           // runs per row; the median wall time is reported
  std::string rows;         // figure numbers "1,7"; empty: every row
  bool quiet = false;       // no progress on stderr, no table on stdout
  bool json = false;        // fig11.json on stdout instead of the Markdown
  std::string commandLine;  // for the header of FIG11.md
};

// Validates the whole manifest, --rows and every selected job (loaded and its initial web built)
// before running anything: io::InputError on bad input, nothing written. A row whose run fails
// throws (io::InputError or another exception, naming the row) and nothing is written either.
// Returns 0 when every row ran, whether or not it meets the paper (the table says which).
int runTableCommand(const TableOptions& options);

// The command line as one shell-quoted string (for the header of FIG11.md).
std::string commandLine(int argc, char** argv);

}  // namespace hexweb::app
