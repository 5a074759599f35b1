// f_planar, paper Sec. 3.1: every vertex v of polyline L lies in the plane vᵀn_L = u_L with
// auxiliary variables (n_L, u_L) per polyline and |n_L| = 1; and its special positions
// (Sec. 3.1 "Special positions of planes"): horizontal (n fixed to z, variable u only) and
// vertical (n = (n1, n2, 0)). Blocks: one per (vertex, polyline), 1 residual, 3 vertex columns
// plus the plane's variables; one normalization block per polyline (|n|² - 1), scaled by the
// web's edge length so that shrinking n never pays.
#pragma once

#include <vector>

#include "kernel/lattice/lattice.h"
#include "kernel/lattice/web.h"
#include "kernel/solve/problem.h"

namespace hexweb::terms {

enum class PlaneKind { Free, Horizontal, Vertical };

class PlanarTerm : public solve::Term {
 public:
  // Adds the auxiliary variables to `problem`, initialized by a PCA plane fit of each polyline
  // at the problem's current positions. `scale` is a typical edge length.
  PlanarTerm(solve::Problem& problem, const std::vector<const lattice::Polyline*>& polylines,
             PlaneKind kind, double scale, std::string label);
  std::string name() const override { return name_; }
  void evaluateBlock(int b, const double* x, double* r, double* J) const override;
  void project(double* x) const override;
  // The (vertex, polyline) pairs; normalization blocks are not summands of w.
  int summands() const override { return numVertexBlocks_; }
  // Fitted plane of polyline k at x.
  lattice::Plane plane(int k, const double* x) const;
  int numPlanes() const { return static_cast<int>(planeVar_.size()); }

 private:
  PlaneKind kind_;
  int numVars_ = 4;            // per plane: n (3) u, or n1 n2 u, or u
  std::vector<int> planeVar_;  // first variable of each plane
  int numVertexBlocks_ = 0;
  double scale_ = 1.0;
  std::string name_;
};

}  // namespace hexweb::terms
