// Writes two test webs and exports them with `runExportCommand` (the `hexweb export` code) for
// the FreeCAD check: DIR/height/{web.step,web.igs,layout.step,...} and DIR/cylinder/..., plus
// DIR/expected.json with the solid counts and the rib thickness in millimetres.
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
