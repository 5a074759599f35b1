// Degrees of freedom of a web under imposed properties (paper Sec. 3.1 C_planar, Sec. 3.2
// C_geod, Sec. 3.3 circular, Example 6 horizontal): 3#V variables minus the conditions.
#pragma once

#include <string>
#include <vector>

#include "kernel/lattice/lattice.h"

namespace hexweb::analysis {

struct PropertyRequest {
  int family = 1;
  std::string property;  // planar, horizontal, vertical, geodesic, circular
  int every = 1, offset = 0;
};

struct DofCount {
  long variables = 0;  // 3 #V
  struct Line {
    std::string what;  // "planar L1 (every 1)"
    long conditions = 0;
    int polylines = 0;
  };
  std::vector<Line> lines;
  long conditions() const;
  long remaining() const { return variables - conditions(); }
};

// Conditions per property: planar n-3 per polyline with n > 3 (C_planar), vertical n-2,
// horizontal n-1, circular 2(n-3) per polyline with n > 3, geodesic one per interior vertex
// of the family (C_geod). With all three families geodesic, the count uses C_geod per family.
DofCount countDof(const lattice::Lattice& L, const std::vector<PropertyRequest>& props);

}  // namespace hexweb::analysis
