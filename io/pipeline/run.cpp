#include "io/pipeline/run.h"

#include <tbb/task_arena.h>

#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "io/cad/export.h"
#include "io/curve_file.h"
#include "io/output_dir.h"
#include "io/planar_file.h"
#include "io/reference_io.h"
#include "io/report.h"
#include "io/report_html.h"
#include "io/web_io.h"
#include "kernel/lattice/footprint.h"
#include "kernel/lattice/multilevel.h"
#include "kernel/lattice/plane_fit.h"
#include "kernel/planar/plane_web.h"
#include "kernel/reference/rigid_fit.h"
#include "kernel/terms/boundary.h"
#include "kernel/terms/circular.h"
#include "kernel/terms/congruent.h"
#include "kernel/terms/fairing.h"
#include "kernel/terms/geodesic.h"
#include "kernel/terms/local_planar.h"
#include "kernel/terms/planar.h"
#include "kernel/terms/proximity.h"

namespace hexweb::pipeline {

namespace {

// Block-Jacobi CG iterations before the small coarsest level moves on to vertex-decoupled
// steps (solveLevel).
constexpr int kCoarsestJacobiMaxIterations = 100;

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string jobName(const io::JobSpec& job) { return job.file.filename().string(); }

[[noreturn]] void inputError(const io::JobSpec& job, const std::string& field,
                             const std::string& what) {
  throw io::InputError(jobName(job) + ": " + field + ": " + what);
}

// Points that define the plane and outline of the domain: the boundary curve if any, else the
// reference surface.
std::vector<Eigen::Vector3d> framePoints(const LoadedJob& lj) {
  if (lj.boundary) return lj.boundary->points();
  std::vector<Eigen::Vector3d> pts;
  const auto& V = lj.surface->vertices();
  for (Eigen::Index v = 0; v < V.rows(); ++v) pts.push_back(V.row(v).transpose());
  return pts;
}

std::vector<std::vector<Eigen::Vector2d>> outlineIn(const LoadedJob& lj,
                                                    const lattice::PlaneFrame& f) {
  std::vector<std::vector<Eigen::Vector2d>> loops;
  auto add = [&](const std::vector<Eigen::Vector3d>& pts) {
    std::vector<Eigen::Vector2d> loop;
    for (const auto& p : pts) loop.push_back(f.toPlane(p));
    loops.push_back(std::move(loop));
  };
  if (lj.boundary) {
    add(lj.boundary->points());
  } else {
    for (const auto& loop : lj.surface->boundaryLoops()) add(loop);
  }
  return loops;
}

// Flat lattice of a fixed domain, centred on the outline's centroid and sized to its extent.
lattice::Web flatDomain(const LoadedJob& lj, const lattice::Lattice& L,
                        const lattice::PlaneFrame& f, double spacing) {
  lattice::Web web;
  web.lattice = L;
  std::vector<Eigen::Vector2d> q;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : L.ijs()) {
    q.push_back(lattice::latticePoint(p, 1.0));
    c += q.back();
  }
  c /= static_cast<double>(q.size());
  double h = spacing;
  if (!(h > 0.0)) {
    // Fit: the lattice's radius matches the outline's radius around its centroid.
    double rl = 0.0, ro = 0.0;
    for (const auto& p : q) rl = std::max(rl, (p - c).norm());
    const auto loops = outlineIn(lj, f);
    Eigen::Vector2d oc = Eigen::Vector2d::Zero();
    int n = 0;
    for (const auto& loop : loops)
      for (const auto& p : loop) oc += p, ++n;
    oc /= std::max(n, 1);
    for (const auto& loop : loops)
      for (const auto& p : loop) ro = std::max(ro, (p - oc).norm());
    h = rl > 0.0 ? ro / rl : 1.0;
    c -= oc / h;
  }
  web.V.resize(L.numVertices(), 3);
  for (int v = 0; v < L.numVertices(); ++v) web.V.row(v) = f.fromPlane(h * (q[v] - c)).transpose();
  return web;
}

// indexScale: polyline index c of L is index indexScale·c of the job's lattice (coarse levels).
std::vector<const lattice::Polyline*> selected(const lattice::Lattice& L, int family, int every,
                                               int offset, size_t minVertices, int indexScale = 1) {
  std::vector<const lattice::Polyline*> out;
  for (const auto& pl : L.polylines(family))
    if (lattice::selectsIndex(pl.index * indexScale, every, offset) &&
        pl.vertices.size() >= minVertices)
      out.push_back(&pl);
  return out;
}

terms::PlaneKind planeKind(const std::string& p) {
  return p == "horizontal" ? terms::PlaneKind::Horizontal
         : p == "vertical" ? terms::PlaneKind::Vertical
                           : terms::PlaneKind::Free;
}

// A term with one auxiliary fit (plane, circle) per polyline it was given.
template <class TermT>
struct FitOwner {
  int family;
  std::vector<const lattice::Polyline*> polylines;
  const TermT* term;
};

// Copies each owner's fits into web.info: store(term, k, info of the k-th polyline). The
// owners' polyline pointers point into L, whose polylines are web.info's.
template <class TermT, class Store>
void storeFits(const std::vector<FitOwner<TermT>>& owners, const lattice::Lattice& L,
               lattice::Web& web, Store store) {
  for (const auto& o : owners) {
    const auto& pls = L.polylines(o.family);
    for (size_t k = 0; k < o.polylines.size(); ++k)
      store(*o.term, static_cast<int>(k),
            web.info[o.family - 1][static_cast<size_t>(o.polylines[k] - pls.data())]);
  }
}

bool meetsTargets(const analysis::QualityReport& q,
                  const std::vector<std::pair<std::string, double>>& targets) {
  for (const auto& [name, limit] : targets)
    for (const analysis::Figure* f : q.figures())
      if (f->name == name && f->applies() && *f->relative() > limit) return false;
  return true;
}

// A cylinder lattice (j periodic, L1 closed) laid onto a reference of cylinder topology: the
// axis runs through the centroids of its two boundary loops; vertex (i,j) starts at height
// i/(rows-1) along it, at angle 2π(j + i/2)/around (the half step per row keeps the
// triangles regular), and is moved to where the line through the axis at its height and angle
// meets the wall on that side (the closest point where it misses).
lattice::Web cylinderWeb(const LoadedJob& lj) {
  const io::JobSpec& job = lj.job;
  if (!lj.surface) inputError(job, "lattice.domain", "'cylinder' needs reference.surface");
  const auto loops = lj.surface->boundaryLoops();
  if (loops.size() != 2)
    inputError(job, "lattice.domain",
               "'cylinder' needs a reference of cylinder topology (two boundary loops), " +
                   job.reference.surface.filename().string() + " has " +
                   std::to_string(loops.size()));
  auto centroid = [](const std::vector<Eigen::Vector3d>& pts) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : pts) c += p;
    return Eigen::Vector3d(c / static_cast<double>(pts.size()));
  };
  Eigen::Vector3d c0 = centroid(loops[0]), c1 = centroid(loops[1]);
  if (c0.z() > c1.z()) std::swap(c0, c1);
  const Eigen::Vector3d axis = (c1 - c0).normalized();
  if (!axis.allFinite()) inputError(job, "reference.surface", "the two boundary loops coincide");
  const Eigen::Vector3d u = axis.unitOrthogonal(), w = axis.cross(u);
  double far = 0.0;
  const auto& SV = lj.surface->vertices();
  for (Eigen::Index v = 0; v < SV.rows(); ++v) {
    const Eigen::Vector3d d = SV.row(v).transpose() - c0;
    far = std::max(far, (d - d.dot(axis) * axis).norm());
  }
  const int around = job.lattice.size[0], rows = job.lattice.size[1];
  lattice::Web web;
  web.lattice = lattice::Lattice::cylinder(around, rows);
  web.V.resize(web.lattice.numVertices(), 3);
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    const lattice::IJ p = web.lattice.ij(v);
    const double t = rows > 1 ? static_cast<double>(p.i) / (rows - 1) : 0.5;
    const double a = 2.0 * M_PI * (p.j + 0.5 * p.i) / around;
    const Eigen::Vector3d onAxis = c0 + t * (c1 - c0);
    const Eigen::Vector3d dir = std::cos(a) * u + std::sin(a) * w;
    // The wall nearest to a point far out on the line through the axis at this height and
    // angle: the vertex keeps its height (the closest point from far out would slide a waisted
    // tower's vertices onto its widest rim). Where the line misses that side (a gap in the
    // mesh), the closest point.
    const Eigen::Vector3d out = onAxis + 3.0 * far * dir;
    const auto hit = lj.surface->lineHit(out, dir);
    web.V.row(v) =
        (hit && (hit->point - onAxis).dot(dir) > 0.0 ? hit->point : lj.surface->closest(out).point)
            .transpose();
  }
  return web;
}

// An evolution's start (paper Fig. 15): ring i of the cylinder lattice is the base curve's copy
// at height fraction i/(rows-1) along the guides (reference::GuidedSweep), vertex (i,j) at its
// arc-length fraction (j + i/2)/around (the half step per row keeps the triangles regular).
lattice::Web sweepWeb(const LoadedJob& lj) {
  const int around = lj.job.lattice.size[0], rows = lj.job.lattice.size[1];
  lattice::Web web;
  web.lattice = lattice::Lattice::cylinder(around, rows);
  web.V.resize(web.lattice.numVertices(), 3);
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    const lattice::IJ p = web.lattice.ij(v);
    const double t = static_cast<double>(p.i) / (rows - 1);
    web.V.row(v) = lj.sweep->point((p.j + 0.5 * p.i) / around, t).transpose();
  }
  return web;
}

}  // namespace

namespace {

LoadedJob loadSpec(io::JobSpec spec, Clock::time_point t0) {
  LoadedJob lj;
  lj.job = std::move(spec);
  const io::JobSpec& job = lj.job;
  if (!job.reference.surface.empty())
    lj.surface = std::make_unique<reference::Surface>(
        io::readSurface(job.reference.surface, job.reference.meshTolerance));
  if (job.reference.boundaryIsSurfaceBoundary) {
    if (!lj.surface) inputError(job, "reference.boundary", "surface-boundary needs a surface");
    lj.boundary = std::make_unique<reference::BoundaryCurve>(io::surfaceBoundary(*lj.surface));
    if (lj.surface->boundaryLoops().size() > 1)
      lj.boundaryLoops = io::surfaceBoundaries(*lj.surface);
  } else if (!job.reference.boundaryFile.empty()) {
    lj.boundary =
        std::make_unique<reference::BoundaryCurve>(io::readBoundary(job.reference.boundaryFile));
  }
  if (job.reference.evolution()) {
    lj.boundary = std::make_unique<reference::BoundaryCurve>(io::readBoundary(job.reference.base));
    std::vector<reference::BoundaryCurve> guides;
    for (const auto& g : job.reference.guides) guides.push_back(io::readBoundary(g));
    std::vector<const reference::BoundaryCurve*> ptrs;
    for (const auto& g : guides) ptrs.push_back(&g);
    try {
      lj.sweep = std::make_unique<reference::GuidedSweep>(*lj.boundary, ptrs);
    } catch (const reference::GuideError& e) {
      const bool base = e.guide < 0;
      const auto& file = base ? job.reference.base : job.reference.guides[e.guide];
      inputError(job, base ? "reference.base" : "reference.guides[" + std::to_string(e.guide) + "]",
                 file.filename().string() + ": " + e.what());
    }
    for (size_t k = 0; k < guides.size(); ++k)
      lj.guides.emplace_back(lj.sweep->guidePart(k), false);
    if (lj.job.lattice.size[1] == 0) {
      lj.job.lattice.size[1] = lj.sweep->rowsFor(lj.job.lattice.size[0]);
      lj.job.chosenDefaults.push_back(
          "lattice.size rows: " + std::to_string(lj.job.lattice.size[1]) +
          " (near-equilateral triangles up to the height every guide reaches, " +
          std::to_string(lj.sweep->height()) + ")");
    }
  }
  // Master curves of congruent properties; a bad curve file names the job's field too.
  lj.congruenceCurves.resize(job.properties.size());
  for (size_t k = 0; k < job.properties.size(); ++k) {
    const auto& p = job.properties[k];
    if (p.property != "congruent" || p.curveEachOther) continue;
    try {
      lj.congruenceCurves[k] =
          std::make_shared<const reference::BoundaryCurve>(io::readMasterCurve(p.curveFile));
    } catch (const io::InputError& e) {
      inputError(job, "properties[" + std::to_string(k) + "].curve", e.what());
    }
  }
  lj.loadSeconds = since(t0);
  return lj;
}

}  // namespace

void prepareProcess() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
#endif
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
}

LoadedJob loadJob(const std::filesystem::path& jobFile) {
  const auto t0 = Clock::now();
  return loadSpec(io::readJob(jobFile), t0);
}

LoadedJob loadJobText(const std::string& text, const std::filesystem::path& origin) {
  const auto t0 = Clock::now();
  return loadSpec(io::parseJob(text, origin), t0);
}

void assignProperties(const io::JobSpec& job, lattice::Web& web, int indexScale) {
  web.resetInfo();
  for (const auto& p : job.properties) {
    const auto& pls = web.lattice.polylines(p.family);
    for (size_t k = 0; k < pls.size(); ++k)
      if (lattice::selectsIndex(pls[k].index * indexScale, p.every, p.offset)) {
        auto& props = web.info[p.family - 1][k].properties;
        if (std::find(props.begin(), props.end(), p.property) == props.end())
          props.push_back(p.property);
      }
  }
}

lattice::Web initialWeb(const LoadedJob& lj) {
  const io::JobSpec& job = lj.job;
  const std::string& domain = job.lattice.domain;
  lattice::Web web;
  web.units = job.units;
  if (job.init.method == "file") {
    web = io::readWeb(job.init.file);
    web.units = job.units;
  } else if (job.init.method == "sweep") {
    web = sweepWeb(lj);
    web.units = job.units;
  } else if (job.init.method == "planar-web") {
    // A sampled continuous planar web (hexweb-planar/1): exactly planar polylines to start from.
    const io::PlanarFile pf = io::readPlanarFile(job.init.file);
    web = planar::sampleWeb(pf.planes, pf.domain, pf.h);
    web.units = job.units;
  } else {
    const lattice::PlaneFrame frame = lattice::fitFrame(framePoints(lj));
    if (domain == "footprint") {
      lattice::Footprint fp;
      try {
        fp = lattice::footprintLattice(outlineIn(lj, frame), job.lattice.vertices, job.lattice.edge,
                                       job.lattice.margin);
      } catch (const std::invalid_argument& e) {
        // A reference of cylinder topology (two rims) has no footprint: say what to use.
        const bool tube = lj.surface && !lj.boundary && lj.surface->boundaryLoops().size() == 2;
        inputError(job, "lattice",
                   std::string(e.what()) +
                       (tube ? "; " + job.reference.surface.filename().string() +
                                   " has two boundary loops (a tube): a tube-shaped reference "
                                   "needs \"domain\": \"cylinder\""
                             : ""));
      }
      web.lattice = fp.lattice;
      web.V.resize(fp.lattice.numVertices(), 3);
      for (int v = 0; v < fp.lattice.numVertices(); ++v)
        web.V.row(v) = frame.fromPlane(fp.planar[v]).transpose();
    } else if (domain == "cylinder") {
      web = cylinderWeb(lj);
    } else {
      const auto& s = job.lattice.size;
      lattice::Lattice L = domain == "parallelogram" ? lattice::Lattice::parallelogram(s[0], s[1])
                           : domain == "hexagon"     ? lattice::Lattice::hexagon(s[0])
                                                     : lattice::Lattice::triangle(s[0]);
      web = flatDomain(lj, L, frame, job.lattice.spacing);
    }
    const bool closest = job.init.method == "closest";
    if ((closest || job.init.method == "project") && domain != "cylinder") {
      if (!lj.surface)
        inputError(job, "init.method", "'" + job.init.method + "' needs reference.surface");
      // project: along the normal of the lattice's plane, so that the web covers the whole
      // surface (a trivial planar web: a parallel projection of the flat lattice, paper Sec. 2).
      // closest: each lattice point to its closest point of the reference, which is not a
      // projection along one direction or from one point (a non-trivial start).
      for (int v = 0; v < web.V.rows(); ++v) {
        const Eigen::Vector3d p = web.V.row(v).transpose();
        const auto hit = lj.surface->lineHit(p, frame.e3);
        if (hit) {
          const Eigen::Vector3d q = closest ? lj.surface->closest(p).point : hit->point;
          web.V.row(v) = q.transpose();
        } else {
          // Past the reference's border (a lattice margin): level with the closest point
          // there, at the lattice point's place in the plane, so that the margin does not
          // collapse onto the border.
          const Eigen::Vector3d c = lj.surface->closest(p).point;
          web.V.row(v) = (p + frame.e3.dot(c - p) * frame.e3).transpose();
        }
      }
    }
    web.units = job.units;
  }
  if (web.lattice.numInterior() == 0)
    inputError(job, "lattice",
               "the lattice has no interior vertex (" + std::to_string(web.lattice.numVertices()) +
                   " vertices)");
  if (!web.V.allFinite()) inputError(job, "init", "initial positions are not finite");
  assignProperties(job, web);
  return web;
}

analysis::QualityRequest qualityRequest(const LoadedJob& lj) {
  analysis::QualityRequest q;
  for (const auto& f : lj.job.fairing)
    for (int r : f.families) q.fairingOrders[r - 1].push_back(f.order);
  q.surface = lj.surface.get();
  q.boundary = lj.boundary.get();
  q.boundaryOnWeb = lj.job.boundary.enabled && lj.job.boundary.mode == "on-web";
  for (const auto& c : lj.boundaryLoops) q.boundaryCurves.push_back(&c);
  q.boundaryNearestLoop = lj.job.reference.evolution();
  for (const auto& g : lj.guides) q.guides.push_back(&g);
  q.proximityReferenceToWeb =
      lj.job.proximity.enabled && lj.job.proximity.mode == "reference-to-web";
  for (size_t k = 0; k < lj.job.properties.size(); ++k) {
    const auto& p = lj.job.properties[k];
    if (p.property == "congruent")
      q.congruence.push_back(
          {p.family, p.every, p.offset,
           k < lj.congruenceCurves.size() ? lj.congruenceCurves[k].get() : nullptr});
  }
  return q;
}

analysis::DofCount dofOf(const io::JobSpec& job, const lattice::Lattice& L) {
  std::vector<analysis::PropertyRequest> props;
  for (const auto& p : job.properties)
    props.push_back({p.family, p.property, p.every, p.offset, p.form, p.curveEachOther});
  return analysis::countDof(L, props);
}

namespace {

// The same request without the reference and the boundary: no proximity and boundary figures,
// which need closest points of many samples.
analysis::QualityRequest withoutDistances(analysis::QualityRequest q) {
  q.surface = nullptr;
  q.boundary = nullptr;
  q.boundaryCurves.clear();
  return q;
}

size_t minVerticesFor(const std::string& property) {
  return property == "horizontal"                         ? 2
         : property == "circular" || property == "planar" ? 4
         : property == "congruent"                        ? reference::kCongruentMinVertices
                                                          : 3;  // geodesic
}

// Every property selects polylines it can apply to on the job's lattice (io::InputError if not).
void checkSelections(const io::JobSpec& job, const lattice::Lattice& L) {
  for (size_t k = 0; k < job.properties.size(); ++k) {
    const auto& p = job.properties[k];
    const std::string field = "properties[" + std::to_string(k) + "]";
    const size_t minVertices = minVerticesFor(p.property);
    const auto pls = selected(L, p.family, p.every, p.offset, minVertices);
    if (pls.empty())
      inputError(job, field,
                 "selects no polyline with at least " + std::to_string(minVertices) +
                     " vertices on this lattice");
    if (p.property == "geodesic" &&
        std::none_of(pls.begin(), pls.end(), [&](const lattice::Polyline* pl) {
          return std::any_of(pl->vertices.begin(), pl->vertices.end(),
                             [&](int v) { return L.isInterior(v); });
        }))
      inputError(job, field, "the selected polylines have no interior vertex");
    if (p.property == "congruent" && p.curveEachOther && pls.size() < 2)
      inputError(job, field,
                 "\"curve\": \"each-other\" needs at least 2 selected polylines (of at least 3 "
                 "vertices), this lattice has " +
                     std::to_string(pls.size()));
  }
}

// The default stopping rule (solver.stop "figures"): the solve ends when the figures stop
// improving, not at an iteration count. After every accepted iteration the figures of what the
// job asks for (κg, planarity, circularity, proximity, boundary, guides, congruence; relative) are
// measured. One
// still improves while the best of the last kStallPatience iterations is below (1 − kFigureGain)
// of the best before them and that best is above the figure's floor, a resolution no
// fabrication sees and at least 5 times below the paper's tightest figure in Fig. 11: κg·D =
// 0.01 (a radius of 100 diagonals), 1e-5 of the diagonal for planarity and circularity (0.45 mm
// on a 45 m web), 2e-5 for distances, 1e-5 for congruence (the 1e-4 a congruent model is
// asked to meet, with margin). Fairness is not watched: it is the balance the weights set, not
// a goal. Once nothing improves, the solve stops.
constexpr int kStallPatience = 3;
constexpr double kFigureGain = 0.10;  // over kStallPatience iterations

class FigureStall {
 public:
  explicit FigureStall(int patience) : patience_(patience) {}
  bool enabled() const { return patience_ > 0; }
  // Records the figures of one iterate; true when none of them improves any more.
  bool push(const analysis::QualityReport& q) {
    if (!enabled()) return false;
    std::vector<double> f;
    for (const analysis::Figure* fig : watched(q))
      f.push_back(fig->applies() ? *fig->relative() : 0.0);
    history_.push_back(std::move(f));
    const size_t n = history_.size(), window = static_cast<size_t>(patience_);
    if (n <= window) return false;
    static constexpr double kFloor[] = {1e-2, 1e-5, 1e-5, 2e-5, 2e-5, 2e-5, 1e-5};
    for (size_t k = 0; k < history_.back().size(); ++k) {
      double before = std::numeric_limits<double>::infinity(), recent = before;
      for (size_t t = 0; t < n; ++t) {
        double& best = t + window < n ? before : recent;
        best = std::min(best, history_[t][k]);
      }
      if (before > kFloor[k] && recent < before * (1.0 - kFigureGain)) return false;
    }
    return true;
  }
  // Forgets the history (the steps changed: the exact finish).
  void restart() { history_.clear(); }
  std::string message() const {
    return "figures stopped improving (none by " + std::to_string(int(kFigureGain * 100)) +
           "% in " + std::to_string(patience_) + " iterations)";
  }

 private:
  static std::array<const analysis::Figure*, 7> watched(const analysis::QualityReport& q) {
    return {&q.kappaG,   &q.planarity, &q.circularity, &q.proximity,
            &q.boundary, &q.guides,    &q.congruence};
  }
  int patience_;
  std::vector<std::vector<double>> history_;  // per iterate, the watched figures
};

// One level of the solve: the job's terms on `web` (its lattice and positions), solved in place.
// indexScale: see selected(). With `final`, the fitted planes and circles go into web.info and
// the job's quality targets may stop the solve; `coarsest`: the first level of a nested
// iteration.
solve::Summary solveLevel(const LoadedJob& lj, lattice::Web& web, int indexScale, bool final,
                          bool coarsest, double timeLimitS, int maxIterations,
                          const RunControl& control) {
  const io::JobSpec& job = lj.job;
  const lattice::Lattice& L = web.lattice;
  // The figures the level's checks read (targets, the stopping rule), without the Fig. 4 test.
  analysis::QualityRequest qreq = qualityRequest(lj);
  qreq.measureTriviality = false;
  for (auto& c : qreq.congruence) c.indexScale = indexScale;  // as selected() and the tags
  const analysis::QualityRequest cheap = withoutDistances(qreq);
  // Scales and the shape figures; the distance figures (closest points of many samples) only
  // where a target check needs them.
  const analysis::QualityReport start = analysis::measureQuality(web, cheap);
  // The quality targets hold on every level, scaled to what prolongation makes of a coarse
  // figure: max κg about doubles (measured with the butterfly rule: Fig. 7/8's coarse level
  // ends at 0.022, the fine start has 0.045-0.05 from the fourth ring in; a smooth curve keeps
  // its κg, a kink's grows), differences of consecutive vertices halve at most, distances stay.
  std::vector<std::pair<std::string, double>> targets = job.solver.targets;
  if (!final)
    for (auto& [name, limit] : targets) {
      if (name == "max_kappa_g") limit *= 0.5;
      if (name == "fairness_ii" || name == "fairness_iii") limit *= 2.0;
    }
  // Already there (a good coarse solution carried to this level): no iteration; the planes and
  // circles the terms fit at construction are stored as they are.
  const bool atTargets = !targets.empty() && meetsTargets(start, targets) &&
                         meetsTargets(analysis::measureQuality(web, qreq), targets);
  const double scale = start.meanEdge > 0 ? start.meanEdge : 1.0;
  // The paper's weights (Fig. 11) are for a web scaled to bounding-box size 1. Distances stay in
  // job units here, so every term's energy carries D²; f_geod = Σ(Δω/e)² scales as 1/D² and so
  // gets the factor D⁴ to keep the weights' balance: its residual is Δω·D²/e.
  const double diag = start.bboxDiagonal > 0 ? start.bboxDiagonal : 1.0;
  const double geodesicEdge = scale / (diag * diag);

  solve::Problem problem(web.V);
  std::vector<FitOwner<terms::PlanarTerm>> planeOwners;
  std::vector<FitOwner<terms::CircularTerm>> circleOwners;
  // planar "form": "local" (f̃_planar, no auxiliary planes): their PCA planes go into web.info.
  std::vector<FitOwner<terms::LocalPlanarTerm>> localPlanarOwners;
  // All three families geodesic on every polyline: the simplified f_geod^all (Sec. 3.2).
  std::array<const io::PropertySpec*, 3> geodesicAll = {nullptr, nullptr, nullptr};
  for (const auto& p : job.properties)
    if (p.property == "geodesic" && p.every == 1) geodesicAll[p.family - 1] = &p;
  const bool useGeodesicAll = geodesicAll[0] && geodesicAll[1] && geodesicAll[2];
  if (useGeodesicAll) {
    auto term = std::make_unique<terms::GeodesicAllTerm>(L, geodesicEdge, "geodesic all");
    term->setNormalizedWeight(
        (geodesicAll[0]->weight + geodesicAll[1]->weight + geodesicAll[2]->weight) / 3.0);
    problem.addTerm(std::move(term));
  }
  for (size_t k = 0; k < job.properties.size(); ++k) {
    const auto& p = job.properties[k];
    const std::string label = p.property + " L" + std::to_string(p.family) +
                              (p.every > 1 ? " every " + std::to_string(p.every) : "");
    // The job's lattice was checked (checkSelections); a coarse level may select nothing
    // (every 2nd polyline, offset 1, keeps none of the even ones): the property waits.
    auto pls = selected(L, p.family, p.every, p.offset, minVerticesFor(p.property), indexScale);
    if (pls.empty()) continue;
    if (p.property == "geodesic") {
      if (useGeodesicAll) continue;
      auto term = std::make_unique<terms::GeodesicTerm>(L, p.family, pls, geodesicEdge, label);
      if (term->numBlocks() == 0) continue;
      term->setNormalizedWeight(p.weight);
      problem.addTerm(std::move(term));
    } else if (p.property == "circular") {
      auto term = std::make_unique<terms::CircularTerm>(problem, pls, scale, label);
      term->setNormalizedWeight(p.weight);
      circleOwners.push_back({p.family, pls, term.get()});
      problem.addTerm(std::move(term));
    } else if (p.property == "congruent") {
      // "each-other" on a coarse level with one polyline left: the property waits.
      const reference::BoundaryCurve* curve =
          k < lj.congruenceCurves.size() ? lj.congruenceCurves[k].get() : nullptr;
      if (!curve && pls.size() < 2) continue;
      auto term = std::make_unique<terms::CongruentTerm>(problem, pls, curve, scale, label);
      term->setNormalizedWeight(p.weight);
      problem.addTerm(std::move(term));
    } else if (p.property == "planar" && p.form == "local") {
      auto term = std::make_unique<terms::LocalPlanarTerm>(pls, scale, label + " local");
      term->setNormalizedWeight(p.weight);
      localPlanarOwners.push_back({p.family, pls, term.get()});
      problem.addTerm(std::move(term));
    } else {
      auto term =
          std::make_unique<terms::PlanarTerm>(problem, pls, planeKind(p.property), scale, label);
      term->setNormalizedWeight(p.weight);
      planeOwners.push_back({p.family, pls, term.get()});
      problem.addTerm(std::move(term));
    }
  }
  for (size_t k = 0; k < job.fairing.size(); ++k) {
    const auto& f = job.fairing[k];
    std::vector<const lattice::Polyline*> pls;
    std::string label = f.order == 2 ? "fair II" : "fair III";
    for (int r : f.families) {
      for (const auto& pl : L.polylines(r)) pls.push_back(&pl);
      label += " L" + std::to_string(r);
    }
    auto term = std::make_unique<terms::FairingTerm>(pls, f.order, label);
    if (term->numBlocks() == 0) continue;
    term->setNormalizedWeight(f.weight);
    problem.addTerm(std::move(term));
  }
  std::vector<int> allVertices(L.numVertices());
  for (int v = 0; v < L.numVertices(); ++v) allVertices[v] = v;
  const Eigen::MatrixX3i F = lattice::triangleMatrix(L);
  if (job.proximity.enabled) {
    std::unique_ptr<solve::Term> term;
    if (job.proximity.mode == "web-to-reference") {
      auto t = std::make_unique<terms::ProximityWebToReferenceTerm>(*lj.surface, allVertices);
      // Its blocks are the vertices in order: the per-iteration checks take the proximity
      // figure from its closest points where the vertex has not moved since (after an accepted
      // step the solver updates the terms, then asks the checks).
      qreq.knownAt = &t->updatedAt();
      qreq.knownDistance = &t->distances();
      term = std::move(t);
    } else {
      const int n = job.proximity.samples > 0 ? job.proximity.samples : 2 * L.numVertices();
      term = std::make_unique<terms::CurveOnWebTerm>(F, lj.surface->sampleUniform(n), "proximity");
    }
    term->setNormalizedWeight(job.proximity.weight);
    problem.addTerm(std::move(term));
  }
  if (job.boundary.enabled) {
    if (job.boundary.mode == "on-web") {
      // The paper's f_bdry: ∫ dist(x, Ψ)² over the curve, by closest points on the web surface.
      const int n = job.boundary.samples > 0
                        ? job.boundary.samples
                        : std::max(64, static_cast<int>(4.0 * lj.boundary->length() / scale));
      auto term =
          std::make_unique<terms::CurveOnWebTerm>(F, lj.boundary->sampleUniform(n), "boundary");
      term->setNormalizedWeight(job.boundary.weight);
      problem.addTerm(std::move(term));
    } else {
      const auto& loops = L.boundaryLoops();
      if (loops.empty()) inputError(job, "boundary", "the lattice has no boundary loop");
      // The curves and the web's boundary loops they pull: one curve and the longest loop, or
      // (several curves: a cylinder's rims) each curve and the loop nearest to it.
      std::vector<const reference::BoundaryCurve*> curves;
      if (lj.boundaryLoops.size() > 1 && loops.size() > 1)
        for (const auto& c : lj.boundaryLoops) curves.push_back(&c);
      else
        curves.push_back(lj.boundary.get());
      std::vector<std::unique_ptr<solve::Term>> parts;
      int total = 0;
      for (const auto* curve : curves) {
        // The loop the quality figure measures the curve against (an evolution's base curve:
        // the rim nearest to it, the first one, not the longest).
        const std::vector<int>* loop = &analysis::boundaryLoopFor(
            L, web.V, *curve, curves.size() > 1 || qreq.boundaryNearestLoop);
        std::unique_ptr<solve::Term> t;
        if (job.boundary.mode == "tangent") {
          t = std::make_unique<terms::BoundaryTangentTerm>(*curve, *loop);
        } else {
          const int n =
              job.boundary.samples > 0 ? job.boundary.samples : 4 * static_cast<int>(loop->size());
          t = std::make_unique<terms::BoundaryClosestTerm>(*loop, true, curve->sampleUniform(n));
        }
        total += t->summands();
        parts.push_back(std::move(t));
      }
      // One weight w over all the curves' summands together.
      for (auto& t : parts) {
        t->setNormalizedWeight(job.boundary.weight * t->summands() / total);
        problem.addTerm(std::move(t));
      }
    }
  }
  if (!lj.guides.empty()) {
    // The guides lie on the web: the on-web boundary term applied inside (paper f_bdry, Sec. 3),
    // one weight w over all the guides' samples.
    std::vector<Eigen::Vector3d> samples;
    for (const auto& g : lj.guides) {
      const int n = job.guides.samples > 0
                        ? job.guides.samples
                        : std::max(16, static_cast<int>(4.0 * g.length() / scale));
      const auto s = g.sampleUniform(n);
      samples.insert(samples.end(), s.begin(), s.end());
    }
    auto term = std::make_unique<terms::CurveOnWebTerm>(F, std::move(samples), "guides");
    term->setNormalizedWeight(job.guides.weight);
    problem.addTerm(std::move(term));
  }

  solve::Options opt;
  opt.maxIterations = maxIterations;
  opt.timeLimitS = timeLimitS;
  // A coarse level only prepares the next one: once an iteration gains less than 0.1%, go on.
  opt.functionTolerance =
      final ? job.solver.functionTolerance : std::max(job.solver.functionTolerance, 1e-3);
  opt.gradientTolerance = job.solver.gradientTolerance;
  opt.stepTolerance = job.solver.stepTolerance;
  opt.initialLambda = job.solver.initialLambda;
  opt.pcgTolerance = job.solver.pcgTolerance;
  opt.pcgModelTolerance = job.solver.pcgModelTolerance;
  // Unset: block-Jacobi; on the coarsest level of a nested iteration, when it is small (with the
  // default levels it has 400-1600 vertices, io::levelsFor), it moves on to vertex-decoupled
  // steps after 100 CG iterations instead of 1000. There the factor without vertex-vertex
  // couplings is cheap (few polylines), and where block-Jacobi PCG converges slowly its steps
  // cost more than exact ones (Fig. 10's coarsest level, 781 vertices: 0.57 s, 0.33 s of it CG,
  // against 0.36 s with vertex-decoupled steps, measured). Where it converges fast, it stays
  // (vertex-decoupled steps throughout made a planar job on the wave surface 1.6 times slower).
  // A larger coarsest level (explicit solver.levels, a lattice that cannot be coarsened
  // further) keeps the 1000.
  opt.pcgPreconditioner = job.solver.pcgPreconditioner == "vertex-decoupled"
                              ? solve::Options::Preconditioner::VertexDecoupled
                              : solve::Options::Preconditioner::BlockJacobi;
  if (job.solver.pcgPreconditioner.empty() && coarsest && !final &&
      L.numVertices() <= 4 * io::kMinCoarseVertices)
    opt.pcgJacobiMaxIterations = kCoarsestJacobiMaxIterations;
  opt.linearSolver = job.solver.linearSolver == "direct" ? solve::Options::LinearSolver::Direct
                     : job.solver.linearSolver == "pcg"  ? solve::Options::LinearSolver::Pcg
                                                         : solve::Options::LinearSolver::Auto;
  std::vector<std::string> names;
  for (const auto& t : problem.terms()) names.push_back(t->name());
  bool targetsReached = false, stalled = false;
  lattice::Web probe = web;
  FigureStall stall(job.solver.stopWhenFiguresStall ? kStallPatience : 0);
  using solve::Verdict;
  bool wasInexact = true;
  opt.callback = [&](const solve::IterationInfo& it) {
    if (control.progress) control.progress(it, names);
    if (control.cancelled()) return Verdict::Stop;
    if (!it.accepted) return Verdict::Continue;
    // The solver's own stop test started the exact finish: its steps are watched afresh.
    if (wasInexact && !it.inexact) stall.restart();
    wasInexact = it.inexact;
    if (targets.empty() && !stall.enabled()) return Verdict::Continue;
    for (int v = 0; v < probe.V.rows(); ++v)
      probe.V.row(v) << it.x[3 * v], it.x[3 * v + 1], it.x[3 * v + 2];
    if (stall.enabled()) {  // every figure, once
      const analysis::QualityReport all = analysis::measureQuality(probe, qreq);
      targetsReached = !targets.empty() && meetsTargets(all, targets);
      if (targetsReached) return Verdict::Stop;
      if (!stall.push(all)) return Verdict::Continue;
      // Stalled truncated steps: the solver finishes with exact ones, watched afresh (the
      // first exact step restarts the history, above).
      if (it.inexact) return Verdict::FinishExactly;
      stalled = true;
      return Verdict::Stop;
    }
    // Targets only: the distance figures once the others hold.
    targetsReached = meetsTargets(analysis::measureQuality(probe, cheap), targets) &&
                     meetsTargets(analysis::measureQuality(probe, qreq), targets);
    return targetsReached ? Verdict::Stop : Verdict::Continue;
  };
  solve::Summary summary;
  const bool cancelledBefore = control.cancelled();
  // No time left (solver.time_limit_s covers the whole run): the level makes no iteration.
  const bool noTime = !(timeLimitS > 0.0);
  if (cancelledBefore || atTargets || noTime) {  // no iteration: the level's start is its result
    summary.termination = cancelledBefore ? solve::Termination::UserStopped
                          : atTargets     ? solve::Termination::Converged
                                          : solve::Termination::TimeLimit;
    summary.message = atTargets || cancelledBefore ? "" : "time limit reached";
    summary.termNames = names;
    // The closest-point terms' feet and planes as the solver would take them at its start.
    for (const auto& t : problem.terms()) t->update(problem.x().data());
    summary.initialTermEnergies = summary.finalTermEnergies = problem.termEnergies(problem.x());
    for (double e : summary.finalTermEnergies) summary.finalEnergy += e;
    summary.initialEnergy = summary.finalEnergy;
    summary.numVariables = static_cast<int>(problem.x().size());
    targetsReached = atTargets && !cancelledBefore;
  } else {
    summary = solve::solveLevenbergMarquardt(problem, opt);
  }
  if (targetsReached) {
    summary.termination = solve::Termination::Converged;
    summary.message = "quality targets reached";
  } else if (stalled) {
    summary.termination = solve::Termination::Converged;
    summary.message = stall.message();
  } else if (summary.termination == solve::Termination::UserStopped && control.cancelled()) {
    summary.message = "stopped by the caller";
  }
  if (!summary.usable())
    throw io::SolveError(jobName(job) + ": the solve failed (" + summary.message +
                         "); the web may be collapsing: check that the weights balance (the "
                         "paper's Fig. 11 weights are a start) and that the lattice fits the "
                         "reference");
  web.V = problem.positions();
  if (final) {
    const double* x = problem.x().data();
    storeFits(planeOwners, L, web,
              [&](const terms::PlanarTerm& t, int k, lattice::PolylineInfo& i) {
                i.plane = t.plane(k, x);
              });
    storeFits(circleOwners, L, web,
              [&](const terms::CircularTerm& t, int k, lattice::PolylineInfo& i) {
                i.circle = t.circle(k, x);
              });
    // The local form has no plane variables: the PCA plane of each polyline is its fit.
    for (const auto& o : localPlanarOwners)
      for (const lattice::Polyline* pl : o.polylines) {
        std::vector<Eigen::Vector3d> pts;
        for (int v : pl->vertices) pts.push_back(web.V.row(v).transpose());
        web.info[o.family - 1][static_cast<size_t>(pl - L.polylines(o.family).data())].plane =
            lattice::fitPlane(pts);
      }
  }
  return summary;
}

}  // namespace

namespace {

RunResult runJobHere(const LoadedJob& lj, const RunControl& control) {
  const io::JobSpec& job = lj.job;
  RunResult res;
  const auto t0 = Clock::now();
  res.initial = initialWeb(lj);
  res.initSeconds = since(t0);

  const analysis::QualityRequest qreq = qualityRequest(lj);
  res.initialQuality = analysis::measureQuality(res.initial, qreq);
  res.dof = dofOf(job, res.initial.lattice);
  checkSelections(job, res.initial.lattice);

  // Nested iteration (solver.levels): the chain of coarser lattices, solved coarsest first.
  std::vector<lattice::Lattice> chain{res.initial.lattice};
  res.levels = job.solver.levels > 0
                   ? job.solver.levels
                   : io::levelsFor(res.initial.lattice.numVertices(),
                                   job.reference.evolution() ? io::kMinCoarseVerticesEvolution
                                                             : io::kMinCoarseVertices);
  while (static_cast<int>(chain.size()) < res.levels) {
    auto coarse = lattice::coarsen(chain.back());
    if (!coarse || coarse->numVertices() < 64) break;
    chain.push_back(std::move(*coarse));
  }
  std::vector<Eigen::MatrixX3d> starts{res.initial.V};
  for (size_t k = 1; k < chain.size(); ++k)
    starts.push_back(lattice::restrictPositions(chain[k - 1], starts.back(), chain[k]));
  // solver.time_limit_s covers the whole run: the initial web (closest points of every lattice
  // point, the lattice search) counts too.
  const auto tSolve = t0;
  Eigen::MatrixX3d carried;
  std::string coarseNote;
  for (int k = static_cast<int>(chain.size()) - 1; k >= 1; --k) {
    lattice::Web level;
    level.lattice = chain[k];
    level.V =
        carried.rows() ? lattice::prolongPositions(chain[k + 1], carried, chain[k]) : starts[k];
    level.units = res.initial.units;
    assignProperties(job, level, 1 << k);
    const double left = job.solver.timeLimitS - since(tSolve);
    const int iters =
        job.solver.coarseIterations > 0 ? job.solver.coarseIterations : job.solver.maxIterations;
    const bool coarsest = k == static_cast<int>(chain.size()) - 1;
    const solve::Summary s = solveLevel(lj, level, 1 << k, false, coarsest, left, iters, control);
    coarseNote += (coarseNote.empty() ? "" : ", ") + std::to_string(s.iterations) + " on " +
                  std::to_string(chain[k].numVertices()) + " vertices";
    carried = std::move(level.V);
  }
  res.web = res.initial;
  if (carried.rows()) res.web.V = lattice::prolongPositions(chain[1], carried, chain[0]);
  const double left = job.solver.timeLimitS - since(tSolve);
  res.summary = solveLevel(lj, res.web, 1, true, false, left, job.solver.maxIterations, control);
  res.levels = static_cast<int>(chain.size());
  if (!coarseNote.empty()) res.summary.message += " (after coarse levels: " + coarseNote + ")";
  res.cancelled = res.summary.termination == solve::Termination::UserStopped && control.cancelled();
  res.quality = analysis::measureQuality(res.web, qreq);
  if (job.boundary.enabled && job.boundary.trim && lj.boundary) {
    res.trimmed = true;
    res.trimmedWeb = trimToCurve(job, res.web, *lj.boundary);
    res.trimmedQuality = analysis::measureQuality(res.trimmedWeb, trimmedQualityRequest(lj));
  }
  res.solveSeconds = since(t0) - res.initSeconds;
  return res;
}

}  // namespace

RunResult runJob(const LoadedJob& lj, const RunControl& control) {
  if (control.threads <= 0) return runJobHere(lj, control);
  // The solve's parallel loops (closest points, figures, assembly) on at most `threads` threads.
  tbb::task_arena arena(control.threads);
  return arena.execute([&] { return runJobHere(lj, control); });
}

analysis::QualityRequest trimmedQualityRequest(const LoadedJob& lj) {
  analysis::QualityRequest q = qualityRequest(lj);
  q.boundaryOnWeb = false;
  q.proximityReferenceToWeb = false;
  return q;
}

namespace {

// "Inside the boundary curve" for trimming: inside its outline seen in its best-fit plane.
class CurveInterior {
 public:
  explicit CurveInterior(const reference::BoundaryCurve& curve)
      : frame_(lattice::fitFrame(curve.points())), outline_(1) {
    for (const auto& p : curve.points()) outline_[0].push_back(frame_.toPlane(p));
  }
  bool contains(const Eigen::Vector3d& p) const {
    return lattice::insideOutline(outline_, frame_.toPlane(p));
  }

 private:
  lattice::PlaneFrame frame_;
  std::vector<std::vector<Eigen::Vector2d>> outline_;
};

}  // namespace

bool isTrimmedResult(const LoadedJob& lj, const lattice::Web& web) {
  const io::JobSpec& job = lj.job;
  if (!(job.boundary.enabled && job.boundary.trim && lj.boundary)) return false;
  const CurveInterior inside(*lj.boundary);
  for (int v = 0; v < web.V.rows(); ++v)
    if (!inside.contains(web.V.row(v).transpose())) return false;
  return true;
}

lattice::Web trimToCurve(const io::JobSpec& job, const lattice::Web& web,
                         const reference::BoundaryCurve& curve) {
  const CurveInterior inside(curve);
  const lattice::Lattice& L = web.lattice;
  std::vector<char> in(L.numVertices(), 0);
  for (int v = 0; v < L.numVertices(); ++v) in[v] = inside.contains(web.V.row(v).transpose());
  std::vector<char> keep(L.numVertices(), 0);
  for (const auto& t : L.triangles())
    if (in[t[0]] && in[t[1]] && in[t[2]]) keep[t[0]] = keep[t[1]] = keep[t[2]] = 1;
  std::vector<lattice::IJ> pts;
  for (int v = 0; v < L.numVertices(); ++v)
    if (keep[v]) pts.push_back(L.ij(v));
  if (pts.empty()) inputError(job, "boundary.trim", "no triangle of the web lies inside the curve");
  lattice::Web out;
  out.lattice = lattice::Lattice::fromPoints(pts);
  out.units = web.units;
  out.V.resize(out.lattice.numVertices(), 3);
  for (int v = 0; v < out.lattice.numVertices(); ++v) {
    const lattice::IJ q = out.lattice.ij(v);
    out.V.row(v) = web.V.row(L.vertex(q.i, q.j));
  }
  assignProperties(job, out);
  return out;
}

void writeRunOutputs(const LoadedJob& lj, const RunResult& r, const std::filesystem::path& dir) {
  io::OutputDir out(dir);
  // The result: the web trimmed to the curve when the job trims (the part past the curve is not
  // part of the design), else the optimized web. The untrimmed one is kept beside it.
  const lattice::Web& web = r.trimmed ? r.trimmedWeb : r.web;
  const analysis::QualityReport& q = r.trimmed ? r.trimmedQuality : r.quality;
  const analysis::QualityReport* untrimmed = r.trimmed ? &r.quality : nullptr;
  std::optional<io::cad::Repetition> repetition;  // classes of the exported parts, if asked
  if (lj.job.exportSpec.present) {
    // Fabrication data (web.step, web.igs, layout, cut list, nodes) from the job's export block.
    const io::cad::ExportOptions options = io::cad::parseExportOptions(
        nlohmann::json::parse(lj.job.exportSpec.block), lj.job.file.string());
    repetition = io::cad::addExportFiles(web, options, out).repetition;
  }
  out.add("web.json", io::webToJson(web));
  out.add("web.obj", io::webToObj(web));
  out.add("quality.json",
          io::qualityToJson(q, &r.initialQuality, &r.summary, &r.dof, lj.job.name, untrimmed));
  if (r.trimmed) {
    out.add("web-untrimmed.json", io::webToJson(r.web));
    out.add("web-untrimmed.obj", io::webToObj(r.web));
    out.add("quality-untrimmed.json", io::qualityToJson(r.quality, &r.initialQuality, &r.summary,
                                                        &r.dof, lj.job.name + " (untrimmed)"));
  }
  std::vector<const reference::BoundaryCurve*> guides;
  for (const auto& g : lj.guides) guides.push_back(&g);
  out.add("report.html", io::reportHtml(web, q, lj.surface.get(), lj.boundary.get(), lj.job.name,
                                        r.trimmed ? &r.web : nullptr,
                                        repetition ? &*repetition : nullptr, guides));
  std::string md = io::reportMarkdown(q, &r.initialQuality, &r.summary, &r.dof, lj.job.name,
                                      lj.job.file.filename().string(), untrimmed);
  if (repetition) md += io::cad::repetitionMarkdown(*repetition);
  out.add("report.md", md);
  out.commit();
}

}  // namespace hexweb::pipeline
