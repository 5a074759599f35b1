// hexweb command line (ARCHITECTURE.md "Command line"): run, check, dof, planar, deform.
// Exit 0 on success, 2 on bad input (message on stderr, nothing written), 3 when a valid input
// cannot be solved (io::SolveError), 1 on internal failure.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/hexweb/commands.h"
#include "apps/hexweb/export_command.h"
#include "apps/hexweb/planar_commands.h"
#include "apps/hexweb/table_command.h"
#include "apps/hexweb/variants_command.h"
#include "io/job.h"
#include "io/pipeline/run.h"

int main(int argc, char** argv) {
  hexweb::pipeline::prepareProcess();  // malloc kept for reuse, no OCCT output on stdout
  CLI::App app{"hexweb — functional webs for freeform architecture (Deng, Pottmann, Wallner 2011)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hexweb 0.1.0");
  hexweb::app::CommonFlags common;
  auto addCommon = [&](CLI::App* sub) {
    sub->add_flag("--quiet,-q", common.quiet, "no progress on stderr");
    sub->add_flag("--json", common.json, "print the summary as JSON on stdout");
  };

  std::string jobFile, outDir, webFile, inputFile;
  CLI::App* run = app.add_subcommand("run", "optimize the web of a job file (hexweb-job/1)");
  run->add_option("JOB", jobFile, "job file")->required();
  run->add_option("-o,--output", outDir, "output folder (created; written all or nothing)")
      ->required();
  addCommon(run);

  CLI::App* check = app.add_subcommand("check", "quality figures of an existing web.json");
  check->add_option("WEB", webFile, "web file (hexweb-web/1)")->required();
  check->add_option("--job", jobFile, "job file giving the properties and the reference")
      ->required();
  addCommon(check);

  CLI::App* dof = app.add_subcommand("dof", "count variables, conditions and d.o.f. of a job");
  dof->add_option("JOB", jobFile, "job file")->required();
  addCommon(dof);

  CLI::App* planar =
      app.add_subcommand("planar", "sample a continuous planar web (hexweb-planar/1)");
  planar->add_option("FILE", inputFile, "planar web file")->required();
  planar->add_option("-o,--output", outDir, "output folder")->required();
  addCommon(planar);

  CLI::App* deform = app.add_subcommand("deform", "deform a continuous planar web by SQP");
  deform->add_option("FILE", inputFile, "deformation file")->required();
  bool drag = false;
  deform->add_option("-o,--output", outDir, "output folder (required unless --drag)");
  deform->add_flag("--drag", drag,
                   "interactive: one JSON line of target points per drag on stdin, one JSON "
                   "line of curves and quality per drag on stdout (io/README.md)");
  addCommon(deform);

  std::string exportJob;
  CLI::App* exportCmd = app.add_subcommand(
      "export", "fabrication data of a web: STEP/IGES members and ribs, layout, cut list");
  exportCmd->add_option("WEB", webFile, "web file (hexweb-web/1)")->required();
  exportCmd->add_option("--job", exportJob, "job file whose \"export\" block sets the options");
  exportCmd->add_option("-o,--output", outDir, "output folder")->required();
  exportCmd->add_flag("--quiet,-q", common.quiet, "no progress on stderr");

  std::vector<std::string> variantsInputs;
  std::string shard, sortBy;
  int jobs = 1;
  bool merge = false, thumbnails = false;
  CLI::App* variants =
      app.add_subcommand("variants", "run the design variants of a sweep file (hexweb-sweep/1)");
  variants->add_option("SWEEP", variantsInputs, "sweep file; with --merge: the shard folders")
      ->required();
  variants->add_option("-o,--output", outDir, "output folder")->required();
  variants->add_option("-j,--jobs", jobs, "parallel workers, one CPU each (default 1)");
  variants->add_option("--shard", shard, "run only part i of n (i/n, 1 <= i <= n)");
  variants->add_option("--sort", sortBy, "summary column to sort by (-COLUMN: descending)");
  variants->add_flag("--merge", merge, "join the output folders of shards into one summary");
  variants->add_flag("--thumbnails", thumbnails,
                     "render each variant's thumbnail (hexweb-render, headless Chromium) into "
                     "summary.md");
  variants->add_flag("--quiet,-q", common.quiet, "no progress on stderr");

  hexweb::app::TableOptions tableOpts;
  std::string tableManifest, tableOut;
  CLI::App* table = app.add_subcommand(
      "table",
      "run the rows of a Fig. 11 manifest (hexweb-fig11/1) and tabulate them against "
      "the paper");
  table->add_option("MANIFEST", tableManifest, "Fig. 11 manifest, e.g. models/fig11.json")
      ->required();
  table
      ->add_option("-o,--output", tableOut,
                   "output folder (FIG11.md, fig11.json, a folder per row)")
      ->required();
  table->add_option("--repeat", tableOpts.repeat, "runs per row; T is the median (default 1)");
  table->add_option("--rows", tableOpts.rows,
                    "only the rows of these figures, e.g. 1,7 (Fig. 1 and Fig. 7, 8)");
  table->add_flag("--quiet,-q", tableOpts.quiet, "no progress on stderr, no table on stdout");
  table->add_flag("--json", tableOpts.json, "print fig11.json on stdout instead of the Markdown");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (run->parsed()) return hexweb::app::cmdRun(jobFile, outDir, common);
    if (check->parsed()) return hexweb::app::cmdCheck(webFile, jobFile, common);
    if (dof->parsed()) return hexweb::app::cmdDof(jobFile, common);
    if (planar->parsed()) return hexweb::app::cmdPlanar(inputFile, outDir, common);
    if (deform->parsed())
      return drag ? hexweb::app::runDeformDragCommand(inputFile, outDir, common.quiet)
                  : hexweb::app::cmdDeform(inputFile, outDir, common);
    if (exportCmd->parsed())
      return hexweb::app::runExportCommand(webFile, exportJob, outDir, common.quiet);
    if (table->parsed()) {
      tableOpts.manifest = tableManifest;
      tableOpts.outDir = tableOut;
      tableOpts.commandLine = hexweb::app::commandLine(argc, argv);
      return hexweb::app::runTableCommand(tableOpts);
    }
    if (variants->parsed()) {
      if (!merge && variantsInputs.size() != 1)
        throw hexweb::io::InputError("variants: expected one sweep file (or --merge DIR...)");
      const std::vector<std::filesystem::path> dirs(variantsInputs.begin(), variantsInputs.end());
      return hexweb::app::runVariantsCommand(
          merge ? std::filesystem::path() : dirs.front(), outDir, jobs, shard, merge,
          merge ? dirs : std::vector<std::filesystem::path>{}, sortBy, common.quiet, thumbnails);
    }
  } catch (const hexweb::io::InputError& e) {
    std::cerr << "hexweb: " << e.what() << "\n";
    return 2;
  } catch (const hexweb::io::SolveError& e) {
    std::cerr << "hexweb: could not solve: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "hexweb: internal error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
