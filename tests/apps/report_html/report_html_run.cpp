// A finished run for the browser tests: `report_html_run JOB DIR` runs the job as `hexweb run`
// does (io outputs through writeRunOutputs) and writes DIR/report.html with io::reportHtml.
#include <cstdio>
#include <exception>

#include "apps/hexweb/run_job.h"
#include "io/output_dir.h"
#include "io/report_html.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: report_html_run JOB.json OUT_DIR\n");
    return 2;
  }
  try {
    using namespace hexweb;
    const app::LoadedJob lj = app::loadJob(argv[1]);
    const app::RunResult r = app::runJob(lj, {});
    app::writeRunOutputs(lj, r, argv[2]);
    io::writeFileAtomic(std::filesystem::path(argv[2]) / "report.html",
                        io::reportHtml(r.web, r.quality, lj.surface.get(), lj.boundary.get(),
                                       lj.job.name));
    std::printf("%s: %d vertices\n", argv[2], r.web.lattice.numVertices());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "report_html_run: %s\n", e.what());
    return 1;
  }
  return 0;
}
