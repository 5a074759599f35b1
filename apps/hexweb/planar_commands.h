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
// `hexweb deform FILE --drag [-o DIR]` (io/README.md, "hexweb deform --drag"): the interactive
// loop. Reads one JSON line per drag from stdin ({"points": [[x, y, z], ...]}, one point per
// target of FILE), solves it warm-started from the previous drag's web and answers with one JSON
// line on stdout (the curves and the quality figures, or {"line", "error"} for a bad line, which
// is also printed on stderr unless quiet). With DIR the last accepted drag's web is written at
// the end of input. Exit 0, 2 when a line was bad or FILE is, 3 when a solve failed.
int runDeformDragCommand(const std::filesystem::path& file, const std::filesystem::path& outDir,
                         bool quiet);

}  // namespace hexweb::app
