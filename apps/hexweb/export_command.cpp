#include "apps/hexweb/export_command.h"

#include <cstdio>
#include <iostream>

#include "io/pipeline/export.h"
#include "io/web_io.h"

namespace hexweb::app {

int runExportCommand(const std::filesystem::path& web, const std::filesystem::path& job,
                     const std::filesystem::path& outDir, bool quiet) {
  io::cad::ExportOptions options =
      job.empty() ? io::cad::ExportOptions::all() : pipeline::exportOptionsOfJob(job);
  if (job.empty()) options.file = web.string();
  const io::cad::ExportSummary s = pipeline::exportWeb(io::readWeb(web), options, outDir);
  if (!quiet) {
    std::string files;
    for (const auto& f : s.files) files += (files.empty() ? "" : ", ") + f;
    std::fprintf(stderr,
                 "hexweb export: %d members, %d ribs, %d strips, %d nodes, %d sheets "
                 "(max strip straightness error %.3g) in %.2f s -> %s: %s\n",
                 s.members, s.ribs, s.strips, s.nodes, s.sheets, s.maxStraightnessError, s.seconds,
                 s.folder.string().c_str(), files.c_str());
    if (s.repetition)
      std::fprintf(stderr,
                   "hexweb export: repetition classes within %g %s%s: %zu member classes for %d "
                   "members, %zu rib classes for %d ribs (%.3f s)\n",
                   s.repetition->tolerance, s.repetition->units.c_str(),
                   s.repetition->mirror ? " (mirror images alike)" : "",
                   s.repetition->members.classes.size(), s.members,
                   s.repetition->ribs.classes.size(), s.ribs, s.repetition->seconds);
  }
  return 0;
}

}  // namespace hexweb::app
