// Fabrication export of a web (issue 5; paper Figs. 1, 2, 8, 9c, 14): exact member curves,
// rib profiles, strips, nodes, tri-hex selection, as web.step, web.igs, layout.step,
// layout.svg and cutlist.csv.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/cad/export_options.h"
#include "io/cad/layout.h"
#include "io/cad/members.h"
#include "io/cad/profiles.h"
#include "io/cad/repetition.h"
#include "io/output_dir.h"
#include "kernel/lattice/web.h"

namespace hexweb::io::cad {

// Everything the files are made of.
struct CadExport {
  std::string units = "m";
  MemberSet set;
  std::vector<Rib> ribs;
  std::vector<Strip> strips;
  std::vector<LayoutItem> layoutItems;  // ribs then strips
  Layout layout;
  double thickness = 0.0;                // rib material thickness (0 without profiles)
  std::optional<Repetition> repetition;  // with options.repetition: classes of members and ribs
};

struct ExportSummary {
  int members = 0;
  int ribs = 0;
  int strips = 0;
  int nodes = 0;
  int sheets = 0;
  double maxStraightnessError = 0.0;  // over the strips
  double seconds = 0.0;
  std::vector<std::string> files;        // names added to the OutputDir
  std::filesystem::path folder;          // the OutputDir's folder (OutputDir::dir())
  std::optional<Repetition> repetition;  // the classes, when the options ask for them
};

// Builds members, nodes, ribs, strips, the layout and (options.repetition) the repetition
// classes. Bad options (a depth beyond the
// curvature, a sheet smaller than a profile, a tri-hex rule keeping nothing) throw
// io::InputError naming options.file and the field.
CadExport buildExport(const lattice::Web& web, const ExportOptions& options);

// Writers (paths: where OCCT should write; use OutputDir::stagePath).
// web.step: AP214, assembly "web" with one assembly per family "L1".."L3" holding the members
// "L1(12)", ribs "rib L1(12)" and strips "strip L1(12)", colours per family; model units
// declared. (Nodes go to nodes.csv: thousands of STEP points would dominate the file.)
void writeWebStep(const CadExport& cad, const std::filesystem::path& path);
// web.igs: the same shapes, names and colours (solids as IGES B-rep solids, MSBO).
void writeWebIges(const CadExport& cad, const std::filesystem::path& path);
// layout.step: an assembly "sheet N" per sheet with its outline and the placed profiles
// (ribs as plates of the material thickness lying on z = 0, strips as faces).
void writeLayoutStep(const CadExport& cad, const std::filesystem::path& path);
// cutlist.csv: one row per member: member, family, index, part, property, kind, closed,
// length, developed_length, plane n and d (n·x = d), circle centre/axis/radius,
// plane_deviation, max_kappa_g, rib_area, strip_straightness, [class, class_deviation,
// rib_class, rib_class_deviation: with repetition classes], nodes ("id@station;...").
std::string cutlistCsv(const CadExport& cad);
// nodes.csv: node, vertex, x, y, z, members ("L1(3)@station;...").
std::string nodesCsv(const CadExport& cad);

// Builds and stages the files `options` asks for into `out` (no commit); with
// options.repetition also classes.csv.
ExportSummary addExportFiles(const lattice::Web& web, const ExportOptions& options, OutputDir& out);

}  // namespace hexweb::io::cad
