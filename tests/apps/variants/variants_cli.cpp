// `hexweb variants` with the arguments of the hexweb command line, for the tests:
//   hexweb_variants_cli variants SWEEP.json -o DIR [-j N] [--shard i/n] [--sort COLUMN] [--quiet]
//   hexweb_variants_cli variants --merge DIR1 DIR2 ... -o DIR
#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/hexweb/variants_command.h"
#include "io/job.h"

int main(int argc, char** argv) {
  CLI::App app{"hexweb variants (test driver)"};
  app.require_subcommand(1);
  std::vector<std::string> inputs;
  std::string outDir, shard, sortBy;
  int jobs = 1;
  bool merge = false, quiet = false;
  CLI::App* variants = app.add_subcommand("variants", "run a sweep file (hexweb-sweep/1)");
  variants->add_option("INPUT", inputs, "sweep file; with --merge the folders to merge")
      ->required();
  variants->add_option("-o,--output", outDir, "output folder")->required();
  variants->add_option("-j,--jobs", jobs, "parallel workers");
  variants->add_option("--shard", shard, "run part i of n (i/n)");
  variants->add_option("--sort", sortBy, "summary column to sort by (-COLUMN: descending)");
  variants->add_flag("--merge", merge, "merge the summaries of shard folders");
  variants->add_flag("--quiet,-q", quiet, "no progress on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    std::vector<std::filesystem::path> mergeInputs;
    std::filesystem::path sweep;
    if (merge) {
      mergeInputs.assign(inputs.begin(), inputs.end());
    } else {
      if (inputs.size() != 1) {
        std::cerr << "hexweb: variants: expected one sweep file\n";
        return 2;
      }
      sweep = inputs.front();
    }
    return hexweb::app::runVariantsCommand(sweep, outDir, jobs, shard, merge, mergeInputs, sortBy,
                                           quiet);
  } catch (const hexweb::io::InputError& e) {
    std::cerr << "hexweb: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hexweb: internal error: " << e.what() << "\n";
    return 1;
  }
}
