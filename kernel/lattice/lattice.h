// Regular triangle lattice of the paper (Sec. 2, eq. 1; Sec. 3): vertices v_ij, the three
// families of polylines L1 (i const), L2 (j const), L3 (i+j const), 6-rings, domains.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace hexweb::lattice {

// Lattice coordinates of a vertex.
struct IJ {
  int i = 0;
  int j = 0;
  bool operator==(const IJ& o) const { return i == o.i && j == o.j; }
};

// An ordered mesh polyline of one family. Family 1: i const, ordered by j; family 2: j const,
// ordered by i; family 3: i+j const, ordered by i (paper eq. 1). A lattice line interrupted by
// a gap in the domain gives several polylines with the same index and consecutive `part`s.
struct Polyline {
  int family = 1;             // 1, 2 or 3
  int index = 0;              // i, j or i+j (mod period on a cylinder)
  int part = 0;               // piece of the lattice line, in order
  std::vector<int> vertices;  // vertex ids in order
  bool closed = false;        // only L1 on a cylinder
};

// Step in (i,j) along the edge e_r of a 6-ring, r = 1..6: e_r and e_{r+3} lie in E_r and the
// six are in cyclic order around the vertex (ARCHITECTURE.md, Kernel conventions).
constexpr std::array<IJ, 6> kRingSteps = {IJ{0, 1},  IJ{1, 0},  IJ{1, -1},
                                          IJ{0, -1}, IJ{-1, 0}, IJ{-1, 1}};

class Lattice {
 public:
  Lattice() = default;

  // i in [0,n1), j in [0,n2).
  static Lattice parallelogram(int n1, int n2);
  // |i|, |j|, |i+j| <= side-1: 3 side^2 - 3 side + 1 vertices.
  static Lattice hexagon(int side);
  // i, j >= 0, i + j <= side-1.
  static Lattice triangle(int side);
  // j periodic with period `around`, i in [0, rows): L1 polylines are closed.
  static Lattice cylinder(int around, int rows);
  // An arbitrary set of lattice points (a footprint); duplicates are ignored.
  static Lattice fromPoints(const std::vector<IJ>& points);

  int numVertices() const { return static_cast<int>(ij_.size()); }
  const IJ& ij(int v) const { return ij_[v]; }
  const std::vector<IJ>& ijs() const { return ij_; }
  // Vertex id at (i,j), or -1. On a cylinder j is taken modulo the period.
  int vertex(int i, int j) const;
  bool periodic() const { return period_ > 0; }
  int period() const { return period_; }

  // Triangles (i,j),(i+1,j),(i,j+1) and (i+1,j),(i+1,j+1),(i,j+1) present in the domain.
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }
  // Polylines of family r = 1, 2, 3 with at least 2 vertices, sorted by (index, part).
  const std::vector<Polyline>& polylines(int family) const { return polylines_[family - 1]; }
  // Neighbours along e1..e6 (-1 where absent).
  std::array<int, 6> ring(int v) const;
  // All six neighbours present.
  bool isInterior(int v) const { return interior_[v] != 0; }
  int numInterior() const;
  // Vertices on an edge that bounds only one triangle, as closed loops in order.
  const std::vector<std::vector<int>>& boundaryLoops() const { return boundaryLoops_; }
  // Edges (a,b) of family r (a before b along the polyline).
  std::vector<std::array<int, 2>> edges(int family) const;

 private:
  void build();
  std::vector<IJ> ij_;
  int period_ = 0;
  int imin_ = 0, jmin_ = 0, ni_ = 0, nj_ = 0;
  std::vector<int> grid_;  // (i-imin)*nj + (j-jmin) -> vertex id or -1
  std::vector<std::array<int, 3>> triangles_;
  std::array<std::vector<Polyline>, 3> polylines_;
  std::vector<char> interior_;
  std::vector<std::vector<int>> boundaryLoops_;
};

// Selection of every k-th polyline of a family, starting at `offset`: a polyline with lattice
// index `index` is selected when (index - offset) mod every == 0.
bool selectsIndex(int index, int every, int offset);

}  // namespace hexweb::lattice
