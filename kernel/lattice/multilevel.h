// Coarse lattices and prolongation for nested iteration (solve on a coarse web, carry the result
// to the fine one, polish there). The coarse lattice keeps the fine points with even i and j as
// (i/2, j/2): its polyline of index c is the fine polyline of index 2c of the same family, so
// "every k-th polyline" selections carry over.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "kernel/lattice/lattice.h"

namespace hexweb::lattice {

// The coarse lattice of L (only vertices of coarse triangles), or nothing when it would have no
// interior vertex, or L is a cylinder with an odd period (or a period below 6).
std::optional<Lattice> coarsen(const Lattice& L);

// Restriction: the positions of the fine vertices (2i, 2j) at the coarse vertices (i, j).
Eigen::MatrixX3d restrictPositions(const Lattice& fine, const Eigen::MatrixX3d& fineV,
                                   const Lattice& coarse);

// Prolongation: fine vertices on coarse vertices take their positions, those halfway along a
// coarse edge the butterfly rule's point (Dyn, Levin, Gregory 1990: 1/2 of the edge's ends,
// 1/8 of the two vertices opposite, -1/16 of the four beyond; cubic maps of (i, j) are
// reproduced, so the new polylines do not bend across coarse edges). Stencil points past the
// coarse border are extrapolated quadratically along lattice lines (quadratic maps are then
// reproduced up to the border); where that fails, the edge's midpoint. The rest (fine vertices
// past the coarse lattice) are extrapolated linearly along lattice lines from filled neighbours.
Eigen::MatrixX3d prolongPositions(const Lattice& coarse, const Eigen::MatrixX3d& coarseV,
                                  const Lattice& fine);

}  // namespace hexweb::lattice
