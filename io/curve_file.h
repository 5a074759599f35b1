// Master curves of the congruent property (paper Sec. 3.3, the remark after Example 7; job key
// properties[].curve, io/README.md): a JSON file holding either a polyline
//   {"points": [[x, y, z], ...], "closed"?: false, "name"?: "...", "note"?: "..."}
// (at least 2 distinct points, 3 when closed), or one curve in the "hexweb-planar/1" curve form
//   {"degree", "poles", "knots", "multiplicities"} or Bézier {"poles"}
// (sampled at 2000 parameter steps into a dense polyline; closed when its ends meet).
// Every problem throws io::InputError "FILE: json.path: expected ..., got ...".
#pragma once

#include <filesystem>

#include "kernel/reference/surface.h"

namespace hexweb::io {

reference::BoundaryCurve readMasterCurve(const std::filesystem::path& file);
reference::BoundaryCurve parseMasterCurve(const std::string& text,
                                          const std::filesystem::path& file);

}  // namespace hexweb::io
