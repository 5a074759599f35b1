// hexweb-bench-repetition: repetition classes (issue 13, part 2) of the members and ribs of a
// 13k-vertex export; prints the median classification time over several runs (target < 1 s).
//   hexweb-bench-repetition [--runs N] [--tolerance T] [--mirror] [WEB.json [JOB.json]]
// Without a web, two synthetic 13456-vertex webs: the export benchmark's height field
// (116 x 116, every polyline planar: 463 members, 463 ribs, few repeats) and a surface of
// revolution (116 around x 116 rows: parallels, meridians and spirals, 348 members, 232 ribs,
// the meridians and spirals each one class). The export itself (members, ribs) is built once
// and not timed; a run is classifyRepetition: sampling the parts, pre-filter, rigid fits.
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "io/cad/export.h"
#include "io/pipeline/export.h"
#include "io/web_io.h"

namespace {

using namespace hexweb;
constexpr double kPi = 3.14159265358979323846;

// As hexweb-bench-export: a smooth height field, every polyline in a vertical plane.
lattice::Web heightField(int n) {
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

// A surface of revolution about z: parallels (exact circles), meridians (planar), spirals.
lattice::Web revolution(int around, int rows) {
  lattice::Web w;
  w.lattice = lattice::Lattice::cylinder(around, rows);
  w.V.resize(w.lattice.numVertices(), 3);
  const auto radius = [&](int i) {
    const double s = static_cast<double>(i) / rows;
    return 6.0 + 3.0 * s - 2.0 * s * s;
  };
  const double dz = 0.15;
  for (int v = 0; v < w.lattice.numVertices(); ++v) {
    const auto ij = w.lattice.ij(v);
    const double t = 2 * kPi * ij.j / around;
    w.V.row(v) << radius(ij.i) * std::cos(t), radius(ij.i) * std::sin(t), dz * ij.i;
  }
  w.resetInfo();
  for (size_t k = 0; k < w.lattice.polylines(1).size(); ++k) {
    const auto& pl = w.lattice.polylines(1)[k];
    const double z = w.V(pl.vertices.front(), 2);
    w.info[0][k].properties = {"circular"};
    w.info[0][k].circle = lattice::Circle{Eigen::Vector3d(0, 0, z), Eigen::Vector3d::UnitZ(),
                                          radius(w.lattice.ij(pl.vertices.front()).i)};
    w.info[0][k].plane = lattice::Plane{Eigen::Vector3d::UnitZ(), z};
  }
  for (size_t k = 0; k < w.lattice.polylines(2).size(); ++k) {
    const auto& pl = w.lattice.polylines(2)[k];
    const double t = 2 * kPi * w.lattice.ij(pl.vertices.front()).j / around;
    w.info[1][k].properties = {"planar"};
    w.info[1][k].plane = lattice::Plane{Eigen::Vector3d(-std::sin(t), std::cos(t), 0), 0.0};
  }
  return w;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void bench(const char* what, const lattice::Web& web, io::cad::ExportOptions opt, int runs,
           const io::cad::RepetitionOptions& rep) {
  opt.repetition.reset();  // build the export without classes, then time them alone
  const auto tb = std::chrono::steady_clock::now();
  const io::cad::CadExport cad = io::cad::buildExport(web, opt);
  const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - tb).count();
  std::vector<double> times;
  io::cad::Repetition r;
  for (int k = 0; k < runs; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    r = io::cad::classifyRepetition(cad, rep);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::printf(
      "%s: %d vertices, %zu members -> %zu classes, %zu ribs -> %zu classes (tolerance %g %s%s); "
      "%lld + %lld rigid fits after the pre-filter; export built in %.2f s (not timed)\n",
      what, web.lattice.numVertices(), cad.set.members.size(), r.members.classes.size(),
      cad.ribs.size(), r.ribs.classes.size(), r.tolerance, r.units.c_str(),
      r.mirror ? ", mirror" : "", r.members.fits, r.ribs.fits, build);
  std::printf("  classification: median of %d runs %.3f s (min %.3f, max %.3f; target < 1 s)\n",
              runs, median(times), *std::min_element(times.begin(), times.end()),
              *std::max_element(times.begin(), times.end()));
}

}  // namespace

int main(int argc, char** argv) {
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  int runs = 7;
  io::cad::RepetitionOptions rep;
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--runs") == 0 && a + 1 < argc)
      runs = std::max(1, std::atoi(argv[++a]));
    else if (std::strcmp(argv[a], "--tolerance") == 0 && a + 1 < argc)
      rep.tolerance = std::atof(argv[++a]);
    else if (std::strcmp(argv[a], "--mirror") == 0)
      rep.mirror = true;
    else
      files.push_back(argv[a]);
  }
  try {
    io::cad::ExportOptions opt;
    opt.cutlist = true;
    opt.profiles = io::cad::ProfileOptions{0.05, 0.01};
    if (!files.empty()) {
      if (files.size() > 1) {
        opt = pipeline::exportOptionsOfJob(files[1]);
        if (opt.repetition) rep = *opt.repetition;
      }
      bench(files[0].c_str(), io::readWeb(files[0]), opt, runs, rep);
    } else {
      bench("height field 116 x 116", heightField(116), opt, runs, rep);
      bench("revolution 116 around x 116 rows", revolution(116, 116), opt, runs, rep);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexweb-bench-repetition: %s\n", e.what());
    return 1;
  }
  return 0;
}
