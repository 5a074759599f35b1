// hexweb-bench-export: fabrication export (issue 5) of a >= 13k-vertex web with ribs on every
// member to web.step, web.igs, layout.step/.svg and cutlist.csv; prints the median of several
// runs and the per-phase times of the last one.
//   hexweb-bench-export [--runs N] [-o DIR (keep the files)] [WEB.json [JOB.json]]
// Without a web: a 116 x 116 lattice (13456 vertices, 463 members) on a smooth height field,
// every polyline exactly planar in a vertical plane.
#include <unistd.h>

#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "io/cad/export.h"
#include "io/output_dir.h"
#include "io/pipeline/export.h"
#include "io/web_io.h"

namespace {

using namespace hexweb;
namespace fs = std::filesystem;

lattice::Web syntheticWeb(int n) {
  lattice::Web w;
  w.lattice = lattice::Lattice::parallelogram(n, n);
  const double edge = 0.1, s3 = std::sqrt(3.0) / 2;
  w.V.resize(w.lattice.numVertices(), 3);
  for (int v = 0; v < w.lattice.numVertices(); ++v) {
    const auto ij = w.lattice.ij(v);
    const double x = edge * (ij.i + 0.5 * ij.j), y = edge * s3 * ij.j;
    w.V.row(v) << x, y, 0.6 * std::sin(0.35 * x) * std::cos(0.25 * y) + 0.01 * x * y;
  }
  w.resetInfo();
  const double dir[3][2] = {{0.5, s3}, {1.0, 0.0}, {0.5, -s3}};
  for (int r = 1; r <= 3; ++r)
    for (size_t k = 0; k < w.lattice.polylines(r).size(); ++k) {
      auto& info = w.info[r - 1][k];
      info.properties = {"planar"};
      lattice::Plane p;
      p.n = Eigen::Vector3d(-dir[r - 1][1], dir[r - 1][0], 0).normalized();
      p.d = p.n.dot(w.V.row(w.lattice.polylines(r)[k].vertices.front()).transpose());
      info.plane = p;
    }
  return w;
}

// CPU seconds of the process (all threads): less sensitive to a shared machine than wall time.
double cpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  int runs = 3;
  std::string keep;
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--runs") == 0 && a + 1 < argc)
      runs = std::max(1, std::atoi(argv[++a]));
    else if (std::strcmp(argv[a], "-o") == 0 && a + 1 < argc)
      keep = argv[++a];
    else
      files.push_back(argv[a]);
  }
  try {
    const lattice::Web web = files.empty() ? syntheticWeb(116) : io::readWeb(files[0]);
    io::cad::ExportOptions opt;
    if (files.size() > 1) {
      opt = pipeline::exportOptionsOfJob(files[1]);
    } else {
      opt.step = opt.iges = opt.layout = opt.cutlist = true;
      opt.profiles = io::cad::ProfileOptions{0.05, 0.01};
      opt.sheet = io::cad::SheetOptions{13.0, 2.5, 0.01};
    }
    const fs::path dir = !keep.empty() ? fs::path(keep)
                                       : fs::temp_directory_path() /
                                             ("hexweb-bench-export-" + std::to_string(::getpid()));
    std::vector<double> total, cpu;
    double tBuild = 0, tStep = 0, tIges = 0, tLayout = 0, tCommit = 0;
    io::cad::CadExport cad;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpuSeconds();
      io::OutputDir out(dir);
      auto t = std::chrono::steady_clock::now();
      cad = io::cad::buildExport(web, opt);
      tBuild = seconds(t);
      t = std::chrono::steady_clock::now();
      io::cad::writeWebStep(cad, out.stagePath("web.step"));
      tStep = seconds(t);
      t = std::chrono::steady_clock::now();
      io::cad::writeWebIges(cad, out.stagePath("web.igs"));
      tIges = seconds(t);
      t = std::chrono::steady_clock::now();
      io::cad::writeLayoutStep(cad, out.stagePath("layout.step"));
      out.add("layout.svg", io::cad::layoutSvg(cad.layoutItems, cad.layout, cad.units));
      out.add("cutlist.csv", io::cad::cutlistCsv(cad));
      tLayout = seconds(t);
      t = std::chrono::steady_clock::now();
      out.commit();
      tCommit = seconds(t);
      total.push_back(seconds(t0));
      cpu.push_back(cpuSeconds() - c0);
    }
    std::sort(total.begin(), total.end());
    std::sort(cpu.begin(), cpu.end());
    std::printf("export of %d vertices: %zu members, %zu ribs, %zu strips, %zu nodes, %d sheets\n",
                web.lattice.numVertices(), cad.set.members.size(), cad.ribs.size(),
                cad.strips.size(), cad.set.nodes.size(), cad.layout.sheets);
    std::printf(
        "last run: build %.2f s, web.step %.2f s, web.igs %.2f s, layout+cutlist %.2f s, "
        "commit %.2f s\n",
        tBuild, tStep, tIges, tLayout, tCommit);
    std::printf("median of %d runs: %.2f s wall, %.2f s CPU (target <= 10 s)\n", runs,
                total[total.size() / 2], cpu[cpu.size() / 2]);
    std::error_code ec;
    if (keep.empty()) fs::remove_all(dir, ec);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexweb-bench-export: %s\n", e.what());
    return 1;
  }
  return 0;
}
