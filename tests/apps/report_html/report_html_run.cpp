// A finished run for the browser tests: `report_html_run JOB DIR` runs the job as `hexweb run`
// does (io outputs through writeRunOutputs) and writes DIR/report.html with io::reportHtml.
#include <chrono>
#include <cstdio>
#include <exception>

#include "io/output_dir.h"
#include "io/pipeline/run.h"
#include "io/report_html.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: report_html_run JOB.json OUT_DIR\n");
    return 2;
  }
  try {
    using namespace hexweb;
    const pipeline::LoadedJob lj = pipeline::loadJob(argv[1]);
    const pipeline::RunResult r = pipeline::runJob(lj, {});
    pipeline::writeRunOutputs(lj, r, argv[2]);
    const auto t0 = std::chrono::steady_clock::now();
    const std::string page =
        io::reportHtml(r.web, r.quality, lj.surface.get(), lj.boundary.get(), lj.job.name);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    io::writeFileAtomic(std::filesystem::path(argv[2]) / "report.html", page);
    std::printf("%s: %d vertices, report.html %.0f kB in %.0f ms\n", argv[2],
                r.web.lattice.numVertices(), page.size() / 1024.0, ms);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "report_html_run: %s\n", e.what());
    return 1;
  }
  return 0;
}
