// `hexweb variants` (ARCHITECTURE.md "Sweep file"): runs every variant of a sweep file
// (io/sweep.h) as a child `hexweb run` process, N at a time, each in DIR/<id>/ (job.json, run.log,
// variant.json and the run's outputs), and writes DIR/summary.csv and DIR/summary.md.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace hexweb::app {

// Run mode (merge == false): validates the whole sweep first (io::InputError, nothing written),
// then runs the variants of `shard` ("i/n", 1 <= i <= n: variants with index % n == i - 1; empty:
// all) on `jobs` workers. Variants whose folder already holds a finished run of the same job are
// skipped (resume); a failing variant is recorded as failed and the others go on. Progress
// (done/total, running, failed, ETA) goes to stderr unless `quiet`. The child processes run the
// `hexweb` binary named by the environment variable HEXWEB_BIN, else this executable; each
// child is pinned to one CPU (worker k to the k-th allowed CPU), so that a variant's figures are
// reproducible bit for bit whatever -j is: use -j = number of cores. SIGINT/SIGTERM stop the
// children and leave the finished variants for a rerun.
//
// Merge mode: `mergeInputs` are output folders of shards of one sweep; their variant folders are
// copied into `outDir` (unless it is one of them) and one summary of all variants is written,
// the same as a single run would write.
//
// `sortBy`: a summary column (e.g. "planarity", "time_s", "lattice.vertices"), "-" in front for
// descending; empty: variant order. Returns 0 when every variant succeeded, 1 when some failed,
// 130 when interrupted. `thumbnails`: render each finished variant's thumb.png with
// hexweb-render (headless Chromium) and show it in summary.md beside the link to its report.
int runVariantsCommand(const std::filesystem::path& sweep, const std::filesystem::path& outDir,
                       int jobs, const std::string& shard, bool merge,
                       const std::vector<std::filesystem::path>& mergeInputs,
                       const std::string& sortBy, bool quiet, bool thumbnails = false);

}  // namespace hexweb::app
