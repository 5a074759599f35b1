// Options of the fabrication export (the job's "export" block, io/README.md): which files,
// rib profiles, geodesic strips, the tri-hex selection (paper Fig. 8) and the layout sheets.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace hexweb::io::cad {

// Planar cut profiles (ribs) of planar and circular members.
struct ProfileOptions {
  double depth = 0.05;      // rib depth from the member toward the inside of the surface (units)
  double thickness = 0.01;  // material thickness, centred on the member's plane (units)
};

// Strips of geodesic members: the ribbon tangent to the surface, centred on the member.
struct StripOptions {
  double height = 0.05;  // width of the strip across the member (units)
};

// Sheets of the flat layout; 0 means "fit the largest profile".
struct SheetOptions {
  double width = 0.0;
  double height = 0.0;
  double margin = 0.01;  // gap between profiles and to the sheet edge (units)
};

// Which polylines become members. The rule keeps polyline index i of family r when
// (i - offsets[r]) mod every == 0; the default (every 2, offsets 0, 0, 1) has no three kept
// lines through one vertex, so the kept members bound triangles and hexagons (Fig. 8).
// `keep`, when given, lists the kept indices per family instead (an absent family keeps none).
struct TriHexOptions {
  int every = 2;
  std::array<int, 3> offsets = {0, 0, 1};
  std::optional<std::array<std::vector<int>, 3>> keep;
  // Whether polyline (family 1..3, index) is kept.
  bool keeps(int family, int index) const;
};

// Repetition classes of the members and ribs (io/cad/repetition.h): cutlist.csv class columns,
// classes.csv, report.md / report.html of a run.
struct RepetitionOptions {
  // Largest point distance after the best rigid fit, absolute in the web's units; absent:
  // 2 mm in the web's units (0.002 for "m", 2 for "mm").
  std::optional<double> tolerance;
  bool mirror = false;  // a member and its mirror image are one class
};

struct ExportOptions {
  bool step = false;     // web.step
  bool iges = false;     // web.igs
  bool layout = false;   // layout.step + layout.svg (needs profiles or strips to lay out)
  bool cutlist = false;  // cutlist.csv
  std::optional<ProfileOptions> profiles;  // absent: no ribs
  std::optional<StripOptions> strips;      // absent: no strips
  std::optional<TriHexOptions> trihex;     // absent: every polyline is a member
  SheetOptions sheet;
  std::optional<RepetitionOptions> repetition;  // absent: no repetition classes
  // Where the options came from ("job.json"), for messages about them at export time.
  std::string file = "export options";

  // Every file on, with the documented default profiles and strips (`hexweb export` without a
  // job or without an export block); repetition stays off (only an export block turns it on).
  static ExportOptions all();
};

// Metres per unit of a web's `units` (io::knownUnits: "m", "cm", "mm", "in", "ft"). Throws
// std::invalid_argument naming the unit for any other: an unknown unit is never taken as metres.
double metresPerUnit(const std::string& units);

// Parses a job's "export" block. Keys: step, iges, layout, cutlist (bools), profiles {depth,
// thickness}, strips {height}, sheet {width, height, margin}, trihex (true / false / {every,
// offsets} / {keep: {"1": [...], "2": [...], "3": [...]}}), repetition (true / false /
// {tolerance, mirror}). Throws io::InputError
// "FILE: export.profiles.depth: expected > 0, got -1" on the first problem.
ExportOptions parseExportOptions(const nlohmann::json& exportBlock,
                                 const std::string& fileForMessages);

}  // namespace hexweb::io::cad
