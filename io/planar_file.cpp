#include "io/planar_file.h"

#include <cmath>
#include <sstream>

#include "io/job.h"
#include "io/json_reader.h"

namespace hexweb::io {
namespace {

namespace fs = std::filesystem;

Eigen::Vector3d readPoint(const JsonNode& n) {
  n.requireArray(0, "[x, y, z]");
  if (n.size() != 3) n.failValue("[x, y, z]");
  return {n[0].toFinite(), n[1].toFinite(), n[2].toFinite()};
}

std::array<double, 2> readRange(const JsonNode& n) {
  n.requireArray(0, "[lo, hi]");
  if (n.size() != 2) n.failValue("[lo, hi] with lo < hi");
  const std::array<double, 2> r{n[0].toFinite(), n[1].toFinite()};
  if (!(r[0] < r[1])) n.failValue("[lo, hi] with lo < hi");
  return r;
}

planar::NormalPlaneFamily readCurve(const JsonNode& n) {
  n.requireObject({"degree", "poles", "knots", "multiplicities"});
  const JsonNode polesNode = n.get("poles", "an array of [x, y, z] poles");
  polesNode.requireArray(2, "an array of at least 2 [x, y, z] poles");
  std::vector<Eigen::Vector3d> poles;
  for (size_t i = 0; i < polesNode.size(); ++i) poles.push_back(readPoint(polesNode[i]));
  const bool hasKnots = n.has("knots"), hasMults = n.has("multiplicities");
  if (hasKnots != hasMults)
    n.fail("both \"knots\" and \"multiplicities\" or neither (Bezier)",
           hasKnots ? "only knots" : "only multiplicities");
  try {
    if (!hasKnots) {
      if (auto d = n.find("degree")) {
        const int deg = d->toInt(1, 25);
        if (deg != static_cast<int>(poles.size()) - 1)
          d->fail("poles - 1 = " + std::to_string(poles.size() - 1) + " for a Bezier curve",
                  std::to_string(deg));
      }
      return planar::NormalPlaneFamily::bezier(poles);
    }
    const int degree = n.get("degree", "the degree (integer >= 1)").toInt(1, 25);
    const JsonNode kn = n.get("knots", ""), mn = n.get("multiplicities", "");
    kn.requireArray(2, "an array of at least 2 knots");
    mn.requireArray(2, "an array of at least 2 multiplicities");
    if (kn.size() != mn.size())
      mn.fail("as many multiplicities as knots (" + std::to_string(kn.size()) + ")",
              std::to_string(mn.size()));
    std::vector<double> knots;
    std::vector<int> mults;
    for (size_t i = 0; i < kn.size(); ++i) {
      knots.push_back(kn[i].toFinite());
      if (i > 0 && !(knots[i] > knots[i - 1])) kn[i].failValue("a knot greater than the previous");
      mults.push_back(mn[i].toInt(1, degree + 1));
    }
    return planar::NormalPlaneFamily::bspline(degree, poles, knots, mults);
  } catch (const std::invalid_argument& e) {
    n.fail("a valid curve", e.what());
  }
}

// Reads the planar keys of `root` (shared by both formats).
PlanarFile readPlanar(const JsonNode& root, const fs::path& file, bool allowPlanes) {
  PlanarFile P;
  P.file = file;
  if (auto n = root.find("name")) P.name = n->toString();
  if (auto n = root.find("units")) P.units = n->toChoice(knownUnits());
  const bool hasCurves = root.has("curves"), hasPlanes = root.has("planes");
  if (hasCurves == hasPlanes)
    root.fail(allowPlanes ? "exactly one of \"curves\" and \"planes\"" : "\"curves\"",
              hasCurves ? "both" : "neither");
  if (hasPlanes && !allowPlanes) root.fail("\"curves\" (a deformation needs curves)", "\"planes\"");
  const double c = root.get("c", "the constant c of u+v+w = c").toFinite();
  const auto domainNode = root.find("domain");
  if (domainNode) domainNode->requireObject({"u", "v", "w"});
  if (hasCurves) {
    const JsonNode cn = root.get("curves", "");
    cn.requireArray(0, "an array of 3 curves");
    if (cn.size() != 3) cn.failValue("an array of 3 curves");
    std::vector<planar::NormalPlaneFamily> curves;
    for (size_t r = 0; r < 3; ++r) curves.push_back(readCurve(cn[r]));
    P.surface.emplace(std::array<planar::NormalPlaneFamily, 3>{curves[0], curves[1], curves[2]}, c);
    if (domainNode && domainNode->has("w"))
      domainNode->get("w", "").fail("no \"w\" (w runs over the third curve's range)", "a w range");
    std::array<double, 2> u{curves[0].first(), curves[0].last()};
    std::array<double, 2> v{curves[1].first(), curves[1].last()};
    if (domainNode) {
      if (auto n = domainNode->find("u")) u = readRange(*n);
      if (auto n = domainNode->find("v")) v = readRange(*n);
    }
    try {
      P.domain = P.surface->domain(u, v);
    } catch (const std::invalid_argument& e) {
      (domainNode ? *domainNode : root).fail("a domain inside the curves' ranges", e.what());
    }
    P.planes = planar::PlaneWeb::fromSurface(*P.surface);
  } else {
    const JsonNode pn = root.get("planes", "");
    pn.requireArray(0, "an array of 3 plane families");
    if (pn.size() != 3) pn.failValue("an array of 3 plane families");
    std::vector<planar::PlaneFamily> fams;
    for (size_t r = 0; r < 3; ++r) {
      pn[r].requireObject({"pencil"});
      const JsonNode pen = pn[r].get("pencil", "a pencil { point, axis, angle0, step }");
      pen.requireObject({"point", "axis", "angle0", "step"});
      const Eigen::Vector3d point = readPoint(pen.get("point", "[x, y, z]"));
      const JsonNode axisNode = pen.get("axis", "a non-zero [x, y, z]");
      const Eigen::Vector3d axis = readPoint(axisNode);
      if (!(axis.norm() > 0)) axisNode.failValue("a non-zero [x, y, z]");
      fams.push_back(planar::PlaneFamily::pencil(
          point, axis, pen.get("angle0", "an angle in radians").toFinite(),
          pen.get("step", "an angle in radians").toFinite()));
    }
    P.planes = planar::PlaneWeb{{fams[0], fams[1], fams[2]}, c};
    if (!domainNode) root.failMissing("domain", "{ \"u\", \"v\", \"w\" } ranges");
    P.domain.c = c;
    P.domain.u = readRange(domainNode->get("u", "[u0, u1]"));
    P.domain.v = readRange(domainNode->get("v", "[v0, v1]"));
    P.domain.w = readRange(domainNode->get("w", "[w0, w1]"));
    const auto& D = P.domain;
    if (!(D.u[0] + D.v[0] + D.w[0] < c && c < D.u[1] + D.v[1] + D.w[1]))
      domainNode->failValue("ranges whose box the plane u+v+w = c meets");
  }
  P.h = (P.domain.u[1] - P.domain.u[0]) / 20.0;
  if (auto n = root.find("h")) {
    P.h = n->toPositive();
    const double cells =
        (P.domain.u[1] - P.domain.u[0]) / P.h * (P.domain.v[1] - P.domain.v[0]) / P.h;
    if (cells > 4e6) n->failValue("a step giving at most 4e6 lattice cells");
    if (cells < 1) n->failValue("a step smaller than the domain");
  }
  return P;
}

std::array<int, 2> readGrid(const JsonNode& n, int lo, int hi) {
  n.requireArray(0, "[n1, n2]");
  if (n.size() != 2) n.failValue("[n1, n2]");
  return {n[0].toInt(lo, hi), n[1].toInt(lo, hi)};
}

}  // namespace

PlanarFile parsePlanarFile(const std::string& text, const fs::path& file) {
  const Json doc = parseJsonText(text, file.string());
  const JsonNode root(doc, file.string());
  root.requireObject({"format", "name", "units", "curves", "planes", "c", "domain", "h"});
  const JsonNode fmt = root.get("format", "\"hexweb-planar/1\"");
  if (fmt.toString() != "hexweb-planar/1") fmt.failValue("\"hexweb-planar/1\"");
  return readPlanar(root, file, true);
}

PlanarFile readPlanarFile(const fs::path& file) {
  return parsePlanarFile(readTextFile(file, "a readable planar web file"), file);
}

DeformFile parseDeformFile(const std::string& text, const fs::path& file) {
  const Json doc = parseJsonText(text, file.string());
  const JsonNode root(doc, file.string());
  root.requireObject({"format", "name", "units", "curves", "c", "domain", "h", "targets", "weights",
                      "auxiliary", "fairing", "epsilon", "solver"});
  const JsonNode fmt = root.get("format", "\"hexweb-deform/1\"");
  if (fmt.toString() != "hexweb-deform/1") fmt.failValue("\"hexweb-deform/1\"");
  DeformFile F;
  F.planar = readPlanar(root, file, false);
  deform::Options& o = F.options;
  const JsonNode tn = root.get("targets", "an array of { \"uv\", \"point\" }");
  tn.requireArray(1, "a non-empty array of { \"uv\", \"point\" }");
  for (size_t i = 0; i < tn.size(); ++i) {
    tn[i].requireObject({"uv", "point"});
    deform::Target t;
    const JsonNode uv = tn[i].get("uv", "[u, v]");
    uv.requireArray(0, "[u, v]");
    if (uv.size() != 2) uv.failValue("[u, v]");
    t.uv = {uv[0].toFinite(), uv[1].toFinite()};
    if (!F.planar.domain.contains(t.uv[0], t.uv[1], 1e-12)) {
      const auto& D = F.planar.domain;
      std::ostringstream s;
      s << "(u, v) inside the domain (u in [" << D.u[0] << ", " << D.u[1] << "], v in [" << D.v[0]
        << ", " << D.v[1] << "], w = c-u-v in [" << D.w[0] << ", " << D.w[1] << "])";
      uv.failValue(s.str());
    }
    t.point = readPoint(tn[i].get("point", "[x, y, z]"));
    F.targets.push_back(t);
  }
  if (auto w = root.find("weights")) {
    w->requireObject({"mode", "alpha", "beta"});
    if (auto m = w->find("mode"))
      o.weightMode = m->toChoice({"parametric", "euclidean"}) == "parametric"
                         ? deform::WeightMode::kParametric
                         : deform::WeightMode::kEuclidean;
    if (auto a = w->find("alpha")) {
      o.alpha = a->toFinite();
      if (!(o.alpha > 0 && o.alpha <= 1)) a->failValue("alpha in (0, 1]");
    }
    if (auto b = w->find("beta")) {
      o.beta = b->toFinite();
      if (!(o.beta >= 0 && o.beta <= o.alpha)) b->failValue("beta in [0, alpha]");
    }
  }
  if (auto a = root.find("auxiliary")) o.auxiliary = readGrid(*a, 2, 200);
  if (auto f = root.find("fairing")) {
    f->requireObject({"samples", "order", "weight"});
    if (auto o2 = f->find("order")) o.fairingOrder = o2->toInt(2, 3, "2 or 3");
    if (auto s = f->find("samples")) {
      o.fairingSamples = readGrid(*s, o.fairingOrder + 1, 2000);
    }
    if (auto wt = f->find("weight")) {
      o.fairingWeight = wt->toFinite();
      if (!(o.fairingWeight >= 0)) wt->failValue("a weight >= 0");
    }
  }
  if (auto e = root.find("epsilon")) {
    o.epsilon = e->toFinite();
    if (!(o.epsilon >= 0)) e->failValue("epsilon >= 0 (0 = automatic)");
  }
  if (auto s = root.find("solver")) {
    s->requireObject({"max_evaluations", "time_limit_s", "relative_tolerance"});
    if (auto m = s->find("max_evaluations")) o.maxEvaluations = m->toInt(1, 1000000);
    if (auto t = s->find("time_limit_s")) o.timeLimitS = t->toPositive();
    if (auto r = s->find("relative_tolerance")) {
      o.relativeTolerance = r->toPositive();
      if (!(o.relativeTolerance < 1)) r->failValue("a tolerance in (0, 1)");
    }
  }
  std::string why;
  if (!o.isValid(&why)) root.fail("valid deformation options", why);
  return F;
}

DeformFile readDeformFile(const fs::path& file) {
  return parseDeformFile(readTextFile(file, "a readable deformation file"), file);
}

std::string planarToJson(const planar::PlanarWebSurface& web, const planar::ParameterDomain& D,
                         double h, const std::string& name, const std::string& units) {
  Json curves = Json::array();
  for (int r = 0; r < 3; ++r) {
    const auto& C = web.curve(r);
    Json poles = Json::array();
    for (const auto& p : C.poles()) poles.push_back({p.x(), p.y(), p.z()});
    Json knots = Json::array(), mults = Json::array();
    for (int k = 1; k <= C.curve()->NbKnots(); ++k) {
      knots.push_back(C.curve()->Knot(k));
      mults.push_back(C.curve()->Multiplicity(k));
    }
    curves.push_back(
        {{"degree", C.degree()}, {"poles", poles}, {"knots", knots}, {"multiplicities", mults}});
  }
  Json j = {{"format", "hexweb-planar/1"},
            {"curves", curves},
            {"c", web.c()},
            {"domain", {{"u", {D.u[0], D.u[1]}}, {"v", {D.v[0], D.v[1]}}}},
            {"h", h}};
  if (!name.empty()) j["name"] = name;
  j["units"] = units;
  return j.dump(1) + "\n";
}

planar::NormalPlaneFamily readPlanarCurve(const JsonNode& curve) { return readCurve(curve); }

}  // namespace hexweb::io
