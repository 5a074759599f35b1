#include "apps/hexweb/export_command.h"

#include <cstdio>
#include <iostream>

#include "io/cad/export.h"
#include "io/json_reader.h"
#include "io/output_dir.h"
#include "io/web_io.h"

namespace hexweb::app {

io::cad::ExportOptions exportOptionsOfJob(const std::filesystem::path& job) {
  const std::string name = job.string();
  const io::Json doc = io::parseJsonText(io::readTextFile(job, "a job file"), name);
  const io::JsonNode root(doc, name);
  if (!doc.is_object()) root.failValue("a JSON object (a hexweb-job/1 file)");
  const auto ex = root.find("export");
  if (!ex) {
    io::cad::ExportOptions all = io::cad::ExportOptions::all();
    all.file = name;
    return all;
  }
  return io::cad::parseExportOptions(ex->json(), name);
}

int runExportCommand(const std::filesystem::path& web, const std::filesystem::path& job,
                     const std::filesystem::path& outDir, bool quiet) {
  io::OutputDir out(outDir);  // an unwritable destination fails before the work
  io::cad::ExportOptions options =
      job.empty() ? io::cad::ExportOptions::all() : exportOptionsOfJob(job);
  if (job.empty()) options.file = web.string();
  if (!options.step && !options.iges && !options.layout && !options.cutlist)
    throw io::InputError(options.file +
                         ": export: expected at least one of \"step\", \"iges\", \"layout\", "
                         "\"cutlist\" set to true, got none");
  const lattice::Web w = io::readWeb(web);
  const io::cad::ExportSummary s = io::cad::addExportFiles(w, options, out);
  out.commit();
  if (!quiet) {
    std::string files;
    for (const auto& f : s.files) files += (files.empty() ? "" : ", ") + f;
    std::fprintf(stderr,
                 "hexweb export: %d members, %d ribs, %d strips, %d nodes, %d sheets "
                 "(max strip straightness error %.3g) in %.2f s -> %s: %s\n",
                 s.members, s.ribs, s.strips, s.nodes, s.sheets, s.maxStraightnessError, s.seconds,
                 out.dir().string().c_str(), files.c_str());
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
