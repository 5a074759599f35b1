#include "apps/hexweb/run_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "io/cad/export.h"
#include "io/output_dir.h"
#include "io/planar_file.h"
#include "io/reference_io.h"
#include "io/report.h"
#include "io/report_html.h"
#include "io/web_io.h"
#include "kernel/lattice/footprint.h"
#include "kernel/planar/plane_web.h"
#include "kernel/terms/boundary.h"
#include "kernel/terms/circular.h"
#include "kernel/terms/fairing.h"
#include "kernel/terms/geodesic.h"
#include "kernel/terms/planar.h"
#include "kernel/terms/proximity.h"

namespace hexweb::app {

namespace {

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

std::vector<const lattice::Polyline*> selected(const lattice::Lattice& L, int family, int every,
                                               int offset, size_t minVertices) {
  std::vector<const lattice::Polyline*> out;
  for (const auto& pl : L.polylines(family))
    if (lattice::selectsIndex(pl.index, every, offset) && pl.vertices.size() >= minVertices)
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
// triangles regular), and is moved to the surface point closest to a point far out along that
// direction.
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
    const Eigen::Vector3d out = onAxis + 3.0 * far * (std::cos(a) * u + std::sin(a) * w);
    web.V.row(v) = lj.surface->closest(out).point.transpose();
  }
  return web;
}

}  // namespace

LoadedJob loadJob(const std::filesystem::path& jobFile) {
  const auto t0 = Clock::now();
  LoadedJob lj;
  lj.job = io::readJob(jobFile);
  const io::JobSpec& job = lj.job;
  if (!job.reference.surface.empty())
    lj.surface = std::make_unique<reference::Surface>(
        io::readSurface(job.reference.surface, job.reference.meshTolerance));
  if (job.reference.boundaryIsSurfaceBoundary) {
    if (!lj.surface) inputError(job, "reference.boundary", "surface-boundary needs a surface");
    lj.boundary = std::make_unique<reference::BoundaryCurve>(io::surfaceBoundary(*lj.surface));
  } else if (!job.reference.boundaryFile.empty()) {
    lj.boundary =
        std::make_unique<reference::BoundaryCurve>(io::readBoundary(job.reference.boundaryFile));
  }
  lj.loadSeconds = since(t0);
  return lj;
}

void assignProperties(const io::JobSpec& job, lattice::Web& web) {
  web.resetInfo();
  for (const auto& p : job.properties) {
    const auto& pls = web.lattice.polylines(p.family);
    for (size_t k = 0; k < pls.size(); ++k)
      if (lattice::selectsIndex(pls[k].index, p.every, p.offset)) {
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
        fp =
            lattice::footprintLattice(outlineIn(lj, frame), job.lattice.vertices, job.lattice.edge);
      } catch (const std::invalid_argument& e) {
        inputError(job, "lattice", e.what());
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
    if (job.init.method == "closest" && domain != "cylinder") {
      // Each lattice point to its closest point of the reference: not a trivial planar web.
      for (int v = 0; v < web.V.rows(); ++v)
        web.V.row(v) = lj.surface->closest(web.V.row(v).transpose()).point.transpose();
    } else if (job.init.method == "project" && domain != "cylinder") {
      if (!lj.surface) inputError(job, "init.method", "'project' needs reference.surface");
      // Along the normal of the lattice's plane, so that the web covers the whole surface
      // (a closest-point projection from the plane bunches up on steep parts); where the line
      // misses the surface, the closest point.
      for (int v = 0; v < web.V.rows(); ++v) {
        const Eigen::Vector3d p = web.V.row(v).transpose();
        const auto hit = lj.surface->lineHit(p, frame.e3);
        web.V.row(v) = (hit ? hit->point : lj.surface->closest(p).point).transpose();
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
  return q;
}

analysis::DofCount dofOf(const io::JobSpec& job, const lattice::Lattice& L) {
  std::vector<analysis::PropertyRequest> props;
  for (const auto& p : job.properties) props.push_back({p.family, p.property, p.every, p.offset});
  return analysis::countDof(L, props);
}

RunResult runJob(const LoadedJob& lj,
                 const std::function<void(const solve::IterationInfo&,
                                          const std::vector<std::string>&)>& progress) {
  const io::JobSpec& job = lj.job;
  RunResult res;
  const auto t0 = Clock::now();
  res.initial = initialWeb(lj);
  res.initSeconds = since(t0);
  const analysis::QualityRequest qreq = qualityRequest(lj);
  res.initialQuality = analysis::measureQuality(res.initial, qreq);
  res.dof = dofOf(job, res.initial.lattice);
  const lattice::Lattice& L = res.initial.lattice;
  const double scale = res.initialQuality.meanEdge > 0 ? res.initialQuality.meanEdge : 1.0;

  solve::Problem problem(res.initial.V);
  std::vector<FitOwner<terms::PlanarTerm>> planeOwners;
  std::vector<FitOwner<terms::CircularTerm>> circleOwners;
  // All three families geodesic on every polyline: the simplified f_geod^all (Sec. 3.2).
  std::array<const io::PropertySpec*, 3> geodesicAll = {nullptr, nullptr, nullptr};
  for (const auto& p : job.properties)
    if (p.property == "geodesic" && p.every == 1) geodesicAll[p.family - 1] = &p;
  const bool useGeodesicAll = geodesicAll[0] && geodesicAll[1] && geodesicAll[2];
  if (useGeodesicAll) {
    auto term = std::make_unique<terms::GeodesicAllTerm>(L, scale, "geodesic all");
    term->setNormalizedWeight(
        (geodesicAll[0]->weight + geodesicAll[1]->weight + geodesicAll[2]->weight) / 3.0);
    problem.addTerm(std::move(term));
  }
  for (size_t k = 0; k < job.properties.size(); ++k) {
    const auto& p = job.properties[k];
    const std::string field = "properties[" + std::to_string(k) + "]";
    const std::string label = p.property + " L" + std::to_string(p.family) +
                              (p.every > 1 ? " every " + std::to_string(p.every) : "");
    const size_t minVertices = p.property == "horizontal"                           ? 2
                               : p.property == "circular" || p.property == "planar" ? 4
                                                                                    : 3;
    auto pls = selected(L, p.family, p.every, p.offset, minVertices);
    if (pls.empty())
      inputError(job, field,
                 "selects no polyline with at least " + std::to_string(minVertices) +
                     " vertices on this lattice");
    if (p.property == "geodesic") {
      if (useGeodesicAll) continue;
      auto term = std::make_unique<terms::GeodesicTerm>(L, p.family, pls, scale, label);
      if (term->numBlocks() == 0)
        inputError(job, field, "the selected polylines have no interior vertex");
      term->setNormalizedWeight(p.weight);
      problem.addTerm(std::move(term));
    } else if (p.property == "circular") {
      auto term = std::make_unique<terms::CircularTerm>(problem, pls, scale, label);
      term->setNormalizedWeight(p.weight);
      circleOwners.push_back({p.family, pls, term.get()});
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
  if (job.proximity.enabled) {
    std::unique_ptr<solve::Term> term;
    if (job.proximity.mode == "web-to-reference") {
      term = std::make_unique<terms::ProximityWebToReferenceTerm>(*lj.surface, allVertices);
    } else {
      Eigen::MatrixX3i F(L.triangles().size(), 3);
      for (size_t f = 0; f < L.triangles().size(); ++f)
        F.row(f) << L.triangles()[f][0], L.triangles()[f][1], L.triangles()[f][2];
      const int n = job.proximity.samples > 0 ? job.proximity.samples : 2 * L.numVertices();
      term = std::make_unique<terms::ProximityReferenceToWebTerm>(F, lj.surface->sampleUniform(n));
    }
    term->setNormalizedWeight(job.proximity.weight);
    problem.addTerm(std::move(term));
  }
  if (job.boundary.enabled) {
    const auto& loops = L.boundaryLoops();
    if (loops.empty()) inputError(job, "boundary", "the lattice has no boundary loop");
    const auto& loop = *std::max_element(loops.begin(), loops.end(),
                                         [](auto& a, auto& b) { return a.size() < b.size(); });
    std::unique_ptr<solve::Term> term;
    if (job.boundary.mode == "tangent") {
      term = std::make_unique<terms::BoundaryTangentTerm>(*lj.boundary, loop);
    } else {
      const int n =
          job.boundary.samples > 0 ? job.boundary.samples : 4 * static_cast<int>(loop.size());
      term =
          std::make_unique<terms::BoundaryClosestTerm>(loop, true, lj.boundary->sampleUniform(n));
    }
    term->setNormalizedWeight(job.boundary.weight);
    problem.addTerm(std::move(term));
  }

  solve::Options opt;
  opt.maxIterations = job.solver.maxIterations;
  opt.timeLimitS = job.solver.timeLimitS;
  opt.functionTolerance = job.solver.functionTolerance;
  opt.gradientTolerance = job.solver.gradientTolerance;
  opt.stepTolerance = job.solver.stepTolerance;
  opt.initialLambda = job.solver.initialLambda;
  opt.pcgTolerance = job.solver.pcgTolerance;
  opt.linearSolver = job.solver.linearSolver == "direct" ? solve::Options::LinearSolver::Direct
                     : job.solver.linearSolver == "pcg"  ? solve::Options::LinearSolver::Pcg
                                                         : solve::Options::LinearSolver::Auto;
  std::vector<std::string> names;
  for (const auto& t : problem.terms()) names.push_back(t->name());
  bool targetsReached = false;
  lattice::Web probe = res.initial;
  opt.callback = [&](const solve::IterationInfo& it) {
    if (progress) progress(it, names);
    if (job.solver.targets.empty() || !it.accepted) return true;
    for (int v = 0; v < probe.V.rows(); ++v)
      probe.V.row(v) << it.x[3 * v], it.x[3 * v + 1], it.x[3 * v + 2];
    targetsReached = meetsTargets(analysis::measureQuality(probe, qreq), job.solver.targets);
    return !targetsReached;
  };
  res.summary = solve::solveLevenbergMarquardt(problem, opt);
  if (targetsReached) {
    res.summary.termination = solve::Termination::Converged;
    res.summary.message = "quality targets reached";
  }
  if (!res.summary.usable()) throw std::runtime_error("solver failed: " + res.summary.message);

  res.web = res.initial;
  res.web.V = problem.positions();
  const double* x = problem.x().data();
  storeFits(planeOwners, L, res.web,
            [&](const terms::PlanarTerm& t, int k, lattice::PolylineInfo& i) {
              i.plane = t.plane(k, x);
            });
  storeFits(circleOwners, L, res.web,
            [&](const terms::CircularTerm& t, int k, lattice::PolylineInfo& i) {
              i.circle = t.circle(k, x);
            });
  res.quality = analysis::measureQuality(res.web, qreq);
  return res;
}

void writeRunOutputs(const LoadedJob& lj, const RunResult& r, const std::filesystem::path& dir) {
  io::OutputDir out(dir);
  if (lj.job.exportSpec.present) {
    // Fabrication data (web.step, web.igs, layout, cut list, nodes) from the job's export block.
    const io::cad::ExportOptions options = io::cad::parseExportOptions(
        nlohmann::json::parse(lj.job.exportSpec.block), lj.job.file.string());
    io::cad::addExportFiles(r.web, options, out);
  }
  out.add("web.json", io::webToJson(r.web));
  out.add("web.obj", io::webToObj(r.web));
  out.add("quality.json",
          io::qualityToJson(r.quality, &r.initialQuality, &r.summary, &r.dof, lj.job.name));
  out.add("report.html",
          io::reportHtml(r.web, r.quality, lj.surface.get(), lj.boundary.get(), lj.job.name));
  out.add("report.md", io::reportMarkdown(r.quality, &r.initialQuality, &r.summary, &r.dof,
                                          lj.job.name, lj.job.file.filename().string()));
  out.commit();
}

}  // namespace hexweb::app
