// Reference surfaces and boundary curves (paper Sec. 3, "Reference Shape", "Reference
// Boundary"): exact closest points on a triangulation accelerated by a BVH, optionally refined
// on the exact OCCT surface, area-uniform sampling, and the surface's boundary loops.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <TopoDS_Shape.hxx>
#include <array>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace hexweb::reference {

struct ClosestPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // the closest point
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit surface normal there
  int triangle = -1;                                  // triangle of the triangulation
  Eigen::Vector3d bary = Eigen::Vector3d::Zero();     // barycentric coordinates in it
  double distance = 0.0;
  // Set by Surface::closest: the point is on the surface's border (of its triangulation: on an
  // edge of one triangle only, or at a vertex of such an edge), so the direction to a point
  // past the border need not be the normal; and there the border's unit tangent where the
  // border is smooth (on an edge, or at a vertex where the border turns by less than 30
  // degrees), zero at a corner.
  bool onBorder = false;
  Eigen::Vector3d borderTangent = Eigen::Vector3d::Zero();
};

// The border of a triangle mesh: its edges of one triangle only and their vertices.
class MeshBorder {
 public:
  MeshBorder() = default;
  explicit MeshBorder(const Eigen::MatrixX3i& F);
  // Where the point of triangle t at barycentric coordinates `bary` is on the border: the ends
  // (a, b) of the border edge it is on (the opposite coordinate at most eps), (v, v) at a border
  // vertex v (the other two at most eps), nullopt elsewhere.
  std::optional<std::pair<int, int>> locate(int t, const Eigen::Vector3d& bary,
                                            double eps = 1e-9) const;
  bool contains(int t, const Eigen::Vector3d& bary, double eps = 1e-9) const {
    return locate(t, bary, eps).has_value();
  }
  // Is the edge of triangle t opposite its corner k on the border.
  bool edgeOnBorder(int t, int k) const { return (flags_[static_cast<std::size_t>(t)] >> k) & 1; }
  // The two border neighbours of border vertex v; -1, -1 where the border is not a simple loop
  // through v (other than two border edges meet there) or v is not on it.
  std::array<int, 2> neighbours(int v) const;

 private:
  Eigen::MatrixX3i F_;
  // Per triangle: bit k, the edge opposite corner k is a border edge; bit 3 + k, corner k is a
  // border vertex.
  std::vector<unsigned char> flags_;
  std::vector<std::array<int, 2>> neighbours_;  // per vertex
};

// Exact closest points and ray hits on a triangle mesh (BVH); cheap to rebuild, so the
// optimizer can re-index the moving web each iteration.
class TriangleMeshIndex {
 public:
  TriangleMeshIndex();
  ~TriangleMeshIndex();
  TriangleMeshIndex(TriangleMeshIndex&&) noexcept;
  TriangleMeshIndex& operator=(TriangleMeshIndex&&) noexcept;
  // V: #V by 3 positions, F: #F by 3 vertex ids (degenerate triangles allowed). Throws
  // std::invalid_argument on a non-finite position or an id out of range. ~5 ms for 10k triangles.
  void build(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);
  // The same triangles over moved vertices V (same #V): keeps the hierarchy and only recomputes
  // its boxes (~0.2 ms instead of ~5 ms for 10k triangles). Queries stay exact; rebuild now and
  // then when the vertices moved far, as the boxes get looser.
  void refit(const Eigen::MatrixX3d& V);
  // Exact closest point (ties: lowest triangle id found); normal: the unit face normal.
  // Const queries are thread-safe. Throws std::invalid_argument on an empty index.
  ClosestPoint closest(const Eigen::Vector3d& p) const;
  // Nearest intersection of the line p + t·d (t of either sign, smallest |t|), if any.
  std::optional<ClosestPoint> lineHit(const Eigen::Vector3d& p, const Eigen::Vector3d& d) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class Surface {
 public:
  // Tessellates faces of `shape` with BRepMesh to `deflection` (absolute, > 0; the
  // triangulation is stored in the shape) and merges the nodes that sewn faces share; with
  // `refineExact`, closest points are refined by projection onto the exact OCCT face (point,
  // distance and normal exact; triangle/bary stay those of the mesh point).
  static Surface fromShape(const TopoDS_Shape& shape, double deflection, bool refineExact = true);
  // V: #V by 3 positions, F: #F by 3 vertex ids. Throws std::invalid_argument on NaN or an
  // empty/degenerate mesh. Degenerate triangles among good ones are dropped from triangles().
  static Surface fromMesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

  const Eigen::MatrixX3d& vertices() const;
  const Eigen::MatrixX3i& triangles() const;
  double area() const;
  double bboxDiagonal() const;
  // Closest point; normal: unit, interpolated from corner normals that are smooth except at
  // creases over 45 degrees (exact surfaces: the face's normal).
  // Thread-safe.
  ClosestPoint closest(const Eigen::Vector3d& p) const;
  // Nearest hit of the line p + t·d on the tessellation (not refined on exact surfaces).
  std::optional<ClosestPoint> lineHit(const Eigen::Vector3d& p, const Eigen::Vector3d& d) const;
  // n points distributed uniformly by area (deterministic for a seed, on every platform).
  std::vector<Eigen::Vector3d> sampleUniform(int n, unsigned seed = 1) const;
  // Closed loops of the triangulation's boundary edges, each in order (outer and holes), running
  // as the triangles do (counter-clockwise seen from the normal side), longest first.
  std::vector<std::vector<Eigen::Vector3d>> boundaryLoops() const;
  // Is there an exact OCCT shape behind it.
  bool isExact() const;

  Surface();
  ~Surface();
  Surface(Surface&&) noexcept;
  Surface& operator=(Surface&&) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct CurvePoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d tangent = Eigen::Vector3d::UnitX();  // unit
  double s = 0.0;                                      // arc length station
};

// A boundary curve as a dense polyline (exact curves are sampled finely by the reader).
class BoundaryCurve {
 public:
  BoundaryCurve() = default;
  // Throws std::invalid_argument on fewer than 2 distinct points (closed: 3) or NaN.
  // Consecutive duplicates are dropped, as is a last point repeating the first of a closed curve.
  BoundaryCurve(std::vector<Eigen::Vector3d> points, bool closed);
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  bool closed() const { return closed_; }
  double length() const;
  CurvePoint closest(const Eigen::Vector3d& p) const;
  // n points at equal arc-length spacing: open curves from the first to the last point (n >= 2),
  // closed ones starting at the first point without repeating it (n >= 1).
  std::vector<Eigen::Vector3d> sampleUniform(int n) const;
  // The point at arc length s (closed curves: s taken modulo the length; open: clamped).
  CurvePoint at(double s) const;

 private:
  struct SegmentIndex;  // BVH over the segments (shared by copies, immutable)
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> stations_;  // arc length at each point, closed curves: + total at the end
  bool closed_ = false;
  std::shared_ptr<const SegmentIndex> index_;
};

}  // namespace hexweb::reference
