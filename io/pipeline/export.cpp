#include "io/pipeline/export.h"

#include "io/json_reader.h"
#include "io/output_dir.h"

namespace hexweb::pipeline {

io::cad::ExportOptions exportOptionsOfJobText(const std::string& text,
                                              const std::filesystem::path& origin) {
  const std::string name = origin.string();
  const io::Json doc = io::parseJsonText(text, name);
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

io::cad::ExportOptions exportOptionsOfJob(const std::filesystem::path& job) {
  return exportOptionsOfJobText(io::readTextFile(job, "a job file"), job);
}

io::cad::ExportSummary exportWeb(const lattice::Web& web, const io::cad::ExportOptions& options,
                                 const std::filesystem::path& outDir) {
  io::OutputDir out(outDir);  // an unwritable destination fails before the work
  if (!options.step && !options.iges && !options.layout && !options.cutlist)
    throw io::InputError(options.file +
                         ": export: expected at least one of \"step\", \"iges\", \"layout\", "
                         "\"cutlist\" set to true, got none");
  const io::cad::ExportSummary s = io::cad::addExportFiles(web, options, out);
  out.commit();
  return s;
}

}  // namespace hexweb::pipeline
