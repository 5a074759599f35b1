// `hexweb planar FILE -o DIR` and `hexweb deform FILE -o DIR` (ARCHITECTURE.md, Command line).
// planar writes web.json, web.obj, curves.json (hexweb-planar/1; only for curve webs),
// constraints.json (Prop. 3 / Cor. 4 report) and quality.json (planarity per family, Fig. 4
// triviality, the object of io::trivialityJson) and report.html; deform writes the same for the
// deformed web plus summary.json (solver summary, the distance of every dragged point to its
// target, the triviality object). Exit 0 ok, 2 bad input (message on stderr, nothing
// written), 3 a solve that cannot satisfy the input (files written, "success": false), 1
// internal failure.
#pragma once

#include <filesystem>

namespace hexweb::app {

int runPlanarCommand(const std::filesystem::path& file, const std::filesystem::path& outDir,
                     bool quiet, bool json);
int runDeformCommand(const std::filesystem::path& file, const std::filesystem::path& outDir,
                     bool quiet, bool json);

}  // namespace hexweb::app
