// Planar webs from three families of planes (paper eq. 2, 3): v = P1(u) ∩ P2(v) ∩ P3(c−u−v),
// discrete (integer parameters, Fig. 3) or continuous, sampled on the lattice
// u = u0 + i·h, v = v0 + j·h into a discrete web whose polylines carry their exact planes.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <optional>
#include <string>

#include "kernel/lattice/web.h"
#include "kernel/planar/planar_web_surface.h"

namespace hexweb::planar {

// A one-parameter family of planes P(t), unit normals.
class PlaneFamily {
 public:
  using Function = std::function<lattice::Plane(double)>;
  PlaneFamily() = default;  // empty: calling it throws std::bad_function_call
  explicit PlaneFamily(Function f) : f_(std::move(f)) {}
  // Pencil of planes through the line {point + s·axis} (Fig. 3): the normal of P(t) is
  // n0 rotated about the axis by angle0 + t·step (radians); n0 ⟂ axis is chosen canonically.
  static PlaneFamily pencil(const Eigen::Vector3d& point, const Eigen::Vector3d& axis,
                            double angle0, double step);
  // Normal planes of a curve (Prop. 2).
  static PlaneFamily normalPlanes(const NormalPlaneFamily& curve);

  lattice::Plane operator()(double t) const { return f_(t); }

 private:
  Function f_;
};

// Three plane families and c.
struct PlaneWeb {
  std::array<PlaneFamily, 3> families;
  double c = 0.0;
  // The web of the normal planes of a PlanarWebSurface's curves.
  static PlaneWeb fromSurface(const PlanarWebSurface& web);
  // P1(u) ∩ P2(v) ∩ P3(c−u−v), or nothing when the planes have no single common point.
  std::optional<Eigen::Vector3d> point(double u, double v) const;
};

// Sample at u = domain.u[0] + i·h, v = domain.v[0] + j·h, kept where (u,v) lies in the domain;
// every polyline gets property "planar" and its exact plane P1(u_i), P2(v_j), P3(w_{i+j}).
// Throws std::invalid_argument for h <= 0 or fewer than 3 vertices, std::domain_error at a
// point at infinity.
lattice::Web sampleWeb(const PlaneWeb& web, const ParameterDomain& domain, double h);

// Planarity per family (ARCHITECTURE.md, quality definitions): max distance of a polyline's
// vertices to its least-squares plane and to its exact plane (when the web carries one),
// absolute and relative to the bounding-box diagonal. Polylines with < 3 vertices are skipped.
struct FamilyPlanarity {
  int polylines = 0;
  double maxToFitPlane = 0.0;
  double maxToExactPlane = 0.0;
  double relToFitPlane = 0.0;
  double relToExactPlane = 0.0;
};
struct PlanarityReport {
  double bboxDiagonal = 0.0;
  std::array<FamilyPlanarity, 3> family;
};
PlanarityReport webPlanarity(const lattice::Web& web);

// lattice::fitPlane (the least-squares plane, PCA); nullopt for fewer than 3 points.
std::optional<lattice::Plane> fitPlane(const std::vector<Eigen::Vector3d>& points);
// The vertical plane through the least-squares line of the points' xy projections (the plane a
// "vertical" polyline is asked to lie in, as analysis::verticalityOf measures it); >= 2 points.
lattice::Plane verticalPlaneFit(const std::vector<Eigen::Vector3d>& points);
double bboxDiagonal(const Eigen::MatrixX3d& V);

}  // namespace hexweb::planar
