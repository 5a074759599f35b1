// Degrees of freedom of a web under imposed properties (paper Sec. 3.1 C_planar, Sec. 3.2
// C_geod, Sec. 3.3 circular, Example 6 horizontal): 3#V variables minus the conditions.
#pragma once

#include <string>
#include <vector>

#include "kernel/lattice/lattice.h"

namespace hexweb::analysis {

struct PropertyRequest {
  int family = 1;
  std::string property;  // planar, horizontal, vertical, geodesic, circular, congruent
  int every = 1, offset = 0;
  std::string form = "plane";  // planar: "plane" (f_planar) or "local" (f̃_planar)
  bool eachOther = false;      // congruent: to each other (the first polyline is the master)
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

// Conditions per property: planar n-3 per polyline with n > 3 (C_planar; the local form f̃_planar
// too: its n-3 quadruples of an open polyline, and a closed polyline's n quadruples are n-3
// independent conditions), vertical n-2, horizontal n-1, circular 2(n-3) per polyline with
// n > 3, geodesic one per interior vertex of the family (C_geod), congruent 2n - 6 per polyline
// with n > 3 (Sec. 3.3: 2n conditions dist(Rv + t, C) = 0 on the 3n + 6 unknowns, the 6 of the
// rigid motion counted against them as C_planar counts a plane's 3; "each-other": the first
// selected polyline is the master and imposes none). With all three families geodesic, the
// count uses C_geod per family.
DofCount countDof(const lattice::Lattice& L, const std::vector<PropertyRequest>& props);

}  // namespace hexweb::analysis
