// `hexweb export WEB.json [--job JOB] -o DIR` (issue 5): fabrication data of an existing web —
// web.step, web.igs, layout.step/.svg, cutlist.csv — as the job's "export" block asks
// (without a job: everything, with the default profiles and strips).
#pragma once

#include <filesystem>

#include "io/pipeline/export.h"

namespace hexweb::app {

// The CLI over pipeline::exportWeb: reads the web, builds and writes the files into outDir all
// or nothing. Returns 0; bad input (web, job, options, unwritable outDir) throws
// io::InputError before anything is written.
// Progress and a summary go to stderr unless `quiet`.
int runExportCommand(const std::filesystem::path& web, const std::filesystem::path& job,
                     const std::filesystem::path& outDir, bool quiet);

}  // namespace hexweb::app
