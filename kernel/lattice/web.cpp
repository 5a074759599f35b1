#include "kernel/lattice/web.h"

namespace hexweb::lattice {

void Web::resetInfo() {
  for (int r = 0; r < 3; ++r) info[r].assign(lattice.polylines(r + 1).size(), PolylineInfo{});
}

Eigen::MatrixX3i triangleMatrix(const Lattice& L) {
  const auto& T = L.triangles();
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(T.size()), 3);
  for (size_t f = 0; f < T.size(); ++f)
    F.row(static_cast<Eigen::Index>(f)) << T[f][0], T[f][1], T[f][2];
  return F;
}

}  // namespace hexweb::lattice
