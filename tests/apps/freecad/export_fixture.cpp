// Writes two test webs and exports them with `runExportCommand` (the `hexweb export` code) for
// the FreeCAD check: DIR/height/{web.step,web.igs,layout.step,...} and DIR/cylinder/..., plus
// DIR/expected.json with the solid counts (from the lattices, see below) and the rib thickness in
// millimetres. Exits 1 when the export's own counts differ from the lattice's.
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/hexweb/export_command.h"
#include "io/cad/export.h"
#include "io/job.h"
#include "io/web_io.h"
#include "tests/io/cad/test_webs.h"

int main(int argc, char** argv) {
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  if (argc != 2) {
    std::cerr << "usage: export_fixture DIR\n";
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path dir = argv[1];
  fs::create_directories(dir);
  const double depth = 0.05, thickness = 0.01;
  std::ofstream(dir / "job.json")
      << R"({"format": "hexweb-job/1", "export": {"step": true, "iges": true, "layout": true,
            "cutlist": true, "profiles": {"depth": 0.05, "thickness": 0.01},
            "strips": {"height": 0.04}, "sheet": {"width": 2.5, "height": 1.25, "margin": 0.01}}})";
  // The expected counts follow from the lattices (tests/io/cad/test_webs.h), not from the export
  // code: one rib per planar or circular polyline (a plane), one strip per geodesic one, one
  // member per polyline.
  //  - heightFieldWeb(n, ·, true): the parallelogram n x n; L1 (i const) n polylines of n
  //    vertices, planar; L2 n polylines, geodesic; L3 (i+j const) the 2n-3 indices 1..2n-3 with
  //    2 or more vertices, planar: 3n-3 ribs, n strips, 4n-3 members.
  //  - cylinderWeb(around, rows): L1 `rows` closed circles (circle and plane), L2 and L3 `around`
  //    helices each, geodesic: `rows` ribs, 2·around strips, rows + 2·around members.
  const int n = 10, around = 24, rows = 5;
  struct Counts {
    size_t solids, strips, members;
  };
  const Counts heightCounts{3 * n - 3, n, 4 * n - 3},
      cylinderCounts{rows, 2 * around, rows + 2 * around};
  nlohmann::json expected;
  bool ok = true;
  const auto one = [&](const std::string& name, const hexweb::lattice::Web& web,
                       const Counts& want) {
    std::ofstream(dir / (name + ".json")) << hexweb::io::webToJson(web);
    hexweb::app::runExportCommand(dir / (name + ".json"), dir / "job.json", dir / name, true);
    // What the export made must be what the lattice says; no ribs at all is always wrong here.
    const auto opts = hexweb::pipeline::exportOptionsOfJob(dir / "job.json");
    const auto cad = hexweb::io::cad::buildExport(web, opts);
    if (want.solids == 0 || cad.ribs.size() != want.solids || cad.strips.size() != want.strips ||
        cad.set.members.size() != want.members) {
      std::cerr << "export_fixture: " << name << ": the export made " << cad.ribs.size()
                << " ribs, " << cad.strips.size() << " strips, " << cad.set.members.size()
                << " members; the lattice gives " << want.solids << ", " << want.strips << ", "
                << want.members << "\n";
      ok = false;
    }
    expected[name] = {{"solids", want.solids}, {"strips", want.strips}, {"members", want.members}};
  };
  try {
    one("height", hexweb::io::cad::testing::heightFieldWeb(n, 0.1, true), heightCounts);
    one("cylinder", hexweb::io::cad::testing::cylinderWeb(around, rows, 0.5), cylinderCounts);
  } catch (const std::exception& e) {
    std::cerr << "export_fixture: " << e.what() << "\n";
    return 1;
  }
  if (!ok) return 1;
  // `hexweb export` refuses bad input before writing anything.
  const auto refuses = [&](const fs::path& job, const fs::path& out, const char* what) {
    try {
      hexweb::app::runExportCommand(dir / "height.json", job, out, true);
    } catch (const hexweb::io::InputError& e) {
      if (std::string(e.what()).find(what) != std::string::npos && !fs::exists(out)) return true;
      std::cerr << "export_fixture: unexpected message or files: " << e.what() << "\n";
      return false;
    }
    std::cerr << "export_fixture: " << out << " was accepted\n";
    return false;
  };
  std::ofstream(dir / "bad_job.json")
      << R"({"format": "hexweb-job/1", "export": {"step": true, "profiles": {"depth": -1}}})";
  std::ofstream(dir / "a-file") << "x";
  if (!refuses(dir / "bad_job.json", dir / "bad",
               "bad_job.json: export.profiles.depth: expected > 0, got -1") ||
      !refuses(dir / "job.json", dir / "a-file" / "out", "a-file"))
    return 1;
  expected["thickness_mm"] = thickness * 1000;  // FreeCAD works in millimetres
  expected["depth_mm"] = depth * 1000;
  std::ofstream(dir / "expected.json") << expected.dump(2);
  return 0;
}
