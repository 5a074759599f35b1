// The quality figures of the paper's Fig. 11, defined in ARCHITECTURE.md ("Definitions of the
// reported quality"): absolute values and relative ones (web scaled to bounding-box diagonal 1:
// lengths are divided by the diagonal, curvatures multiplied by it), per family and overall.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "kernel/lattice/web.h"
#include "kernel/planar/triviality.h"
#include "kernel/reference/surface.h"

namespace hexweb::analysis {

// One column: per family (absent where it does not apply) and the max over families.
struct Figure {
  std::string name;                             // "planarity", "fairness_iii", ...
  std::array<std::optional<double>, 3> family;  // absolute, per family 1..3
  std::optional<double> overall;                // absolute, max over families / global
  std::optional<double> relative() const;       // filled by QualityReport
  double scale = 1.0;                           // relative = absolute · scale
  bool applies() const { return overall.has_value(); }
};

// Congruence (paper Sec. 3.3, remark after Example 7): one polyline's largest deviation from its
// master curve C after the best rigid fit (reference::fitRigidToCurve from scratch, independent
// of the optimizer's motions), absolute (job units).
struct CongruenceDeviation {
  int family = 1, index = 0, part = 0;
  int vertices = 0;
  double deviation = 0.0;
  bool master = false;  // "each other": the master polyline itself (deviation 0)
  // "each other": the master's points are coincident or not finite (no curve; the other
  // polylines of that property are not measured).
  bool degenerate = false;
};

struct QualityReport {
  int numVertices = 0;
  int numTriangles = 0;
  double bboxDiagonal = 0.0;
  double meanEdge = 0.0;
  Figure kappaG;     // max κg of polylines asked to be geodesic
  Figure planarity;  // planar, horizontal and vertical polylines (see definitions)
  Figure circularity;
  Figure fairnessII;   // of faired families of order 2
  Figure fairnessIII;  // of faired families of order 3
  Figure proximity;    // max distance of web vertices to the reference (or, with
                       // QualityRequest::proximityReferenceToWeb, of its samples to the web)
  Figure boundary;     // max distance of boundary-curve samples to the web boundary (or, with
                       // QualityRequest::boundaryOnWeb, to the web surface)
  Figure guides;       // max distance of guide-curve samples to the web surface (an evolution)
  // The Fig. 4 triviality test (kernel/planar/triviality.h), where it applies: planes of at
  // least two families. Not a Fig. 11 column: it judges the web, not how well it was solved.
  std::optional<planar::TrivialityReport> triviality;
  // Congruence to a master curve: the max over the polylines of CongruenceDeviation::deviation
  // per family and overall, and every polyline's deviation, worst first. Not a Fig. 11 column
  // (so not among figures()); quality.json "congruence", report.md names the worst polylines.
  Figure congruence;
  std::vector<CongruenceDeviation> congruenceDeviations;
  // Some "each other" master was degenerate (see CongruenceDeviation::degenerate).
  bool congruenceDegenerateMaster = false;
  std::vector<const Figure*> figures() const {
    return {&kappaG,      &planarity, &circularity, &fairnessII,
            &fairnessIII, &proximity, &boundary,    &guides};
  }
};

// What was asked of the web, so that each figure is measured where it applies.
struct QualityRequest {
  // Per family: the fairing orders applied (2 and/or 3).
  std::array<std::vector<int>, 3> fairingOrders;
  const reference::Surface* surface = nullptr;
  const reference::BoundaryCurve* boundary = nullptr;
  int boundarySamples = 8000;
  // The curve is to lie on the web surface (boundary mode "on-web", the paper's f_bdry), not
  // along the web's boundary polyline.
  bool boundaryOnWeb = false;
  // Several curves (a cylinder's two rims): each is measured against the web's boundary loop
  // nearest to it. Empty: just `boundary`.
  std::vector<const reference::BoundaryCurve*> boundaryCurves;
  // One curve against the boundary loop nearest to it (by centroid), not the longest loop: an
  // evolution's base curve and the web's first rim.
  bool boundaryNearestLoop = false;
  // Curves that lie on the web (an evolution's guides): each one's samples to the web surface.
  std::vector<const reference::BoundaryCurve*> guides;
  int guideSamples = 2000;  // per guide
  // Proximity mode "reference-to-web": samples of the reference to the web surface, instead of
  // the web's vertices to the reference.
  bool proximityReferenceToWeb = false;
  int proximitySamples = 20000;
  // Closest points the caller has already found (a closest-point term's last update, the
  // solver's per-iteration checks): per vertex, the position they were found for and its
  // distance to `surface`. A vertex whose position differs is measured afresh.
  const std::vector<Eigen::Vector3d>* knownAt = nullptr;
  const std::vector<double>* knownDistance = nullptr;
  // The Fig. 4 triviality test: tolerance of the verdict etc.; off where only the figures are
  // needed (the solver's per-iteration checks).
  planar::TrivialityOptions triviality;
  bool measureTriviality = true;
  // Congruent properties: the polylines of `family` asked to be "congruent" whose index is
  // selected by (every, offset), against `curve`, or (curve null, "each other") against the
  // first of them (reference::congruentEligible: at least 3 vertices). indexScale: polyline
  // index c of the measured web is index indexScale·c of the job's lattice (coarse levels), as
  // in the property tags and the terms.
  struct Congruence {
    int family = 1, every = 1, offset = 0;
    const reference::BoundaryCurve* curve = nullptr;
    int indexScale = 1;
  };
  std::vector<Congruence> congruence;
};

// Figures of `web`: polylines are judged by web.info[r][k].properties.
QualityReport measureQuality(const lattice::Web& web, const QualityRequest& request);

// κg at interior vertex v for family r (1..3): |θ₊ - θ₋| / (|e_r| + |e_{r+3}|).
double geodesicCurvature(const lattice::Lattice& L, const Eigen::MatrixX3d& V, int v, int r);
// The boundary loop of L (at positions V) a boundary curve belongs to: with several curves (a
// cylinder's rims) the loop whose centroid is nearest the curve's, else the longest loop.
const std::vector<int>& boundaryLoopFor(const lattice::Lattice& L, const Eigen::MatrixX3d& V,
                                        const reference::BoundaryCurve& curve, bool severalCurves);
// Max distance of points to their least-squares plane (PCA).
double planarityOf(const std::vector<Eigen::Vector3d>& points);
// Max |z - mean z|.
double horizontalityOf(const std::vector<Eigen::Vector3d>& points);
// Max xy-distance to the least-squares line of the xy projections.
double verticalityOf(const std::vector<Eigen::Vector3d>& points);
// Max over the points of the distance to the least-squares plane and of | |p' − c| − r | of
// the Pratt circle fitted to the projections p'; a line is a circle too, so at most the max
// distance to the least-squares line (0 for straight polylines).
double circularityOf(const std::vector<Eigen::Vector3d>& points);

}  // namespace hexweb::analysis
