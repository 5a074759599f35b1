// Triviality test of Fig. 4: a planar web is trivial (a web of lines projected from a centre Z
// onto a surface) iff all planes spanned by its curves pass through a common point Z. We find
// Z = argmin Σ_P dist(x, P)² and measure the spread of the projections of Z onto the planes.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "kernel/lattice/web.h"

namespace hexweb::planar {

struct TrivialityOptions {
  // Verdict "trivial" when the largest distance from Z to a plane is at most this fraction
  // of the web's bounding-box diagonal.
  double relativeTolerance = 1e-6;
};

struct TrivialityReport {
  int planes = 0;  // polyline planes used (polylines with >= 3 vertices)
  Eigen::Vector3d Z = Eigen::Vector3d::Zero();
  int rank = 0;            // of Σ n nᵀ: < 3 means Z is not determined (e.g. parallel projection)
  double maxSpread = 0.0;  // max |n·Z − d| = distance of Z to its projection
  double rmsSpread = 0.0;
  double relativeSpread = 0.0;  // maxSpread / bbox diagonal
  bool trivial = false;
  std::vector<Eigen::Vector3d> projections;  // Z projected onto every plane (Fig. 4, yellow)
};

// Uses each polyline's exact plane when the web carries one, else its least-squares plane.
TrivialityReport trivialityTest(const lattice::Web& web, const TrivialityOptions& options = {});

}  // namespace hexweb::planar
