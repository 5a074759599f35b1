// Triviality test of the paper's Fig. 4 (Sec. 2, "Trivial planar webs"): a planar web is
// trivial, a web of lines projected from a centre Z onto a surface, iff all planes spanned by
// its curves pass through a common point Z. Z may be ideal (a direction): a parallel projection
// of a line web (hexweb's `project` start) is trivial too. So Z is fitted in homogeneous
// coordinates: with the planes as 4-vectors (n, −d) in coordinates normalized to the web's
// bounding box, Z̃ = (z, w) is the right singular vector of the smallest singular value of the
// #planes by 4 matrix [nᵀ, −d] (of the planes nearest Z, TrivialityOptions::quantile), and
// e_P = n·z − d·w (|(z, w)| = 1) is its spread on plane P.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "kernel/lattice/web.h"

namespace hexweb::planar {

struct TrivialityOptions {
  // Verdict "trivial" when the homogeneous spread |e_P| of at least the fraction `quantile` of
  // the planes is at most this. For an ideal Z, e_P is the sine of the angle between plane P
  // and the direction. Measured: trivial starts optimized a little (the Fig. 6 and Fig. 14
  // jobs) keep 90% of their planes within 1.4e-3 (0.08°) of a common point or direction;
  // non-trivial webs (the bundled Fig. 3, 5, 13 webs, an optimized closest-point start)
  // measure >= 4.6e-2. Default 5e-3.
  double tolerance = 5e-3;
  // The fraction of the planes the verdict looks at, the ones nearest Z (Z is fitted to them);
  // 1 judges by the largest spread. Not 1 by default: after optimizing a trivial start, a few
  // short polylines at the web's border turn their planes by up to 2° (max spread 3.3e-2 on
  // the Fig. 14 job, 6.8e-3 on Fig. 6) while the rest stays trivial. Default 0.9.
  double quantile = 0.9;
  // Z farther than this many bounding-box diagonals from the box centre counts as ideal: there
  // the planes' angles no longer tell the point from a direction. Default 1e3.
  double idealDistance = 1e3;
  // A web whose polylines carry no properties at all is tested on all its polylines, but only
  // when each of them lies within this fraction of the diagonal of its least-squares plane
  // (else it is no planar web and there is nothing to test). Default 1e-3.
  double unmarkedPlanarity = 1e-3;
  // Fewer planes than this always have a common point: no test. Default 4 (three planes meet).
  int minPlanes = 4;
  // Half the length of the per-plane segments of the Fig. 4 picture for an ideal Z, as a
  // fraction of the diagonal. Default 0.05.
  double segmentHalfLength = 0.05;

  // False (and why) for values the test cannot use.
  bool isValid(std::string* why) const;
};

// One plane of the test and its part of the Fig. 4 picture.
struct TrivialityPlane {
  int family = 0;    // 1..3
  int polyline = 0;  // index into web.lattice.polylines(family)
  lattice::Plane plane;
  double spread = 0.0;     // homogeneous spread e_P (relative, signed)
  Eigen::Vector3d anchor;  // the polyline's centroid projected onto the plane
  // Finite Z: its orthogonal projection onto the plane (Fig. 4, yellow); ideal Z: `anchor`.
  Eigen::Vector3d projection;
  // Finite Z: from `anchor` to `projection` (the rays meet at Z exactly when the web is
  // trivial). Ideal Z: through `anchor` along the direction projected into the plane (all
  // parallel exactly when the web is trivial).
  std::array<Eigen::Vector3d, 2> segment;
};

struct TrivialityReport {
  int planes = 0;                               // planes used
  std::array<int, 3> familyPlanes{};            // per family
  bool finite = true;                           // Z is a point (else a direction)
  Eigen::Vector3d Z = Eigen::Vector3d::Zero();  // finite: the point, job coordinates
  // Ideal: the unit direction (sign: largest component positive). Finite: the unit vector from
  // the bounding-box centre to Z.
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
  double distanceInDiagonals = 0.0;  // |Z − box centre| / diagonal (infinite when ideal)
  // Homogeneous spread (relative; see the header comment): for a finite Z near the web ≈ its
  // distance to the plane / diagonal, for an ideal Z the sine of the plane-direction angle.
  double rmsSpread = 0.0;
  double maxSpread = 0.0;
  // The spread the fraction options.quantile of the planes stays within (the verdict's figure).
  double quantileSpread = 0.0;
  double quantile = 1.0;
  // Finite Z only: its distances to the planes, job units.
  std::optional<double> rmsDistance, maxDistance;
  double bboxDiagonal = 0.0;
  double tolerance = 0.0;                     // the one the verdict used
  bool trivial = false;                       // quantileSpread <= tolerance
  std::vector<TrivialityPlane> planeFigures;  // one per plane, in family/polyline order
};

// The Fig. 4 test on `web`, or nothing when it does not apply. Planes: the polylines with >= 3
// vertices whose web.info properties contain "planar", "horizontal" or "vertical" (the stored
// exact plane when web.info carries one, else the plane the property asks for: least-squares,
// z = mean z, or the vertical plane through the least-squares line of the xy projections;
// straight polylines without a stored plane span none and are skipped). A web
// with no properties at all uses all its polylines with >= 3 vertices, if they are planar (see
// TrivialityOptions::unmarkedPlanarity). The test applies when at least two families give
// planes and there are at least options.minPlanes of them. Throws std::invalid_argument for
// invalid options.
std::optional<TrivialityReport> trivialityTest(const lattice::Web& web,
                                               const TrivialityOptions& options = {});

// The same on given planes (n·x = d, |n| = 1) of a web with bounding box [lo, hi]; `anchors`
// (one per plane) place the picture. Needs >= 1 plane; no applicability rule.
TrivialityReport trivialityOfPlanes(const std::vector<lattice::Plane>& planes,
                                    const std::vector<Eigen::Vector3d>& anchors,
                                    const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                    const TrivialityOptions& options = {});

}  // namespace hexweb::planar
