// Continuous planar web files (ARCHITECTURE.md, File contracts):
//
// "hexweb-planar/1": { "format", "name"?, "units"?, "curves": [C1, C2, C3], "c",
//   "domain"?: { "u": [u0,u1], "v": [v0,v1] }, "h"? }
//   each curve { "degree", "poles": [[x,y,z]...], "knots": [...], "multiplicities": [...] }, or
//   Bézier { "poles": [...] } (degree poles-1 on [0, 1]). Domain default: the curves' ranges;
//   h default: (u1-u0)/20.
//   Extension (Fig. 3): "planes": [F1, F2, F3] instead of "curves", each
//   { "pencil": { "point": [x,y,z], "axis": [x,y,z], "angle0": rad, "step": rad } }, with
//   "domain": { "u", "v", "w" } required.
//
// "hexweb-deform/1": the keys of a hexweb-planar/1 file with curves, plus
//   "targets": [{ "uv": [u,v], "point": [x,y,z] }...] (dragged points, >= 1),
//   "weights"?: { "mode": "parametric"|"euclidean", "alpha", "beta" },
//   "auxiliary"?: [nu, nv], "fairing"?: { "samples": [n,n], "order": 2|3, "weight" },
//   "epsilon"?: Cor. 4 margin (0 = automatic),
//   "solver"?: { "max_evaluations", "time_limit_s", "relative_tolerance" }.
//   Defaults are those of deform::Options.
//
// Every problem throws io::InputError "FILE: json.path: expected ..., got ...".
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "kernel/deform/deformation.h"
#include "kernel/planar/planar_web_surface.h"
#include "kernel/planar/plane_web.h"

namespace hexweb::io {

struct PlanarFile {
  std::filesystem::path file;
  std::string name;
  std::string units = "m";
  std::optional<planar::PlanarWebSurface> surface;  // "curves"
  planar::PlaneWeb planes;                          // the web's plane families (always set)
  planar::ParameterDomain domain;
  double h = 0.05;
};

struct DeformFile {
  PlanarFile planar;  // with a surface
  std::vector<deform::Target> targets;
  deform::Options options;
};

class JsonNode;
// One curve of the "curves" array ({"degree", "poles", "knots", "multiplicities"}, or Bézier
// {"poles"}); InputError naming the file and field.
planar::NormalPlaneFamily readPlanarCurve(const JsonNode& curve);

PlanarFile readPlanarFile(const std::filesystem::path& file);
PlanarFile parsePlanarFile(const std::string& text, const std::filesystem::path& file);
DeformFile readDeformFile(const std::filesystem::path& file);
DeformFile parseDeformFile(const std::string& text, const std::filesystem::path& file);

// The web's curves, c, domain and h as a "hexweb-planar/1" file (read back by
// parsePlanarFile to the same curves).
std::string planarToJson(const planar::PlanarWebSurface& web, const planar::ParameterDomain& domain,
                         double h, const std::string& name, const std::string& units);

}  // namespace hexweb::io
