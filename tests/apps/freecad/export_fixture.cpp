// Writes two test webs and exports them with `runExportCommand` (the `hexweb export` code) for
// the FreeCAD check: DIR/height/{web.step,web.igs,layout.step,...} and DIR/cylinder/..., plus
// DIR/expected.json with the solid counts and the rib thickness in millimetres.
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/hexweb/export_command.h"
#include "io/cad/export.h"
#include "io/web_io.h"
#include "tests/io/cad/test_webs.h"

int main(int argc, char** argv) {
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
  nlohmann::json expected;
  const auto one = [&](const std::string& name, const hexweb::lattice::Web& web) {
    std::ofstream(dir / (name + ".json")) << hexweb::io::webToJson(web);
    hexweb::app::runExportCommand(dir / (name + ".json"), dir / "job.json", dir / name, true);
    const auto opts = hexweb::app::exportOptionsOfJob(dir / "job.json");
    const auto cad = hexweb::io::cad::buildExport(web, opts);
    expected[name] = {{"solids", cad.ribs.size()},
                      {"strips", cad.strips.size()},
                      {"members", cad.set.members.size()}};
  };
  try {
    one("height", hexweb::io::cad::testing::heightFieldWeb(10, 0.1, true));
    one("cylinder", hexweb::io::cad::testing::cylinderWeb(24, 5, 0.5));
  } catch (const std::exception& e) {
    std::cerr << "export_fixture: " << e.what() << "\n";
    return 1;
  }
  expected["thickness_mm"] = thickness * 1000;  // FreeCAD works in millimetres
  expected["depth_mm"] = depth * 1000;
  std::ofstream(dir / "expected.json") << expected.dump(2);
  return 0;
}
