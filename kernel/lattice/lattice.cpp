#include "kernel/lattice/lattice.h"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <map>
#include <stdexcept>

namespace hexweb::lattice {

namespace {

// Direction along a polyline of family r (paper eq. 1): L1 by j, L2 by i, L3 by i with j falling.
constexpr std::array<IJ, 3> kAlong = {IJ{0, 1}, IJ{1, 0}, IJ{1, -1}};

int lineIndex(int family, const IJ& p, int period) {
  int k = family == 1 ? p.i : family == 2 ? p.j : p.i + p.j;
  if (period > 0 && family != 1) k = ((k % period) + period) % period;
  return k;
}

}  // namespace

bool selectsIndex(int index, int every, int offset) {
  if (every <= 0) throw std::invalid_argument("selectsIndex: every must be >= 1");
  return (((index - offset) % every) + every) % every == 0;
}

Lattice Lattice::parallelogram(int n1, int n2) {
  if (n1 < 1 || n2 < 1) throw std::invalid_argument("parallelogram: sizes must be >= 1");
  std::vector<IJ> pts;
  pts.reserve(static_cast<size_t>(n1) * n2);
  for (int i = 0; i < n1; ++i)
    for (int j = 0; j < n2; ++j) pts.push_back({i, j});
  return fromPoints(pts);
}

Lattice Lattice::hexagon(int side) {
  if (side < 1) throw std::invalid_argument("hexagon: side must be >= 1");
  std::vector<IJ> pts;
  const int r = side - 1;
  for (int i = -r; i <= r; ++i)
    for (int j = -r; j <= r; ++j)
      if (std::abs(i + j) <= r) pts.push_back({i, j});
  return fromPoints(pts);
}

Lattice Lattice::triangle(int side) {
  if (side < 1) throw std::invalid_argument("triangle: side must be >= 1");
  std::vector<IJ> pts;
  for (int i = 0; i < side; ++i)
    for (int j = 0; i + j < side; ++j) pts.push_back({i, j});
  return fromPoints(pts);
}

Lattice Lattice::cylinder(int around, int rows) {
  if (around < 3 || rows < 1)
    throw std::invalid_argument("cylinder: needs >= 3 vertices around and >= 1 row");
  Lattice L;
  L.period_ = around;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < around; ++j) L.ij_.push_back({i, j});
  L.build();
  return L;
}

Lattice Lattice::fromPoints(const std::vector<IJ>& points) {
  Lattice L;
  std::vector<IJ> pts = points;
  std::sort(pts.begin(), pts.end(),
            [](const IJ& a, const IJ& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  L.ij_ = std::move(pts);
  L.build();
  return L;
}

int Lattice::vertex(int i, int j) const {
  if (period_ > 0) j = ((j % period_) + period_) % period_;
  const int a = i - imin_, b = j - jmin_;
  if (a < 0 || b < 0 || a >= ni_ || b >= nj_) return -1;
  return grid_[static_cast<size_t>(a) * nj_ + b];
}

std::array<int, 6> Lattice::ring(int v) const {
  std::array<int, 6> r;
  const IJ p = ij_[v];
  for (int k = 0; k < 6; ++k) r[k] = vertex(p.i + kRingSteps[k].i, p.j + kRingSteps[k].j);
  return r;
}

int Lattice::numInterior() const {
  return static_cast<int>(std::count(interior_.begin(), interior_.end(), 1));
}

std::vector<std::array<int, 2>> Lattice::edges(int family) const {
  std::vector<std::array<int, 2>> e;
  for (const Polyline& pl : polylines(family)) {
    const size_t n = pl.vertices.size();
    for (size_t k = 0; k + 1 < n; ++k) e.push_back({pl.vertices[k], pl.vertices[k + 1]});
    if (pl.closed) e.push_back({pl.vertices[n - 1], pl.vertices[0]});
  }
  return e;
}

void Lattice::build() {
  grid_.clear();
  triangles_.clear();
  for (auto& f : polylines_) f.clear();
  interior_.assign(ij_.size(), 0);
  boundaryLoops_.clear();
  if (ij_.empty()) {
    ni_ = nj_ = 0;
    return;
  }
  int imax = std::numeric_limits<int>::min(), jmax = imax;
  imin_ = jmin_ = std::numeric_limits<int>::max();
  for (const IJ& p : ij_) {
    imin_ = std::min(imin_, p.i);
    jmin_ = std::min(jmin_, p.j);
    imax = std::max(imax, p.i);
    jmax = std::max(jmax, p.j);
  }
  ni_ = imax - imin_ + 1;
  nj_ = jmax - jmin_ + 1;
  grid_.assign(static_cast<size_t>(ni_) * nj_, -1);
  for (int v = 0; v < numVertices(); ++v)
    grid_[static_cast<size_t>(ij_[v].i - imin_) * nj_ + (ij_[v].j - jmin_)] = v;

  // Triangles.
  for (int v = 0; v < numVertices(); ++v) {
    const IJ p = ij_[v];
    // Both kinds of triangle, each anchored at its vertex (i+1,j) of ARCHITECTURE.md's
    // (i,j),(i+1,j),(i,j+1) and (i+1,j),(i+1,j+1),(i,j+1): here v plays (i,j) resp. (i+1,j).
    const int a = vertex(p.i + 1, p.j), b = vertex(p.i, p.j + 1);
    if (a >= 0 && b >= 0) triangles_.push_back({v, a, b});
    const int c = vertex(p.i, p.j + 1), d = vertex(p.i - 1, p.j + 1);
    if (c >= 0 && d >= 0) triangles_.push_back({v, c, d});
  }

  // Polylines: maximal runs along each family's direction.
  for (int r = 1; r <= 3; ++r) {
    const IJ d = kAlong[r - 1];
    std::vector<char> used(ij_.size(), 0);
    std::vector<Polyline> lines;
    for (int v = 0; v < numVertices(); ++v) {
      if (used[v]) continue;
      const IJ p = ij_[v];
      if (vertex(p.i - d.i, p.j - d.j) >= 0) continue;  // not a start
      Polyline pl;
      pl.family = r;
      pl.index = lineIndex(r, p, period_);
      for (int w = v, s = 0; w >= 0 && !used[w]; ++s) {
        used[w] = 1;
        pl.vertices.push_back(w);
        w = vertex(p.i + (s + 1) * d.i, p.j + (s + 1) * d.j);
      }
      lines.push_back(std::move(pl));
    }
    // Lines without a start are closed loops (L1 around a cylinder).
    for (int v = 0; v < numVertices(); ++v) {
      if (used[v]) continue;
      const IJ p = ij_[v];
      Polyline pl;
      pl.family = r;
      pl.index = lineIndex(r, p, period_);
      pl.closed = true;
      for (int w = v, s = 0; w >= 0 && !used[w]; ++s) {
        used[w] = 1;
        pl.vertices.push_back(w);
        w = vertex(p.i + (s + 1) * d.i, p.j + (s + 1) * d.j);
      }
      lines.push_back(std::move(pl));
    }
    std::sort(lines.begin(), lines.end(), [&](const Polyline& a, const Polyline& b) {
      if (a.index != b.index) return a.index < b.index;
      const IJ pa = ij_[a.vertices.front()], pb = ij_[b.vertices.front()];
      return r == 1 ? pa.j < pb.j : pa.i < pb.i;
    });
    for (size_t k = 0; k < lines.size(); ++k) {
      lines[k].part = (k > 0 && lines[k - 1].index == lines[k].index) ? lines[k - 1].part + 1 : 0;
      if (lines[k].vertices.size() >= 2) polylines_[r - 1].push_back(std::move(lines[k]));
    }
  }

  for (int v = 0; v < numVertices(); ++v) {
    const auto rg = ring(v);
    interior_[v] = std::all_of(rg.begin(), rg.end(), [](int w) { return w >= 0; }) ? 1 : 0;
  }

  // Boundary loops: directed edges of triangles that have no twin, chained head to tail.
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : triangles_)
    for (int k = 0; k < 3; ++k) directed[{t[k], t[(k + 1) % 3]}] += 1;
  std::map<int, std::vector<int>> next;
  for (const auto& [e, n] : directed)
    if (!directed.count({e.second, e.first})) next[e.first].push_back(e.second);
  std::map<std::pair<int, int>, bool> usedEdge;
  for (auto& [start, outs] : next) {
    for (int first : outs) {
      if (usedEdge[{start, first}]) continue;
      std::vector<int> loop = {start};
      int a = start, b = first;
      while (!usedEdge[{a, b}]) {
        usedEdge[{a, b}] = true;
        if (b == start) break;
        loop.push_back(b);
        const auto it = next.find(b);
        if (it == next.end()) break;
        int c = -1;
        for (int cand : it->second)
          if (!usedEdge[{b, cand}]) {
            c = cand;
            break;
          }
        if (c < 0) break;
        a = b;
        b = c;
      }
      if (loop.size() >= 3) boundaryLoops_.push_back(std::move(loop));
    }
  }
}

}  // namespace hexweb::lattice
