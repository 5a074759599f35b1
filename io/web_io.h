// Web files: "hexweb-web/1" JSON (ARCHITECTURE.md, Output of hexweb run) and OBJ.
//
// web.json: { "format": "hexweb-web/1", "units": "m",
//             "period": P,                      (cylinder lattices only: j is periodic)
//             "vertices": [[x,y,z]...], "ij": [[i,j]...], "triangles": [[a,b,c]...],
//             "polylines": [{ "family": 1|2|3, "index", "part", "vertices": [ids], "closed",
//                             "properties": [...],
//                             "plane": {"n": [x,y,z], "d"} | "circle": {"center", "axis",
//                             "radius"} }] }
// Doubles are written with round-trip precision, so reading what was written gives the same
// positions bit for bit.
#pragma once

#include <filesystem>
#include <string>

#include "kernel/lattice/web.h"

namespace hexweb::io {

// Serializes a web. Throws std::invalid_argument when a position or fitted plane/circle is
// not finite (NaN would otherwise be written as null and lost).
std::string webToJson(const lattice::Web& web);

// Parses and validates a web.json: format, array shapes, vertex ids in range, finite numbers,
// property names. The lattice is rebuilt from `ij` (lattice::Lattice::fromPoints, or
// Lattice::cylinder when "period" is present; without `ij` the coordinates are recovered from
// the L1/L2 polylines) and the file's triangles and polylines must agree with it. The result
// is in the rebuilt lattice's vertex order. Throws io::InputError naming the file and the JSON
// path.
lattice::Web webFromJson(const std::string& text, const std::filesystem::path& fileForMessages);

// Reads `path` and calls webFromJson.
lattice::Web readWeb(const std::filesystem::path& path);

// Wavefront OBJ: vertices, the triangles (group "web"), then every polyline as an `l` element
// in its own group "L<family>(<index>)" (".<part>" appended for pieces after the first; a
// closed polyline repeats its first vertex).
std::string webToObj(const lattice::Web& web);

}  // namespace hexweb::io
