#include "kernel/analysis/dof.h"

#include <set>

#include "kernel/reference/rigid_fit.h"

namespace hexweb::analysis {

long DofCount::conditions() const {
  long c = 0;
  for (const Line& l : lines) c += l.conditions;
  return c;
}

DofCount countDof(const lattice::Lattice& L, const std::vector<PropertyRequest>& props) {
  DofCount d;
  d.variables = 3L * L.numVertices();
  for (const PropertyRequest& p : props) {
    DofCount::Line line;
    const bool local = p.property == "planar" && p.form == "local";
    line.what = p.property + (local ? " (local)" : "") + " L" + std::to_string(p.family) +
                (p.every > 1 ? " (every " + std::to_string(p.every) + ", offset " +
                                   std::to_string(p.offset) + ")"
                             : "");
    std::set<int> interiorCounted;
    bool masterSeen = false;
    for (const lattice::Polyline& pl : L.polylines(p.family)) {
      if (!lattice::selectsIndex(pl.index, p.every, p.offset)) continue;
      const long n = static_cast<long>(pl.vertices.size());
      long c = 0;
      if (p.property == "planar") {
        c = n > 3 ? n - 3 : 0;
      } else if (p.property == "vertical") {
        c = n > 2 ? n - 2 : 0;
      } else if (p.property == "horizontal") {
        c = n - 1;
      } else if (p.property == "circular") {
        c = n > 3 ? 2 * (n - 3) : 0;
      } else if (p.property == "congruent") {
        // Polylines the congruence term optimizes (reference::congruentEligible).
        if (!reference::congruentEligible(pl.vertices.size())) continue;
        c = 2 * n - 6;
        if (p.eachOther && !masterSeen) {
          masterSeen = true;  // the master: C is its own shape
          c = 0;
        }
      } else if (p.property == "geodesic") {
        // One condition per interior vertex of the polyline (eq. 10 needs the full 6-ring).
        for (int v : pl.vertices)
          if (L.isInterior(v) && interiorCounted.insert(v).second) ++c;
      }
      if (c > 0) ++line.polylines;
      line.conditions += c;
    }
    d.lines.push_back(line);
  }
  return d;
}

}  // namespace hexweb::analysis
