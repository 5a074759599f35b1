// Cut profiles of the members (issue 5): planar ribs of planar/circular members and the
// developable strips of geodesic members with their developed (unrolled) state.
#pragma once

#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Ax3.hxx>
#include <string>
#include <vector>

#include "io/cad/export_options.h"
#include "io/cad/members.h"

namespace hexweb::io::cad {

// The planar region in the member's plane between the member curve and its offset by `depth`
// toward the inside of the surface (the web's vertex normals projected into the plane pick
// the side), ends trimmed square; and the plate of the material thickness centred on it.
struct Rib {
  int member = -1;     // index into MemberSet::members
  std::string name;    // "rib L1(12)"
  gp_Ax3 plane;        // the member's plane (Location, Direction = normal, XDirection)
  TopoDS_Face face;    // profile in space, on `plane`
  TopoDS_Shape solid;  // thickness centred on `plane` (a TopoDS_Solid)
  TopoDS_Face flat;    // the same profile in plane coordinates, in the XY plane
  // The offset edge in plane coordinates, at the parameters of the member's curve2d (the
  // profile outline is curve2d, inner and the square ends joining them).
  Handle(Geom2d_Curve) inner;
  double area = 0.0;
  int side = 1;  // +1: the offset lies on the left of the member in plane coordinates
};

// The ribbon of width `height` tangent to the surface and centred on the member: rulings
// along N × T (surface normal × tangent). Its development is straight exactly when the
// member is a geodesic (paper Fig. 1: a straight strip bent about its weak axis).
struct Strip {
  int member = -1;
  std::string name;       // "strip L2(5)"
  TopoDS_Face face;       // in space
  TopoDS_Face developed;  // unrolled into the XY plane, member along +X from the origin
  // Max distance of the developed centre line from a straight line (the chord; for a closed
  // member the least-squares line) — the straightness error.
  double straightnessError = 0.0;
  double developedLength = 0.0;  // length of the developed centre line
};

// Ribs of every planar member (PlanarSpline or Arc). Throws io::InputError naming `file` and
// export.profiles.depth when the depth reaches the radius of curvature toward the inside.
std::vector<Rib> buildRibs(const MemberSet& set, const ProfileOptions& options,
                           const std::string& file);

// Strips of every non-planar member with the "geodesic" property.
std::vector<Strip> buildStrips(const MemberSet& set, const StripOptions& options);

}  // namespace hexweb::io::cad
