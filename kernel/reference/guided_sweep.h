// The start of a web evolution (paper Fig. 15: a web of cylinder topology grown from a base curve
// and guide curves, without a reference surface): copies of the closed base curve stacked along
// the guides. The base curve's best-fit plane has the unit normal `axis` (pointing to where the
// guides rise); each guide starts at its end nearer the base curve (its foot) and rises along
// the axis. The copy at height h (measured from each guide's foot along the axis) is the base
// curve mapped by the similarity of the base plane (rotation about the axis, uniform scale,
// translation; complex z ↦ αz + β in the plane's coordinates) that carries each guide's foot to
// where that guide first reaches height h (one guide: a translation; two: exact; more: least
// squares), lifted by h. Every copy is parallel to the base plane, so a base curve in a
// horizontal plane gives horizontal rings. The evolution reaches the height every guide reaches.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/reference/surface.h"

namespace hexweb::reference {

// A guide the sweep cannot use: `guide` is its index (-1: the base curve itself).
class GuideError : public std::invalid_argument {
 public:
  GuideError(int guide, const std::string& what) : std::invalid_argument(what), guide(guide) {}
  int guide;
};

class GuidedSweep {
 public:
  // Throws GuideError: the base curve open or degenerate (guide -1); a guide starting farther
  // than footTolerance · (the base curve's bbox diagonal) from the base curve, not rising from
  // the base plane, or starting where another one starts (two guides: the map is undefined).
  GuidedSweep(const BoundaryCurve& base, const std::vector<const BoundaryCurve*>& guides,
              double footTolerance = 0.02);

  const Eigen::Vector3d& axis() const { return axis_; }
  // The height the evolution reaches: the least over the guides of their highest point above
  // their foot (along the axis).
  double height() const { return height_; }
  // The point of the base curve at arc-length fraction u (from its first point, modulo 1) carried
  // to height fraction t in [0, 1] (t = 0: the base curve itself).
  Eigen::Vector3d point(double u, double t) const;
  // Guide k from its foot to where it first reaches height(): the part the web covers.
  const std::vector<Eigen::Vector3d>& guidePart(int k) const { return parts_[k]; }
  // Rows for `around` vertices per ring so that the start's triangles are near equilateral
  // (row spacing √3/2 of the mean ring edge): odd (an even number of spacings, so that the
  // coarser lattices of nested iteration keep both rims), at least 3.
  int rowsFor(int around) const;

 private:
  // α, β of the similarity at height h.
  void similarity(double h, std::complex<double>& alpha, std::complex<double>& beta) const;
  std::complex<double> inPlane(const Eigen::Vector3d& p) const;

  BoundaryCurve base_;
  Eigen::Vector3d centre_, e1_, e2_, axis_;
  std::vector<std::complex<double>> feet_;  // each guide's foot in the plane
  // Per guide: its points from the foot, their heights above the foot and in-plane positions.
  std::vector<std::vector<double>> heights_;
  std::vector<std::vector<std::complex<double>>> planar_;
  std::vector<std::vector<Eigen::Vector3d>> parts_;
  double height_ = 0.0;
};

}  // namespace hexweb::reference
