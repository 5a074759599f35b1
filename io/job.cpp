#include "io/job.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <numeric>

#include "io/cad/export_options.h"
#include "io/json_reader.h"

namespace hexweb::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "hexweb-job/1";
constexpr long long kMaxVertices = 10'000'000;  // beyond this a job is a typo, not a design
constexpr double kDefaultMargin = 3.0;  // lattice.margin with an on-web boundary, edge lengths

const std::vector<std::string> kDomains = {"footprint", "parallelogram", "hexagon", "triangle",
                                           "cylinder"};
const std::vector<std::string> kInitMethods = {"project",    "closest", "pca-plane",
                                               "planar-web", "file",    "sweep"};
const std::vector<std::string> kSurfaceExtensions = {".step", ".stp", ".iges", ".igs",
                                                     ".brep", ".obj", ".stl",  ".ply"};
const std::vector<std::string> kCurveExtensions = {".step", ".stp",  ".iges",
                                                   ".igs",  ".brep", ".json"};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// A path from the job file, resolved against the job's folder; it must name a readable file
// with one of `extensions` (case-insensitive).
fs::path resolveFile(const JsonNode& node, const fs::path& baseDir,
                     const std::vector<std::string>& extensions, const std::string& what) {
  const std::string given = node.toNonEmptyString();
  const fs::path p(given);
  const std::string ext = lower(p.extension().string());
  if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end())
    node.fail(what + " (" + listChoices(extensions, false) + ")", node.json().dump());
  const fs::path resolved = (p.is_relative() ? baseDir / p : p).lexically_normal();
  std::error_code ec;
  const auto status = fs::status(resolved, ec);
  const std::string where = node.json().dump() + " (" + resolved.string() + ")";
  if (!fs::exists(status)) node.fail("an existing file", where + " which does not exist");
  if (!fs::is_regular_file(status)) node.fail("a regular file", where + " which is not a file");
  std::ifstream in(resolved, std::ios::binary);
  if (!in) node.fail("a readable file", where + " which cannot be opened: " + std::strerror(errno));
  return resolved;
}

bool hasSurface(const JobSpec& job) { return !job.reference.surface.empty(); }
// A boundary curve for the boundary term: reference.boundary, or an evolution's base curve.
bool hasBoundaryCurve(const JobSpec& job) {
  return !job.reference.boundary.empty() || job.reference.evolution();
}

void readReference(const JsonNode& root, const fs::path& baseDir, JobSpec& job) {
  const auto ref = root.find("reference");
  if (!ref)
    root.failMissing("reference",
                     "an object with a \"surface\" and/or a \"boundary\", or a \"base\" and "
                     "\"guides\"");
  ref->requireObject({"surface", "boundary", "mesh_tolerance", "base", "guides"});
  ReferenceSpec& r = job.reference;
  if (const auto s = ref->find("surface"))
    r.surface = resolveFile(*s, baseDir, kSurfaceExtensions, "a surface file");
  if (const auto b = ref->find("boundary")) {
    r.boundary = b->toNonEmptyString();
    if (r.boundary == "surface-boundary") {
      r.boundaryIsSurfaceBoundary = true;
      if (r.surface.empty())
        b->fail("a curve file (\"surface-boundary\" needs reference.surface)",
                "\"surface-boundary\" without a surface");
    } else {
      r.boundaryFile =
          resolveFile(*b, baseDir, kCurveExtensions, "\"surface-boundary\" or a curve file");
    }
  }
  if (const auto t = ref->find("mesh_tolerance")) r.meshTolerance = t->toPositive();
  // Web evolution (paper Fig. 15): a closed base curve and guide curves, no surface.
  const auto base = ref->find("base");
  const auto guides = ref->find("guides");
  if (base) {
    if (const auto s = ref->find("surface"))
      s->fail("no surface with reference.base (an evolution grows from its base curve and guides)",
              "a surface");
    if (const auto b = ref->find("boundary"))
      b->fail("no boundary with reference.base (the base curve is the web's first rim)",
              "a boundary");
    r.base = resolveFile(*base, baseDir, kCurveExtensions, "a closed curve file");
    if (!guides) ref->failMissing("guides", "an array of guide curve files for reference.base");
  }
  if (guides) {
    if (!base)
      guides->fail("no guides without reference.base (they guide an evolution from a base curve)",
                   "guides");
    guides->requireArray(1, "a non-empty array of curve files");
    for (size_t k = 0; k < guides->size(); ++k)
      r.guides.push_back(resolveFile((*guides)[k], baseDir, kCurveExtensions, "a curve file"));
  }
  if (r.surface.empty() && r.boundary.empty() && r.base.empty())
    ref->fail("a \"surface\" and/or a \"boundary\", or a \"base\" and \"guides\"", "none");
}

void readLattice(const JsonNode& root, JobSpec& job) {
  const auto lat = root.find("lattice");
  const std::string& method = job.init.method;
  const bool fromFile = method == "file" || method == "planar-web";
  if (!lat) {
    if (fromFile) return;  // the lattice comes with the init file
    root.failMissing("lattice", "an object with \"domain\" and its size");
  }
  if (fromFile)
    lat->fail(
        "no lattice block with init.method \"" + method + "\" (the lattice comes from init.file)",
        "a lattice block");
  lat->requireObject({"domain", "vertices", "edge", "size", "spacing", "margin"});
  LatticeSpec& l = job.lattice;
  const bool evolution = job.reference.evolution();
  if (evolution) l.domain = "cylinder";  // an evolution grows a tube from its closed base curve
  if (const auto d = lat->find("domain")) {
    l.domain = d->toChoice(kDomains);
    if (evolution && l.domain != "cylinder")
      d->fail("\"cylinder\" with reference.base (an evolution is a tube)", d->json().dump());
  }

  const auto vertices = lat->find("vertices");
  const auto edge = lat->find("edge");
  const auto size = lat->find("size");
  const auto spacing = lat->find("spacing");
  if (l.domain == "footprint") {
    if (size) size->fail("no size for domain \"footprint\" (use vertices or edge)", "a size");
    if (spacing)
      spacing->fail("no spacing for domain \"footprint\" (use edge)",
                    describeJson(spacing->json()));
    if (vertices && edge)
      edge->fail("either lattice.vertices or lattice.edge for domain \"footprint\", not both",
                 "both");
    if (!vertices && !edge)
      lat->failMissing("vertices", "lattice.vertices or lattice.edge for domain \"footprint\"");
    if (vertices) l.vertices = vertices->toInt(7, kMaxVertices);
    if (edge) l.edge = edge->toPositive();
    if (const auto m = lat->find("margin")) {
      const std::string expected = "a number of edge lengths in [0, 1000]";
      if (!m->json().is_number()) m->failValue(expected);
      l.margin = m->toFinite();
      if (l.margin < 0.0 || l.margin > 1000.0) m->failValue(expected);
      l.marginGiven = true;
    }
    return;
  }
  if (const auto m = lat->find("margin"))
    m->fail("no margin for domain \"" + l.domain + "\" (it is for \"footprint\")",
            describeJson(m->json()));

  // Fixed-size domains: size has a shape per domain.
  const std::string d = "\"" + l.domain + "\"";
  if (vertices) vertices->fail("no vertices for domain " + d + " (use size)", "vertices");
  if (edge) edge->fail("no edge for domain " + d + " (use size and spacing)", "edge");
  std::string shape;
  std::vector<int> minimum;
  if (l.domain == "parallelogram")
    shape = "[n1, n2] with n1, n2 >= 2", minimum = {2, 2};
  else if (l.domain == "cylinder" && evolution)
    shape = "[around] or [around, rows] with around >= 3, rows >= 2", minimum = {3, 2};
  else if (l.domain == "cylinder")
    shape = "[around, rows] with around >= 3, rows >= 2", minimum = {3, 2};
  else
    shape = "[side] with side >= 2", minimum = {2};
  const std::string expected = shape + " for domain " + d;
  if (!size) lat->failMissing("size", expected);
  // An evolution may leave its rows out: chosen from the guides' height (rows stored as 0).
  const bool rowsOptional = evolution && size && size->json().is_array() && size->size() == 1;
  if (!size->json().is_array() || (size->size() != minimum.size() && !rowsOptional))
    size->failValue(expected);
  l.size.clear();
  for (size_t k = 0; k < size->size(); ++k)
    l.size.push_back((*size)[k].toInt(minimum[k], 1'000'000, expected));
  if (rowsOptional) l.size.push_back(0);
  long long n = 0;
  const long long s0 = l.size[0];
  if (l.domain == "parallelogram" || l.domain == "cylinder")
    n = s0 * l.size[1];
  else if (l.domain == "hexagon")
    n = 3 * s0 * s0 - 3 * s0 + 1;
  else
    n = s0 * (s0 + 1) / 2;
  if (n > kMaxVertices)
    size->fail("at most " + std::to_string(kMaxVertices) + " vertices",
               size->json().dump() + " (" + std::to_string(n) + " vertices)");
  if (spacing) {
    if (l.domain == "cylinder")
      spacing->fail("no spacing for domain \"cylinder\" (it starts on the reference)",
                    describeJson(spacing->json()));
    l.spacing = spacing->toPositive();
  }
}

void readInit(const JsonNode& root, const fs::path& baseDir, JobSpec& job) {
  InitSpec& init = job.init;
  // Default: project when there is a surface to project onto, else the boundary's PCA plane.
  init.method = job.reference.evolution() ? "sweep" : hasSurface(job) ? "project" : "pca-plane";
  const auto in = root.find("init");
  if (in) {
    in->requireObject({"method", "file"});
    if (const auto m = in->find("method")) {
      init.method = m->toChoice(kInitMethods);
      init.methodGiven = true;
    }
  }
  const bool needsFile = init.method == "planar-web" || init.method == "file";
  const auto file = in ? in->find("file") : std::nullopt;
  if (needsFile) {
    if (!file)
      in->failMissing("file", init.method == "file" ? "a web.json file for init.method \"file\""
                                                    : "a hexweb-planar/1 file for init.method "
                                                      "\"planar-web\"");
    init.file = resolveFile(*file, baseDir, {".json"}, "a .json file");
  } else if (file) {
    file->fail("no file for init.method \"" + init.method + "\"", file->json().dump());
  }
  const auto where = [&]() {
    return in && in->has("method") ? *in->find("method")
                                   : JsonNode(root.json(), root.file(), "init.method");
  };
  if (job.reference.evolution() && init.method != "sweep" && init.method != "file")
    where().fail("\"sweep\" or \"file\" with reference.base (there is no surface to start on)",
                 "\"" + init.method + "\"");
  if ((init.method == "project" || init.method == "closest") && !hasSurface(job))
    where().fail("a method other than \"" + init.method + "\" (it needs reference.surface)",
                 "\"" + init.method + "\" and no surface");
  if (init.method == "sweep" && !job.reference.evolution())
    where().fail("a method other than \"sweep\" (it needs reference.base and reference.guides)",
                 "\"sweep\" and no base curve");
  if (init.method == "pca-plane" && job.reference.boundary.empty())
    where().fail("a method other than \"pca-plane\" (it needs reference.boundary)",
                 "\"pca-plane\" and no boundary");
}

// Two selections (every, offset) share a lattice index iff the offsets agree modulo
// gcd(every1, every2) (Chinese remainder theorem).
bool selectionsOverlap(const PropertySpec& a, const PropertySpec& b) {
  const int g = std::gcd(a.every, b.every);
  return ((a.offset - b.offset) % g + g) % g == 0;
}

std::string selectionText(const PropertySpec& p) {
  return "every " + std::to_string(p.every) + ", offset " + std::to_string(p.offset);
}

// The polyline indices two overlapping selections share, e.g. "the polylines with index 4 mod
// 6": the residue r mod lcm(every1, every2) with r = offset1 (mod every1) and r = offset2
// (mod every2).
std::string sharedIndicesText(const PropertySpec& a, const PropertySpec& b) {
  const long long g = std::gcd(a.every, b.every);
  const long long m1 = a.every / g, m2 = b.every / g;  // coprime
  const long long lcm = a.every * m2;
  if (lcm == 1) return "every polyline";
  // r = offset1 + every1 t with every1 t = offset2 - offset1 (mod every2), i.e.
  // m1 t = (offset2 - offset1) / g (mod m2): t = that times the inverse of m1 mod m2.
  long long r0 = m2, r1 = m1 % m2, s0 = 0, s1 = 1;  // extended Euclid: s1 m1 = r1 (mod m2)
  while (r1 != 0) {
    const long long q = r0 / r1;
    r0 = std::exchange(r1, r0 - q * r1);
    s0 = std::exchange(s1, s0 - q * s1);
  }
  const long long inverse = ((s0 % m2) + m2) % m2;
  const long long d = (((b.offset - a.offset) / g) % m2 + m2) % m2;
  const long long t = d * inverse % m2;  // both < m2 <= INT_MAX: no overflow
  const long long r = (a.offset + a.every * t) % lcm;
  return "the polylines with index " + std::to_string(r) + " mod " + std::to_string(lcm);
}

void readProperties(const JsonNode& root, JobSpec& job) {
  const auto props = root.find("properties");
  if (!props) return;
  props->requireArray();
  for (size_t k = 0; k < props->size(); ++k) {
    const JsonNode p = (*props)[k];
    p.requireObject({"family", "property", "every", "offset", "weight", "form", "curve"});
    PropertySpec s;
    s.family = p.get("family", "1, 2 or 3").toInt(1, 3, "1, 2 or 3");
    s.property = p.get("property", "one of " + listChoices(polylineProperties()))
                     .toChoice(polylineProperties());
    if (const auto e = p.find("every")) s.every = e->toInt(1, std::numeric_limits<int>::max());
    if (const auto o = p.find("offset"))
      s.offset = o->toInt(0, s.every - 1,
                          "an integer >= 0 and < every (" + std::to_string(s.every) +
                              (p.has("every") ? "" : ", the default") + ")");
    if (const auto w = p.find("weight")) s.weight = w->toPositive();
    if (const auto f = p.find("form")) {
      if (s.property != "planar")
        f->fail("no form for property \"" + s.property + "\" (it is for \"planar\")",
                describeJson(f->json()));
      s.form = f->toChoice({"plane", "local"});
    }
    if (const auto c = p.find("curve")) {
      if (s.property != "congruent")
        c->fail("no curve for property \"" + s.property + "\" (it is for \"congruent\")",
                describeJson(c->json()));
      if (c->json().is_string() && c->json().get<std::string>() == "each-other")
        s.curveEachOther = true;
      else
        s.curveFile =
            resolveFile(*c, job.file.parent_path(), {".json"}, "\"each-other\" or a curve file");
    } else if (s.property == "congruent") {
      p.failMissing("curve", "a master curve file (.json) or \"each-other\"");
    }

    for (size_t q = 0; q < job.properties.size(); ++q) {
      const PropertySpec& o = job.properties[q];
      if (o.family != s.family || !selectionsOverlap(o, s)) continue;
      const std::string other = "properties[" + std::to_string(q) + "]";
      if (o.property == s.property && o.every == s.every && o.offset == s.offset)
        p.fail("one entry per family, property and selection",
               "a repeat of " + other + " (family " + std::to_string(s.family) + ", " + s.property +
                   ", " + selectionText(s) + ")");
      const bool hv = (o.property == "horizontal" && s.property == "vertical") ||
                      (o.property == "vertical" && s.property == "horizontal");
      if (hv)
        p.get("property", "")
            .fail("a property compatible with " + other + " (" + o.property + " on family " +
                      std::to_string(o.family) + ", " + selectionText(o) + ")",
                  "\"" + s.property + "\" on overlapping polylines (" + selectionText(s) +
                      "; both select " + sharedIndicesText(o, s) + ")");
    }
    job.properties.push_back(s);
  }
}

void readFairing(const JsonNode& root, JobSpec& job) {
  const auto fair = root.find("fairing");
  if (!fair) {
    job.fairing = {FairingSpec{}};  // {families [1,2,3], order 3, weight 0.01}
    return;
  }
  fair->requireArray();
  job.fairing.clear();
  for (size_t k = 0; k < fair->size(); ++k) {
    const JsonNode f = (*fair)[k];
    f.requireObject({"family", "order", "weight"});
    FairingSpec s;
    if (const auto fam = f.find("family")) {
      const std::string expected = "1, 2, 3 or a non-empty array of them";
      s.families.clear();
      if (fam->json().is_array()) {
        fam->requireArray(1, expected);
        for (size_t q = 0; q < fam->size(); ++q) {
          const int r = (*fam)[q].toInt(1, 3, "1, 2 or 3");
          if (std::find(s.families.begin(), s.families.end(), r) != s.families.end())
            (*fam)[q].fail("each family once", "family " + std::to_string(r) + " again");
          s.families.push_back(r);
        }
      } else {
        s.families.push_back(fam->toInt(1, 3, expected));
      }
    }
    if (const auto o = f.find("order")) s.order = o->toInt(2, 3, "2 or 3");
    if (const auto w = f.find("weight")) s.weight = w->toPositive();
    for (size_t q = 0; q < job.fairing.size(); ++q) {
      const FairingSpec& o = job.fairing[q];
      if (o.order != s.order) continue;
      for (int r : s.families)
        if (std::find(o.families.begin(), o.families.end(), r) != o.families.end())
          f.fail("families not already faired with order " + std::to_string(s.order) +
                     " by fairing[" + std::to_string(q) + "]",
                 "family " + std::to_string(r) + " again");
    }
    job.fairing.push_back(std::move(s));
  }
}

void readProximity(const JsonNode& root, JobSpec& job) {
  const auto prox = root.find("proximity");
  if (!prox) return;
  prox->requireObject({"mode", "weight", "samples"});
  ProximitySpec& p = job.proximity;
  p.enabled = true;
  if (const auto m = prox->find("mode")) {
    p.mode = m->toChoice({"web-to-reference", "reference-to-web"});
    p.modeGiven = true;
  }
  if (const auto w = prox->find("weight")) p.weight = w->toPositive();
  if (const auto s = prox->find("samples")) {
    if (p.modeGiven && p.mode != "reference-to-web")
      s->fail("no samples for mode \"" + p.mode + "\" (they are for \"reference-to-web\")",
              describeJson(s->json()));
    p.samples = s->toInt(1, kMaxVertices);
  }
  if (!hasSurface(job))
    prox->fail("no proximity term without reference.surface", "a proximity block");
}

void readBoundary(const JsonNode& root, JobSpec& job) {
  const auto bnd = root.find("boundary");
  if (!bnd) return;
  bnd->requireObject({"mode", "weight", "samples", "trim"});
  BoundarySpec& b = job.boundary;
  b.enabled = true;
  if (const auto m = bnd->find("mode")) {
    b.mode = m->toChoice({"closest", "tangent", "on-web"});
    b.modeGiven = true;
    if (job.reference.evolution() && b.mode == "on-web")
      m->fail("\"closest\" or \"tangent\" with reference.base (the base curve is the first rim)",
              "\"on-web\"");
  }
  if (const auto w = bnd->find("weight")) b.weight = w->toPositive();
  if (const auto s = bnd->find("samples")) {
    if (b.modeGiven && b.mode == "tangent")
      s->fail("no samples for mode \"tangent\" (they are for \"closest\" and \"on-web\")",
              describeJson(s->json()));
    b.samples = s->toInt(1, kMaxVertices);
  }
  if (const auto t = bnd->find("trim")) {
    if (job.reference.evolution())
      t->fail("no trim with reference.base (the web ends at its base curve)",
              describeJson(t->json()));
    b.trim = t->toBool();
    b.trimGiven = true;
  }
  if (!hasBoundaryCurve(job))
    bnd->fail("no boundary term without reference.boundary", "a boundary block");
}

void readGuides(const JsonNode& root, JobSpec& job) {
  const auto g = root.find("guides");
  if (!g) return;
  g->requireObject({"weight", "samples"});
  if (job.reference.guides.empty())
    g->fail("no guides block without reference.guides", "a guides block");
  if (const auto w = g->find("weight")) job.guides.weight = w->toPositive();
  if (const auto s = g->find("samples")) job.guides.samples = s->toInt(2, kMaxVertices);
}

void readSolver(const JsonNode& root, JobSpec& job) {
  const auto sol = root.find("solver");
  if (!sol) return;
  sol->requireObject({"max_iterations", "time_limit_s", "function_tolerance", "gradient_tolerance",
                      "step_tolerance", "initial_lambda", "targets", "linear_solver",
                      "pcg_tolerance", "pcg_model_tolerance", "pcg_preconditioner", "levels",
                      "coarse_iterations", "stop"});
  SolverSpec& s = job.solver;
  if (const auto v = sol->find("max_iterations")) s.maxIterations = v->toInt(1, 100'000'000);
  if (const auto v = sol->find("time_limit_s")) s.timeLimitS = v->toPositive();
  if (const auto v = sol->find("function_tolerance")) s.functionTolerance = v->toPositive();
  if (const auto v = sol->find("gradient_tolerance")) s.gradientTolerance = v->toPositive();
  if (const auto v = sol->find("step_tolerance")) s.stepTolerance = v->toPositive();
  if (const auto v = sol->find("initial_lambda")) s.initialLambda = v->toPositive();
  if (const auto v = sol->find("levels")) s.levels = v->toInt(1, 8);
  if (const auto v = sol->find("coarse_iterations")) s.coarseIterations = v->toInt(1, 100'000'000);
  if (const auto v = sol->find("stop"))
    s.stopWhenFiguresStall = v->toChoice({"figures", "energy"}) == "figures";
  if (const auto v = sol->find("linear_solver"))
    s.linearSolver = v->toChoice({"auto", "direct", "pcg"});
  if (const auto v = sol->find("pcg_model_tolerance")) {
    s.pcgModelTolerance = v->toFinite();
    if (!(s.pcgModelTolerance >= 0.0 && s.pcgModelTolerance < 1.0))
      v->fail("a number in [0, 1)", describeJson(v->json()));
  }
  if (const auto v = sol->find("pcg_preconditioner"))
    s.pcgPreconditioner = v->toChoice({"vertex-decoupled", "block-jacobi"});
  if (const auto v = sol->find("pcg_tolerance")) {
    s.pcgTolerance = v->toPositive();
    if (s.pcgTolerance >= 1.0) v->fail("a number in (0, 1)", describeJson(v->json()));
  }
  if (const auto t = sol->find("targets")) {
    t->requireObject({"max_kappa_g", "planarity", "circularity", "fairness_ii", "fairness_iii",
                      "proximity", "boundary", "guides"});
    for (const char* f : {"max_kappa_g", "planarity", "circularity", "fairness_ii", "fairness_iii",
                          "proximity", "boundary", "guides"})
      if (const auto v = t->find(f)) s.targets.emplace_back(f, v->toPositive());
  }
}

void readExport(const JsonNode& root, const std::string& name, JobSpec& job) {
  const auto ex = root.find("export");
  if (!ex) return;
  // The fabrication options (io/cad/README.md) are validated by their own parser.
  const cad::ExportOptions options = cad::parseExportOptions(ex->json(), name);
  ExportSpec& e = job.exportSpec;
  e.present = true;
  e.block = ex->json().dump();
  e.step = options.step;
  e.iges = options.iges;
  if (options.profiles) {
    e.profiles = ProfileSpec{options.profiles->depth, options.profiles->thickness};
  }
}

// The keys a job leaves out get the value that works best for what it references (io/README.md,
// "Defaults"): what a tuned job would set, so that a job naming only properties, weights and
// references gets the tuned result. Each choice is recorded in job.chosenDefaults.
void chooseDefaults(const JsonNode& root, JobSpec& job) {
  auto chose = [&](const std::string& key, const std::string& value, const std::string& why) {
    job.chosenDefaults.push_back(key + ": " + value + " (" + why + ")");
  };
  const bool footprint = job.lattice.domain == "footprint";
  const bool cylinder = job.lattice.domain == "cylinder";
  const bool fromFile = job.init.method == "file" || job.init.method == "planar-web";
  BoundarySpec& b = job.boundary;
  if (job.reference.evolution() && !b.enabled) {
    b.enabled = true;
    chose("boundary", "{}", "an evolution's first rim follows its base curve (reference.base)");
  }
  if (b.enabled && !b.modeGiven) {
    // A footprint lattice can reach past the curve: the paper's f_bdry (the curve on the web,
    // Sec. 3), which lets the web slide along it; a cylinder's rims are its boundary polylines
    // (Fig. 9, Example 6), held by tangent lines; a fixed domain ends where it ends.
    b.mode = footprint && !fromFile ? "on-web" : cylinder ? "tangent" : "closest";
    chose("boundary.mode", b.mode,
          footprint && !fromFile ? "a footprint lattice reaches past the curve, which is to lie on "
                                   "the web (paper Sec. 3, f_bdry)"
          : cylinder             ? "a cylinder's rims are its boundary polylines (paper Fig. 9)"
                                 : "the lattice's boundary polyline follows the curve");
    if (b.mode == "tangent" && b.samples > 0)
      JsonNode(root.json(), root.file(), "boundary.samples")
          .fail(
              "no samples for mode \"tangent\" (chosen for a cylinder; they are for "
              "\"closest\" and \"on-web\")",
              std::to_string(b.samples));
  }
  const bool onWeb = b.enabled && b.mode == "on-web";
  if (footprint && !fromFile && !job.lattice.marginGiven && onWeb) {
    job.lattice.margin = kDefaultMargin;
    chose("lattice.margin", "3",
          "the web reaches 3 edge lengths past the boundary curve, so the curve lies inside it");
  }
  if (onWeb && !b.trimGiven && job.lattice.margin > 0.0) {
    b.trim = true;
    chose("boundary.trim", "true",
          "the part past the curve (the margin) is not part of the design");
  }
  ProximitySpec& p = job.proximity;
  if (p.enabled && !p.modeGiven) {
    // A web reaching past the reference's own border cannot have its vertices on the reference:
    // the reference is to lie on the web instead (the other form of f_prox, Fig. 11 caption).
    const bool pastBorder = onWeb && job.reference.boundaryIsSurfaceBoundary;
    p.mode = pastBorder ? "reference-to-web" : "web-to-reference";
    chose("proximity.mode", p.mode,
          pastBorder ? "the web reaches past the reference's border, so the reference is to lie "
                       "on the web"
                     : "the web's vertices are to lie on the reference");
    if (p.mode != "reference-to-web" && p.samples > 0)
      JsonNode(root.json(), root.file(), "proximity.samples")
          .fail(
              "no samples for mode \"web-to-reference\" (chosen; they are for "
              "\"reference-to-web\")",
              std::to_string(p.samples));
  }
  if (!job.init.methodGiven && !fromFile && !job.reference.surface.empty() && !cylinder) {
    // The flat lattice moved along one direction onto the surface is a trivial planar web
    // (a parallel projection of a line web, paper Sec. 2), and the optimizer stays at it: a job
    // that asks for planar polylines starts from closest points instead, which are not.
    const bool planar = std::any_of(job.properties.begin(), job.properties.end(),
                                    [](const PropertySpec& s) { return s.property == "planar"; });
    if (planar) {
      job.init.method = "closest";
      chose("init.method", "closest",
            "planar polylines: a start that is not a trivial planar web (paper Sec. 2, Fig. 4)");
    }
  }
}

}  // namespace

int levelsFor(int vertices, int minCoarseVertices) {
  // Each coarser lattice has about a quarter of the vertices; below ~400 a level no longer
  // shapes the web, and the coarsest solve should be cheap. Measured (io/README.md, Defaults).
  int levels = 1;
  for (long long n = vertices / 4; n >= minCoarseVertices && levels < 8; n /= 4) ++levels;
  return levels;
}

JobSpec parseJob(const std::string& text, const fs::path& file) {
  const std::string name = file.string();
  const Json doc = parseJsonText(text, name);
  const JsonNode root(doc, name);
  root.requireFormat(kFormat);
  root.requireObject({"format", "name", "description", "units", "reference", "lattice", "init",
                      "properties", "fairing", "proximity", "boundary", "guides", "solver",
                      "export"});

  JobSpec job;
  job.file = fs::absolute(file).lexically_normal();
  const fs::path baseDir = job.file.parent_path();
  job.name = file.stem().string();
  if (const auto n = root.find("name")) job.name = n->toNonEmptyString();
  if (const auto d = root.find("description")) job.description = d->toString();
  if (const auto u = root.find("units")) job.units = u->toChoice(knownUnits());

  readReference(root, baseDir, job);
  readInit(root, baseDir, job);
  readLattice(root, job);
  if (job.lattice.domain == "cylinder" && job.init.method == "pca-plane")
    JsonNode(doc, name, "init.method")
        .fail("\"project\" for domain \"cylinder\" (a closed cylinder cannot lie in a plane)",
              "\"pca-plane\"");
  readProperties(root, job);
  readFairing(root, job);
  readProximity(root, job);
  readBoundary(root, job);
  readGuides(root, job);
  readSolver(root, job);
  readExport(root, name, job);
  chooseDefaults(root, job);
  return job;
}

JobSpec readJob(const fs::path& file) {
  return parseJob(readTextFile(file, "a readable job file"), file);
}

}  // namespace hexweb::io
