// Fabrication data of a web (issue 5) as the pipeline library writes it for `hexweb export`,
// the Python module and the FreeCAD macro: web.step, web.igs, layout.step/.svg, cutlist.csv
// and nodes.csv, as an "export" block (io::cad::ExportOptions) asks.
#pragma once

#include <filesystem>
#include <string>

#include "io/cad/export.h"
#include "io/cad/export_options.h"
#include "kernel/lattice/web.h"

namespace hexweb::pipeline {

// The job's "export" block parsed with io::cad::parseExportOptions (ExportOptions::all() when
// the job has none). Throws io::InputError naming the job file and the field.
io::cad::ExportOptions exportOptionsOfJob(const std::filesystem::path& job);
// The same for hexweb-job/1 JSON text standing for the file `origin`.
io::cad::ExportOptions exportOptionsOfJobText(const std::string& text,
                                              const std::filesystem::path& origin);

// Builds the files of `web` and writes them into outDir, all or nothing. Bad options (no file
// asked for) or an unwritable outDir throw io::InputError before any work.
io::cad::ExportSummary exportWeb(const lattice::Web& web, const io::cad::ExportOptions& options,
                                 const std::filesystem::path& outDir);

}  // namespace hexweb::pipeline
