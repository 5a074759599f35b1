// Web members as exact OCCT curves (issue 5): one curve per kept polyline, interpolating its
// vertices; planar members built in their plane (poles exactly in it), circular members exact
// arcs. Nodes are the vertices where kept members meet, with their arc-length stations.
#pragma once

#include <Eigen/Core>
#include <Geom2d_Curve.hxx>
#include <Geom_Curve.hxx>
#include <gp_Ax3.hxx>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/cad/export_options.h"
#include "kernel/lattice/web.h"

namespace hexweb::io::cad {

enum class MemberKind {
  Spline,        // B-spline through the vertices in space
  PlanarSpline,  // B-spline built in the member's plane (poles in the plane)
  Arc            // circular arc (or full circle) of the fitted circle
};

struct Member {
  std::string name;  // "L1(12)", "L1(12).1" for a later piece of the same lattice line
  int family = 1;
  int index = 0;
  int part = 0;
  bool closed = false;
  std::vector<int> vertices;  // web vertex ids in order
  std::vector<std::string> properties;
  MemberKind kind = MemberKind::Spline;
  Handle(Geom_Curve) curve;    // exact 3D member curve
  std::vector<double> params;  // curve parameter of each vertex
  // Planar and circular members: the plane (origin, normal = Direction(), in-plane axes) and
  // the member as a curve in its coordinates; `curve` is GeomAPI::To3d of `curve2d`.
  std::optional<gp_Ax3> plane;
  Handle(Geom2d_Curve) curve2d;
  std::optional<lattice::Circle> circle;  // Arc members
  double planeDeviation = 0.0;   // max distance of the web vertices to the member's plane/circle
  double length = 0.0;           // OCCT arc length of `curve`
  std::vector<double> stations;  // arc length at each vertex (monotone)
  double maxKappaG = -1.0;       // max discrete κg at interior vertices (< 0: none)
  std::vector<int> nodes;        // ids into MemberSet::nodes, in station order
  bool isPlanar() const { return plane.has_value(); }
};

struct Node {
  int vertex = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  // (member id, station on it) for each member through the node.
  std::vector<std::pair<int, double>> members;
};

struct MemberSet {
  std::vector<Member> members;
  std::vector<Node> nodes;
  Eigen::MatrixX3d normals;  // #V by 3 unit surface normals, oriented away from the centroid
  double bboxDiagonal = 0.0;
};

// Area-weighted triangle normals at the vertices, oriented so that they point away from the
// centroid on average (the inside of the surface is then -normal).
Eigen::MatrixX3d vertexNormals(const lattice::Web& web);

// The members of `web` (all polylines, or those the tri-hex selection keeps), their nodes and
// stations. A polyline with a plane (info.plane, or a planar/horizontal/vertical property, in
// which case the plane is fitted) becomes a PlanarSpline; one with info.circle of radius > 0
// an Arc. Throws io::InputError naming options.file when the tri-hex selection keeps nothing.
MemberSet buildMembers(const lattice::Web& web, const ExportOptions& options);

}  // namespace hexweb::io::cad
