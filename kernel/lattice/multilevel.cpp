#include "kernel/lattice/multilevel.h"

#include <algorithm>
#include <vector>

namespace hexweb::lattice {

namespace {

bool even(int a) { return a % 2 == 0; }

}  // namespace

std::optional<Lattice> coarsen(const Lattice& L) {
  Lattice coarse;
  if (L.periodic()) {
    const int p = L.period();
    if (p % 2 != 0 || p < 6) return std::nullopt;
    int rows = 0;
    for (const IJ& q : L.ijs()) rows = std::max(rows, q.i + 1);
    coarse = Lattice::cylinder(p / 2, (rows + 1) / 2);
  } else {
    std::vector<IJ> pts;
    for (const IJ& q : L.ijs())
      if (even(q.i) && even(q.j)) pts.push_back({q.i / 2, q.j / 2});
    const Lattice all = Lattice::fromPoints(pts);
    std::vector<char> used(all.numVertices(), 0);
    for (const auto& t : all.triangles())
      for (int v : t) used[v] = 1;
    pts.clear();
    for (int v = 0; v < all.numVertices(); ++v)
      if (used[v]) pts.push_back(all.ij(v));
    coarse = Lattice::fromPoints(pts);
  }
  if (coarse.numInterior() == 0) return std::nullopt;
  return coarse;
}

Eigen::MatrixX3d restrictPositions(const Lattice& fine, const Eigen::MatrixX3d& fineV,
                                   const Lattice& coarse) {
  Eigen::MatrixX3d V(coarse.numVertices(), 3);
  for (int v = 0; v < coarse.numVertices(); ++v) {
    const IJ q = coarse.ij(v);
    const int f = fine.vertex(2 * q.i, 2 * q.j);
    if (f >= 0)
      V.row(v) = fineV.row(f);
    else
      V.row(v).setZero();
  }
  return V;
}

Eigen::MatrixX3d prolongPositions(const Lattice& coarse, const Eigen::MatrixX3d& coarseV,
                                  const Lattice& fine) {
  const int n = fine.numVertices();
  Eigen::MatrixX3d V = Eigen::MatrixX3d::Zero(n, 3);
  std::vector<char> known(n, 0);
  auto coarseAt = [&](int i, int j) {
    return even(i) && even(j) ? coarse.vertex(i / 2, j / 2) : -1;
  };
  // The coarse web at a coarse lattice point, or, for a point off the coarse lattice (up to two
  // steps out), its quadratic extrapolation along the lattice lines that reach three coarse
  // vertices within four steps, averaged over them.
  auto coarsePoint = [&](IJ p, Eigen::RowVector3d& x) {
    if (const int c = coarse.vertex(p.i, p.j); c >= 0) {
      x = coarseV.row(c);
      return true;
    }
    Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
    int count = 0;
    for (const IJ& e : kRingSteps) {
      auto at = [&](int s) { return coarse.vertex(p.i + s * e.i, p.j + s * e.j); };
      for (int s = 1; s <= 2; ++s) {
        const int a = at(s), b = at(s + 1), c = at(s + 2);
        if (a < 0 || b < 0 || c < 0) continue;
        // Lagrange weights at 0 of the nodes s, s+1, s+2.
        const double wa = s == 1 ? 3.0 : 6.0, wb = s == 1 ? -3.0 : -8.0, wc = s == 1 ? 1.0 : 3.0;
        sum += wa * coarseV.row(a) + wb * coarseV.row(b) + wc * coarseV.row(c);
        ++count;
        break;
      }
    }
    if (count == 0) return false;
    x = sum / count;
    return true;
  };
  for (int v = 0; v < n; ++v) {
    const IJ q = fine.ij(v);
    if (const int c = coarseAt(q.i, q.j); c >= 0) {
      V.row(v) = coarseV.row(c);
      known[v] = 1;
      continue;
    }
    for (int r = 0; r < 3; ++r) {
      const IJ d = kRingSteps[r];
      const int a = coarseAt(q.i + d.i, q.j + d.j), b = coarseAt(q.i - d.i, q.j - d.j);
      if (a < 0 || b < 0) continue;
      // The edge's ends in coarse coordinates (on a cylinder Lattice::vertex wraps j).
      const IJ pa{(q.i + d.i) / 2, (q.j + d.j) / 2}, pb{(q.i - d.i) / 2, (q.j - d.j) / 2};
      // The butterfly rule (Dyn, Levin, Gregory 1990): the edge's end points 1/2, the two
      // vertices opposite it 1/8, the four beyond the triangles' other edges -1/16. It
      // reproduces cubic maps of (i, j), so a polyline of new vertices continues smoothly across
      // the coarse edges instead of bending where two flat coarse triangles meet. Off the
      // coarse lattice the stencil takes extrapolated points; without them the midpoint.
      const Eigen::RowVector3d mid = 0.5 * (coarseV.row(a) + coarseV.row(b));
      Eigen::RowVector3d x = mid;
      bool complete = true;
      for (const IJ& e : kRingSteps) {
        // c = a + e is opposite the edge when c - b = d + e is a lattice step too (a - b = d).
        const IJ cb{d.i + e.i, d.j + e.j};
        if (std::find(kRingSteps.begin(), kRingSteps.end(), cb) == kRingSteps.end()) continue;
        const IJ pc{pa.i + e.i, pa.j + e.j};
        const IJ w1{pa.i + pc.i - pb.i, pa.j + pc.j - pb.j};  // beyond edge ac
        const IJ w2{pb.i + pc.i - pa.i, pb.j + pc.j - pa.j};  // beyond edge bc
        Eigen::RowVector3d xc, x1, x2;
        if (!coarsePoint(pc, xc) || !coarsePoint(w1, x1) || !coarsePoint(w2, x2)) {
          complete = false;
          break;
        }
        x += 0.125 * xc - 0.0625 * (x1 + x2);
      }
      V.row(v) = complete ? x : mid;
      known[v] = 1;
      break;
    }
  }
  // Extrapolate outwards: each pass fills the vertices with a filled neighbour and a filled
  // second neighbour on the same lattice line (2a − b, averaged over the lines that have them).
  // Only when no vertex can be filled so, the ones next to filled vertices take their average.
  for (bool changed = true; changed;) {
    changed = false;
    for (const bool average : {false, true}) {
      std::vector<int> filled;
      std::vector<Eigen::RowVector3d> value;
      for (int v = 0; v < n; ++v) {
        if (known[v]) continue;
        const IJ q = fine.ij(v);
        Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
        int count = 0;
        for (const IJ& d : kRingSteps) {
          const int a = fine.vertex(q.i + d.i, q.j + d.j);
          if (a < 0 || !known[a]) continue;
          if (average) {
            sum += V.row(a);
            ++count;
            continue;
          }
          const int b = fine.vertex(q.i + 2 * d.i, q.j + 2 * d.j);
          if (b >= 0 && known[b]) {
            sum += 2.0 * V.row(a) - V.row(b);
            ++count;
          }
        }
        if (count > 0) {
          filled.push_back(v);
          value.push_back(sum / count);
        }
      }
      for (size_t k = 0; k < filled.size(); ++k) {
        V.row(filled[k]) = value[k];
        known[filled[k]] = 1;
      }
      if (!filled.empty()) {
        changed = true;
        break;  // after an extrapolating pass, try extrapolating again first
      }
    }
  }
  return V;
}

}  // namespace hexweb::lattice
