#include "kernel/lattice/web.h"

namespace hexweb::lattice {

void Web::resetInfo() {
  for (int r = 0; r < 3; ++r) info[r].assign(lattice.polylines(r + 1).size(), PolylineInfo{});
}

}  // namespace hexweb::lattice
