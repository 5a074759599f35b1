#include "kernel/reference/surface.h"

#include <tbb/parallel_for.h>

#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Tool.hxx>
#include <Eigen/Geometry>
#include <Extrema_GenLocateExtPS.hxx>
#include <Extrema_POnSurf.hxx>
#include <GeomAdaptor_Surface.hxx>
#include <GeomLProp_SLProps.hxx>
#include <Geom_Surface.hxx>
#include <Poly_Triangulation.hxx>
#include <Precision.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace hexweb::reference {

namespace {

// One face of the exact shape behind a tessellated Surface.
struct ExactFace {
  TopoDS_Face face;
  Handle(Geom_Surface) surface;  // in global coordinates (location applied)
  bool reversed = false;
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  std::unique_ptr<BRepTopAdaptor_FClass2d> classifier;  // trimming test in (u, v)
};

// Uniform double in [0, 1) from 53 random bits: unlike std::uniform_real_distribution the
// sequence is the same with every standard library.
double uniform01(std::mt19937& rng) {
  const std::uint64_t a = rng() >> 5, b = rng() >> 6;
  return (static_cast<double>(a) * 67108864.0 + static_cast<double>(b)) *
         (1.0 / 9007199254740992.0);
}

}  // namespace

struct Surface::Impl {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  std::vector<std::array<Eigen::Vector3d, 3>> cornerNormals;  // unit, per triangle corner
  TriangleMeshIndex index;
  MeshBorder border;
  std::vector<double> cumulativeArea;  // prefix sums of triangle areas
  double area = 0.0;
  double diagonal = 0.0;

  // Exact shape (fromShape with refineExact).
  bool exact = false;
  double deflection = 0.0;
  std::vector<ExactFace> faces;
  std::vector<int> faceOfTriangle;
  std::vector<std::array<double, 6>> triangleUV;  // (u, v) of the three corners

  void finalize();
  Eigen::Vector3d meshNormal(const ClosestPoint& c) const;
  void refine(const Eigen::Vector3d& p, ClosestPoint& c) const;
};

namespace {

// Validates V/F and drops degenerate triangles; returns the kept triangles.
Eigen::MatrixX3i validatedTriangles(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  if (V.rows() == 0) throw std::invalid_argument("mesh has no vertices");
  if (F.rows() == 0) throw std::invalid_argument("mesh has no triangles");
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (!V.row(i).allFinite())
      throw std::invalid_argument("vertex " + std::to_string(i) +
                                  " has a non-finite coordinate (NaN or inf)");
  const double diag = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  // Twice the area below which a triangle counts as degenerate (relative to the mesh size).
  const double minArea2 = 1e-20 * diag * diag;
  Eigen::MatrixX3i kept(F.rows(), 3);
  Eigen::Index n = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    for (int k = 0; k < 3; ++k)
      if (F(t, k) < 0 || F(t, k) >= V.rows())
        throw std::invalid_argument("triangle " + std::to_string(t) + ": vertex id " +
                                    std::to_string(F(t, k)) + " out of range (" +
                                    std::to_string(V.rows()) + " vertices)");
    const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
    if ((b - a).cross(c - a).norm() > minArea2) kept.row(n++) = F.row(t);
  }
  if (n == 0) throw std::invalid_argument("mesh has no non-degenerate triangle");
  kept.conservativeResize(n, 3);
  return kept;
}

}  // namespace

void Surface::Impl::finalize() {
  const Eigen::Index nt = F.rows();
  cumulativeArea.resize(static_cast<std::size_t>(nt));
  std::vector<Eigen::Vector3d> faceNormal(static_cast<std::size_t>(nt));
  std::vector<std::array<double, 3>> cornerAngle(static_cast<std::size_t>(nt));
  std::vector<std::vector<int>> around(
      static_cast<std::size_t>(V.rows()));  // triangles at a vertex
  double sum = 0.0;
  for (Eigen::Index t = 0; t < nt; ++t) {
    const Eigen::Vector3d c[3] = {V.row(F(t, 0)), V.row(F(t, 1)), V.row(F(t, 2))};
    const Eigen::Vector3d n = (c[1] - c[0]).cross(c[2] - c[0]);
    sum += 0.5 * n.norm();
    cumulativeArea[static_cast<std::size_t>(t)] = sum;
    faceNormal[static_cast<std::size_t>(t)] = n.normalized();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e1 = (c[(k + 1) % 3] - c[k]).normalized();
      const Eigen::Vector3d e2 = (c[(k + 2) % 3] - c[k]).normalized();
      cornerAngle[static_cast<std::size_t>(t)][k] = std::acos(std::clamp(e1.dot(e2), -1.0, 1.0));
      around[static_cast<std::size_t>(F(t, k))].push_back(static_cast<int>(t));
    }
  }
  // Angle-weighted normals per triangle corner, averaged only over the triangles at the vertex
  // that meet this one at less than 45 degrees: smooth on smooth surfaces, sharp at creases
  // (edges between CAD faces, folds of a mesh).
  const double cosCrease = std::cos(M_PI / 4);
  cornerNormals.resize(static_cast<std::size_t>(nt));
  for (Eigen::Index t = 0; t < nt; ++t) {
    const Eigen::Vector3d& nt0 = faceNormal[static_cast<std::size_t>(t)];
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      for (int o : around[static_cast<std::size_t>(F(t, k))]) {
        const Eigen::Vector3d& no = faceNormal[static_cast<std::size_t>(o)];
        if (no.dot(nt0) < cosCrease) continue;
        int corner = 0;
        while (F(o, corner) != F(t, k)) ++corner;
        n += cornerAngle[static_cast<std::size_t>(o)][corner] * no;
      }
      cornerNormals[static_cast<std::size_t>(t)][k] =
          n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : nt0;
    }
  }
  area = sum;
  diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  index.build(V, F);
  border = MeshBorder(F);
}

Eigen::Vector3d Surface::Impl::meshNormal(const ClosestPoint& c) const {
  const auto& corner = cornerNormals[static_cast<std::size_t>(c.triangle)];
  const Eigen::Vector3d n = c.bary[0] * corner[0] + c.bary[1] * corner[1] + c.bary[2] * corner[2];
  if (n.norm() < 1e-6 || n.dot(c.normal) <= 0.0) return c.normal;
  return n.normalized();
}

namespace {

// min |S(u,v) - p|^2 over the parameter box by Gauss-Newton with an active set on the box
// bounds (also the closest point on the border of a face, where no normal projection exists and
// OCCT's locate-extremum does not converge), from (u, v). Returns false on a singular metric;
// `converged` (if given) is false when 50 iterations did not converge (u, v: the best so far).
bool minimizeInBox(const GeomAdaptor_Surface& S, const gp_Pnt& p, double u0, double u1, double v0,
                   double v1, double& u, double& v, bool* converged = nullptr) {
  if (converged) *converged = true;
  auto dist2 = [&](double a, double b) { return S.Value(a, b).SquareDistance(p); };
  double d2 = dist2(u, v);
  const double tolU = 1e-12 * (u1 - u0 + 1.0), tolV = 1e-12 * (v1 - v0 + 1.0);
  for (int it = 0; it < 50; ++it) {
    gp_Pnt P;
    gp_Vec Su, Sv;
    S.D1(u, v, P, Su, Sv);
    const gp_Vec r(p, P);
    const double gu = Su.Dot(r), gv = Sv.Dot(r);
    const double huu = Su.Dot(Su), huv = Su.Dot(Sv), hvv = Sv.Dot(Sv);
    // A coordinate at a bound whose descent direction leaves the box stays there.
    const bool fixU = (u <= u0 && gu > 0) || (u >= u1 && gu < 0);
    const bool fixV = (v <= v0 && gv > 0) || (v >= v1 && gv < 0);
    double du = 0, dv = 0;
    if (!fixU && !fixV) {
      const double det = huu * hvv - huv * huv;
      if (!(det > 1e-300)) return false;
      du = -(hvv * gu - huv * gv) / det;
      dv = -(huu * gv - huv * gu) / det;
    } else if (!fixU) {
      if (!(huu > 0)) return false;
      du = -gu / huu;
    } else if (!fixV) {
      if (!(hvv > 0)) return false;
      dv = -gv / hvv;
    }
    // Halve the step until the distance decreases.
    double step = 1.0, nu = u, nv = v, nd2 = d2;
    for (int k = 0; k < 30; ++k, step *= 0.5) {
      nu = std::clamp(u + step * du, u0, u1);
      nv = std::clamp(v + step * dv, v0, v1);
      nd2 = dist2(nu, nv);
      if (nd2 <= d2) break;
    }
    if (nd2 > d2) return true;  // no descent left: converged
    const bool small = std::abs(nu - u) < tolU && std::abs(nv - v) < tolV;
    u = nu;
    v = nv;
    d2 = nd2;
    if (small) return true;
  }
  if (converged) *converged = false;
  return true;
}

}  // namespace

void Surface::Impl::refine(const Eigen::Vector3d& p, ClosestPoint& c) const {
  const ExactFace& f = faces[static_cast<std::size_t>(faceOfTriangle[c.triangle])];
  if (f.surface.IsNull()) return;
  const auto& uv = triangleUV[static_cast<std::size_t>(c.triangle)];
  const double u = c.bary[0] * uv[0] + c.bary[1] * uv[2] + c.bary[2] * uv[4];
  const double v = c.bary[0] * uv[1] + c.bary[1] * uv[3] + c.bary[2] * uv[5];
  // A local adaptor per query: adaptors cache B-spline spans and must not be shared by threads.
  GeomAdaptor_Surface adaptor(f.surface, f.u0, f.u1, f.v0, f.v1);
  const gp_Pnt gp(p.x(), p.y(), p.z());
  const double uStart = std::clamp(u, f.u0, f.u1), vStart = std::clamp(v, f.v0, f.v1);
  // The mesh lies within `deflection` of the surface, so the exact closest distance is at most
  // mesh distance + deflection; a larger one is a wrong local minimum. (Requiring it to be
  // strictly closer than the mesh would refuse correct answers for points between the
  // tessellation and the surface.)
  const double maxDistance = c.distance + 2.0 * deflection + 1e-9 * diagonal;
  auto accept = [&](double pu, double pv) {
    const gp_Pnt q = adaptor.Value(pu, pv);
    const double d = q.Distance(gp);
    if (!(d <= maxDistance)) return false;
    if (f.classifier && f.classifier->Perform(gp_Pnt2d(pu, pv)) == TopAbs_OUT) return false;
    c.point = Eigen::Vector3d(q.X(), q.Y(), q.Z());
    c.distance = d;
    GeomLProp_SLProps props(f.surface, pu, pv, 1, Precision::Confusion());
    if (props.IsNormalDefined()) {
      gp_Dir n = props.Normal();
      if (f.reversed) n.Reverse();
      c.normal = Eigen::Vector3d(n.X(), n.Y(), n.Z());
    }
    return true;
  };
  // The box minimizer from the mesh guess: the mesh lies within `deflection` of the surface, so
  // the guess is next to the foot point and the descent converges in a few steps (Gauss-Newton
  // converges the faster the nearer p is). Where it does not converge or lands farther than the
  // mesh allows, OCCT's Newton on the normal-projection condition from the mesh guess, and the
  // box minimizer from there gets the last word if it is closer (it can land on a farther
  // extremum). The box minimizer alone takes about 30% less time per closest point (the update
  // of an 80k-vertex web's proximity term: 0.17 -> 0.12 s on 2 cores, measured). Where the mesh
  // guess lies in another basin than OCCT's Newton would reach, the result may differ from the
  // former order's, by at most the 2·deflection the acceptance allows.
  double bu = uStart, bv = vStart;
  bool converged = false;
  if (minimizeInBox(adaptor, gp, f.u0, f.u1, f.v0, f.v1, bu, bv, &converged) && converged &&
      accept(bu, bv))
    return;
  Extrema_GenLocateExtPS ext(adaptor);
  ext.Perform(gp, uStart, vStart, /*isDistanceCriteria=*/Standard_False);
  double nu = 0, nv = 0;
  bool found = false;
  if (ext.IsDone()) {
    ext.Point().Parameter(nu, nv);
    found = accept(nu, nv);
  }
  bu = found ? nu : uStart;
  bv = found ? nv : vStart;
  if (minimizeInBox(adaptor, gp, f.u0, f.u1, f.v0, f.v1, bu, bv)) {
    const double db = adaptor.Value(bu, bv).Distance(gp);
    if (!found || db < c.distance - 1e-12 * diagonal) accept(bu, bv);
  }
}

Surface::Surface() : impl_(std::make_unique<Impl>()) {}
Surface::~Surface() = default;
Surface::Surface(Surface&&) noexcept = default;
Surface& Surface::operator=(Surface&&) noexcept = default;

Surface Surface::fromMesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  Surface s;
  s.impl_->F = validatedTriangles(V, F);
  s.impl_->V = V;
  s.impl_->finalize();
  return s;
}

Surface Surface::fromShape(const TopoDS_Shape& shape, double deflection, bool refineExact) {
  if (!(deflection > 0.0) || !std::isfinite(deflection))
    throw std::invalid_argument("Surface::fromShape: deflection must be positive, got " +
                                std::to_string(deflection));
  if (shape.IsNull()) throw std::invalid_argument("Surface::fromShape: null shape");
  BRepMesh_IncrementalMesh mesher(shape, deflection, Standard_False, 0.5, Standard_True);

  Surface s;
  Impl& m = *s.impl_;
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> tris;
  TopTools_IndexedMapOfShape faceMap;
  TopExp::MapShapes(shape, TopAbs_FACE, faceMap);
  if (faceMap.IsEmpty()) throw std::invalid_argument("Surface::fromShape: shape has no faces");
  int untriangulated = 0;
  double maxEdgeTolerance = 0.0;
  for (int fi = 1; fi <= faceMap.Extent(); ++fi) {
    // Map members carry the orientation of their first occurrence in the shape.
    const TopoDS_Face face = TopoDS::Face(faceMap(fi));
    TopLoc_Location loc;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
    if (tri.IsNull() || tri->NbTriangles() == 0) {
      ++untriangulated;
      continue;
    }
    for (TopExp_Explorer e(face, TopAbs_EDGE); e.More(); e.Next())
      maxEdgeTolerance =
          std::max(maxEdgeTolerance, BRep_Tool::Tolerance(TopoDS::Edge(e.Current())));
    ExactFace ef;
    ef.face = face;
    ef.reversed = face.Orientation() == TopAbs_REVERSED;
    if (refineExact) {
      ef.surface = BRep_Tool::Surface(face);
      BRepTools::UVBounds(face, ef.u0, ef.u1, ef.v0, ef.v1);
      ef.classifier = std::make_unique<BRepTopAdaptor_FClass2d>(face, Precision::PConfusion());
    }
    const int faceIndex = static_cast<int>(m.faces.size());
    m.faces.push_back(std::move(ef));
    const gp_Trsf trsf = loc.Transformation();
    const int base = static_cast<int>(points.size());
    std::vector<std::array<double, 2>> uvNodes;
    for (int i = 1; i <= tri->NbNodes(); ++i) {
      const gp_Pnt q = tri->Node(i).Transformed(trsf);
      points.emplace_back(q.X(), q.Y(), q.Z());
      if (tri->HasUVNodes()) {
        const gp_Pnt2d t = tri->UVNode(i);
        uvNodes.push_back({t.X(), t.Y()});
      }
    }
    for (int t = 1; t <= tri->NbTriangles(); ++t) {
      int n[3];
      tri->Triangle(t).Get(n[0], n[1], n[2]);
      if (m.faces.back().reversed) std::swap(n[1], n[2]);
      tris.push_back({base + n[0] - 1, base + n[1] - 1, base + n[2] - 1});
      m.faceOfTriangle.push_back(faceIndex);
      std::array<double, 6> uv{};
      if (!uvNodes.empty())
        for (int k = 0; k < 3; ++k) {
          uv[2 * k] = uvNodes[n[k] - 1][0];
          uv[2 * k + 1] = uvNodes[n[k] - 1][1];
        }
      m.triangleUV.push_back(uv);
    }
  }
  if (tris.empty())
    throw std::invalid_argument("Surface::fromShape: BRepMesh produced no triangles (" +
                                std::to_string(untriangulated) + " faces failed)");

  // Faces sewn along edges carry separate copies of the edge nodes: merge coincident vertices
  // so that shared edges are interior (boundaryLoops, vertex normals).
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const auto& q : points) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const double diag = (hi - lo).norm();
  const double tol = std::max(1e-7 * diag, std::min(maxEdgeTolerance, 0.1 * deflection));
  std::vector<int> remap(points.size());
  std::vector<Eigen::Vector3d> merged;
  {
    struct CellHash {
      std::size_t operator()(const std::array<long long, 3>& c) const {
        return static_cast<std::size_t>(c[0] * 73856093LL ^ c[1] * 19349663LL ^ c[2] * 83492791LL);
      }
    };
    std::unordered_map<std::array<long long, 3>, std::vector<int>, CellHash> grid;
    auto cellOf = [&](const Eigen::Vector3d& q) {
      return std::array<long long, 3>{static_cast<long long>(std::floor((q.x() - lo.x()) / tol)),
                                      static_cast<long long>(std::floor((q.y() - lo.y()) / tol)),
                                      static_cast<long long>(std::floor((q.z() - lo.z()) / tol))};
    };
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto c = cellOf(points[i]);
      int found = -1;
      for (int dx = -1; dx <= 1 && found < 0; ++dx)
        for (int dy = -1; dy <= 1 && found < 0; ++dy)
          for (int dz = -1; dz <= 1 && found < 0; ++dz) {
            auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (int j : it->second)
              if ((merged[static_cast<std::size_t>(j)] - points[i]).norm() <= tol) {
                found = j;
                break;
              }
          }
      if (found < 0) {
        found = static_cast<int>(merged.size());
        merged.push_back(points[i]);
        grid[c].push_back(found);
      }
      remap[i] = found;
    }
  }
  m.V.resize(static_cast<Eigen::Index>(merged.size()), 3);
  for (std::size_t i = 0; i < merged.size(); ++i)
    m.V.row(static_cast<Eigen::Index>(i)) = merged[i].transpose();
  // Keep triangles that stay non-degenerate after merging, with their face and UVs.
  std::vector<int> keptFace;
  std::vector<std::array<double, 6>> keptUV;
  std::vector<std::array<int, 3>> keptTris;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const std::array<int, 3> r = {remap[static_cast<std::size_t>(tris[t][0])],
                                  remap[static_cast<std::size_t>(tris[t][1])],
                                  remap[static_cast<std::size_t>(tris[t][2])]};
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) continue;
    const Eigen::Vector3d a = m.V.row(r[0]), b = m.V.row(r[1]), c = m.V.row(r[2]);
    if (!((b - a).cross(c - a).norm() > 1e-20 * diag * diag)) continue;
    keptTris.push_back(r);
    keptFace.push_back(m.faceOfTriangle[t]);
    keptUV.push_back(m.triangleUV[t]);
  }
  if (keptTris.empty())
    throw std::invalid_argument(
        "Surface::fromShape: the tessellation has no non-degenerate triangle");
  m.F.resize(static_cast<Eigen::Index>(keptTris.size()), 3);
  for (std::size_t t = 0; t < keptTris.size(); ++t)
    m.F.row(static_cast<Eigen::Index>(t)) << keptTris[t][0], keptTris[t][1], keptTris[t][2];
  m.faceOfTriangle = std::move(keptFace);
  m.triangleUV = std::move(keptUV);
  m.deflection = deflection;
  m.exact = refineExact;
  if (!refineExact) {
    m.faces.clear();
    m.faceOfTriangle.clear();
    m.triangleUV.clear();
  }
  m.finalize();
  return s;
}

const Eigen::MatrixX3d& Surface::vertices() const { return impl_->V; }
const Eigen::MatrixX3i& Surface::triangles() const { return impl_->F; }
double Surface::area() const { return impl_->area; }
double Surface::bboxDiagonal() const { return impl_->diagonal; }
bool Surface::isExact() const { return impl_->exact; }

ClosestPoint Surface::closest(const Eigen::Vector3d& p) const {
  ClosestPoint c = impl_->index.closest(p);
  c.normal = impl_->meshNormal(c);
  // Of the mesh point (on an exact surface the refined point lies near it, within the
  // triangulation's deflection of its border where it is on the border).
  if (const auto on = impl_->border.locate(c.triangle, c.bary)) {
    c.onBorder = true;
    const Impl& m = *impl_;
    auto at = [&](int v) -> Eigen::Vector3d { return m.V.row(v).transpose(); };
    if (on->first != on->second) {
      c.borderTangent = (at(on->second) - at(on->first)).normalized();
    } else if (const auto nb = m.border.neighbours(on->first); nb[0] >= 0) {
      // A vertex: smooth where its two border edges turn by less than 30 degrees.
      const Eigen::Vector3d in = (at(on->first) - at(nb[0])).normalized(),
                            out = (at(nb[1]) - at(on->first)).normalized();
      if (in.dot(out) > std::cos(M_PI / 6)) c.borderTangent = (in + out).normalized();
    }
  }
  if (impl_->exact) impl_->refine(p, c);
  return c;
}

std::optional<ClosestPoint> Surface::lineHit(const Eigen::Vector3d& p,
                                             const Eigen::Vector3d& d) const {
  std::optional<ClosestPoint> c = impl_->index.lineHit(p, d);
  if (c) c->normal = impl_->meshNormal(*c);
  return c;
}

std::vector<Eigen::Vector3d> Surface::sampleUniform(int n, unsigned seed) const {
  if (n < 0) throw std::invalid_argument("Surface::sampleUniform: negative sample count");
  const Impl& m = *impl_;
  std::mt19937 rng(seed);
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(n));
  for (auto& q : out) {
    const double a = uniform01(rng) * m.area;
    const auto it = std::upper_bound(m.cumulativeArea.begin(), m.cumulativeArea.end(), a);
    const Eigen::Index t = std::min<Eigen::Index>(it - m.cumulativeArea.begin(), m.F.rows() - 1);
    // Uniform in a triangle: b = 1 - sqrt(r1), c = sqrt(r1)·r2 (Osada et al. 2002).
    const double r1 = std::sqrt(uniform01(rng)), r2 = uniform01(rng);
    q = (1 - r1) * m.V.row(m.F(t, 0)).transpose() + r1 * (1 - r2) * m.V.row(m.F(t, 1)).transpose() +
        r1 * r2 * m.V.row(m.F(t, 2)).transpose();
  }
  if (m.exact) {  // onto the exact surface (the tessellation is within the deflection of it)
    tbb::parallel_for(std::size_t(0), out.size(),
                      [&](std::size_t i) { out[i] = closest(out[i]).point; });
  }
  return out;
}

std::vector<std::vector<Eigen::Vector3d>> Surface::boundaryLoops() const {
  const Impl& m = *impl_;
  // The border edges (of one triangle only, MeshBorder), directed as the triangles run.
  std::unordered_map<int, std::vector<int>> next;  // boundary edges a -> b as the triangles run
  std::vector<std::pair<int, int>> edges;
  for (Eigen::Index t = 0; t < m.F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(t, k), b = m.F(t, (k + 1) % 3);
      if (m.border.edgeOnBorder(static_cast<int>(t), (k + 2) % 3)) {
        next[a].push_back(static_cast<int>(edges.size()));
        edges.emplace_back(a, b);
      }
    }
  // Undirected incidence as a fallback for inconsistently oriented meshes.
  std::unordered_map<int, std::vector<int>> incident;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    incident[edges[e].first].push_back(static_cast<int>(e));
    incident[edges[e].second].push_back(static_cast<int>(e));
  }
  std::vector<char> used(edges.size(), 0);
  std::vector<std::vector<Eigen::Vector3d>> loops;
  std::vector<double> lengths;
  for (std::size_t start = 0; start < edges.size(); ++start) {
    if (used[start]) continue;
    used[start] = 1;
    const int first = edges[start].first;
    int cur = edges[start].second;
    std::vector<int> ids = {first};
    while (cur != first) {
      ids.push_back(cur);
      int pick = -1;
      for (int e : next[cur])
        if (!used[static_cast<std::size_t>(e)]) {
          pick = e;
          break;
        }
      if (pick < 0)
        for (int e : incident[cur])
          if (!used[static_cast<std::size_t>(e)]) {
            pick = e;
            break;
          }
      if (pick < 0) break;  // open chain (non-manifold boundary): keep what was found
      used[static_cast<std::size_t>(pick)] = 1;
      const auto& ed = edges[static_cast<std::size_t>(pick)];
      cur = ed.first == cur ? ed.second : ed.first;
    }
    if (ids.size() < 3) continue;
    std::vector<Eigen::Vector3d> loop;
    loop.reserve(ids.size());
    double len = 0.0;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      loop.emplace_back(m.V.row(ids[i]).transpose());
      if (i > 0) len += (loop[i] - loop[i - 1]).norm();
    }
    len += (loop.back() - loop.front()).norm();
    loops.push_back(std::move(loop));
    lengths.push_back(len);
  }
  // Longest first: the outer boundary of a surface with holes.
  std::vector<std::size_t> order(loops.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return lengths[a] > lengths[b]; });
  std::vector<std::vector<Eigen::Vector3d>> sorted;
  for (std::size_t i : order) sorted.push_back(std::move(loops[i]));
  return sorted;
}

}  // namespace hexweb::reference
