#include "io/report_html.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "io/report.h"
#include "io/viewer/viewer_assets.h"

namespace hexweb::io {

namespace {

using nlohmann::json;

bool has(const lattice::PolylineInfo* info, const char* p) {
  return info &&
         std::find(info->properties.begin(), info->properties.end(), p) != info->properties.end();
}

void raise(std::optional<double>& slot, double v) { slot = slot ? std::max(*slot, v) : v; }

json opt(const std::optional<double>& v) {
  return v ? json(static_cast<float>(*v)) : json(nullptr);
}

// Coordinates relative to `origin` as integers in units of `step` (the page multiplies them
// back): a third of the text of floats, so a 13k-vertex page parses in a fraction of the time.
json pointsJson(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& origin,
                double step) {
  json a = json::array();
  for (const auto& p : pts)
    for (int c = 0; c < 3; ++c) a.push_back(std::llround((p[c] - origin[c]) / step));
  return a;
}

std::string htmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '@':
        out += "&#64;";
        break;  // no placeholder can come in with the title
      default:
        out += c;
    }
  }
  return out;
}

std::string base64(std::string_view bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t k = 0; k < bytes.size(); k += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - k);
    unsigned v = 0;
    for (size_t b = 0; b < 3; ++b)
      v = v << 8 | (b < n ? static_cast<unsigned char>(bytes[k + b]) : 0u);
    for (size_t c = 0; c < 4; ++c) out += c <= n ? digits[(v >> (18 - 6 * c)) & 63] : '=';
  }
  return out;
}

void replaceOnce(std::string& s, const std::string& key, const std::string& value) {
  const size_t at = s.find(key);
  if (at == std::string::npos)
    throw std::logic_error("report.html template: placeholder " + key + " missing");
  s.replace(at, key.size(), value);
}

}  // namespace

const std::vector<std::array<double, 3>>& heatStops() {
  static const std::vector<std::array<double, 3>> stops = {{0.19, 0.21, 0.58},
                                                           {0.13, 0.53, 0.84},
                                                           {0.30, 0.74, 0.45},
                                                           {0.98, 0.80, 0.18},
                                                           {0.84, 0.13, 0.11}};
  return stops;
}

std::array<std::vector<PolylineFigures>, 3> polylineFigures(
    const lattice::Web& web, const std::vector<double>* vertexDistance) {
  const lattice::Lattice& L = web.lattice;
  const Eigen::MatrixX3d& V = web.V;
  std::array<std::vector<PolylineFigures>, 3> out;
  for (int r = 1; r <= 3; ++r) {
    const auto& pls = L.polylines(r);
    auto& figs = out[r - 1];
    figs.resize(pls.size());
    tbb::parallel_for(size_t{0}, pls.size(), [&](size_t k) {
      const lattice::Polyline& pl = pls[k];
      const lattice::PolylineInfo* info =
          k < web.info[r - 1].size() ? &web.info[r - 1][k] : nullptr;
      PolylineFigures& f = figs[k];
      const int n = static_cast<int>(pl.vertices.size());
      std::vector<Eigen::Vector3d> pts;
      for (int v : pl.vertices) pts.push_back(V.row(v).transpose());
      for (int v : pl.vertices)
        if (L.isInterior(v)) raise(f.kappaG, analysis::geodesicCurvature(L, V, v, r));
      // As analysis::measureQuality judges it: horizontal/vertical polylines by those figures.
      const bool hor = has(info, "horizontal"), ver = has(info, "vertical");
      if (n >= 3) {
        if (has(info, "planar") || !(hor || ver)) raise(f.planarity, analysis::planarityOf(pts));
        if (hor) raise(f.planarity, analysis::horizontalityOf(pts));
        if (ver) raise(f.planarity, analysis::verticalityOf(pts));
      }
      if (n >= 4) f.circularity = analysis::circularityOf(pts);
      const auto at = [&](int s) { return pts[((s % n) + n) % n]; };
      const int stencils2 = pl.closed ? n : n - 2, stencils3 = pl.closed ? (n >= 4 ? n : 0) : n - 3;
      for (int s = 0; s < stencils2; ++s)
        raise(f.fairnessII, (at(s) - 2.0 * at(s + 1) + at(s + 2)).norm());
      for (int s = 0; s < stencils3; ++s)
        raise(f.fairnessIII, (at(s) - 3.0 * at(s + 1) + 3.0 * at(s + 2) - at(s + 3)).norm());
      if (vertexDistance)
        for (int v : pl.vertices) raise(f.distance, (*vertexDistance)[v]);
    });
  }
  return out;
}

std::string reportHtml(const lattice::Web& web, const analysis::QualityReport& q,
                       const reference::Surface* surface, const reference::BoundaryCurve* boundary,
                       const std::string& title, const lattice::Web* untrimmed,
                       const cad::Repetition* repetition,
                       const std::vector<const reference::BoundaryCurve*>& guides) {
  const lattice::Lattice& L = web.lattice;
  const Eigen::MatrixX3d& V = web.V;
  const int nv = L.numVertices();
  if (nv == 0) throw std::invalid_argument("reportHtml: the web has no vertex");
  if (V.rows() != nv) throw std::invalid_argument("reportHtml: web.V has the wrong number of rows");
  const Eigen::Vector3d origin =
      0.5 * (V.colwise().minCoeff() + V.colwise().maxCoeff()).transpose();
  const double diag = q.bboxDiagonal > 0.0 ? q.bboxDiagonal : 1.0;
  // 2^-20 of the diagonal (35 µm on a 35 m web) for positions; 1/16 of it for distances.
  const double step = diag / 1048576.0, distanceStep = step / 16.0;

  std::vector<double> distance;
  if (surface) {
    distance.resize(nv);
    tbb::parallel_for(
        0, nv, [&](int v) { distance[v] = surface->closest(V.row(v).transpose()).distance; });
  }
  const auto figs = polylineFigures(web, surface ? &distance : nullptr);

  json d;
  d["format"] = "hexweb-report/1";
  d["title"] = title;
  d["units"] = web.units;
  d["origin"] = {origin.x(), origin.y(), origin.z()};
  d["scale"] = step;
  d["distanceScale"] = distanceStep;
  std::vector<Eigen::Vector3d> pts(nv);
  for (int v = 0; v < nv; ++v) pts[v] = V.row(v).transpose();
  d["vertices"] = pointsJson(pts, origin, step);
  if (surface) {
    json vd = json::array();
    for (double x : distance) vd.push_back(std::llround(x / distanceStep));
    d["vertexDistance"] = vd;
  } else {
    d["vertexDistance"] = nullptr;
  }

  // Repetition classes: the member (and rib) class of each polyline that is an exported member.
  std::map<std::array<int, 3>, int> memberOf;  // (family, index, part) -> member
  std::vector<int> ribOfMember;
  if (repetition) {
    for (size_t m = 0; m < repetition->memberRefs.size(); ++m) {
      const auto& ref = repetition->memberRefs[m];
      memberOf[{ref.family, ref.index, ref.part}] = static_cast<int>(m);
    }
    ribOfMember.assign(repetition->memberRefs.size(), -1);
    for (size_t k = 0; k < repetition->ribMember.size(); ++k)
      ribOfMember[repetition->ribMember[k]] = static_cast<int>(k);
  }

  json pls = json::array();
  for (int r = 1; r <= 3; ++r) {
    const bool fair2 = q.fairnessII.family[r - 1].has_value();
    const bool fair3 = q.fairnessIII.family[r - 1].has_value();
    for (size_t k = 0; k < L.polylines(r).size(); ++k) {
      const lattice::Polyline& pl = L.polylines(r)[k];
      const lattice::PolylineInfo* info =
          k < web.info[r - 1].size() ? &web.info[r - 1][k] : nullptr;
      const PolylineFigures& f = figs[r - 1][k];
      // Vertex ids as differences (mostly 1 or a row length): a third of the text.
      json ids = json::array();
      for (size_t s = 0; s < pl.vertices.size(); ++s)
        ids.push_back(s ? pl.vertices[s] - pl.vertices[s - 1] : pl.vertices[0]);
      json p = {{"family", r},
                {"index", pl.index},
                {"part", pl.part},
                {"closed", pl.closed},
                {"vertexSteps", std::move(ids)}};
      p["properties"] = info ? json(info->properties) : json::array();
      // Which figures were asked of this polyline (the ones measureQuality reports).
      json asked = json::array();
      if (has(info, "geodesic")) asked.push_back("kappa_g");
      if (has(info, "planar") || has(info, "horizontal") || has(info, "vertical"))
        asked.push_back("planarity");
      if (has(info, "circular")) asked.push_back("circularity");
      if (fair2) asked.push_back("fairness_ii");
      if (fair3) asked.push_back("fairness_iii");
      if (surface) asked.push_back("distance");
      p["asked"] = asked;
      if (repetition) {
        // Class numbers 1.. (0: not an exported member / no rib), as the classes are numbered.
        const auto it = memberOf.find({r, pl.index, pl.part});
        const int m = it == memberOf.end() ? -1 : it->second;
        p["class"] = m >= 0 ? repetition->members.classOf[m] + 1 : 0;
        const int rb = m >= 0 ? ribOfMember[m] : -1;
        p["ribClass"] = rb >= 0 ? repetition->ribs.classOf[rb] + 1 : 0;
      }
      p["values"] = {{"kappa_g", opt(f.kappaG)},           {"planarity", opt(f.planarity)},
                     {"circularity", opt(f.circularity)},  {"fairness_ii", opt(f.fairnessII)},
                     {"fairness_iii", opt(f.fairnessIII)}, {"distance", opt(f.distance)}};
      if (info && info->plane) {
        const auto& pn = *info->plane;
        p["plane"] = {static_cast<float>(pn.n.x()), static_cast<float>(pn.n.y()),
                      static_cast<float>(pn.n.z()), static_cast<float>(pn.d - pn.n.dot(origin))};
      }
      if (info && info->circle) {
        const auto& c = *info->circle;
        const Eigen::Vector3d o = c.center - origin;
        json circle = json::array();
        for (double x : {o.x(), o.y(), o.z(), c.axis.x(), c.axis.y(), c.axis.z(),
                         std::isfinite(c.radius) ? c.radius : -1.0})
          circle.push_back(static_cast<float>(x));
        p["circle"] = std::move(circle);
      }
      pls.push_back(std::move(p));
    }
  }
  d["polylines"] = std::move(pls);
  if (repetition) {
    const auto classes = [](const cad::ClassSet& set) {
      json a = json::array();
      for (const auto& c : set.classes)
        a.push_back({{"name", c.name},
                     {"count", c.items.size()},
                     {"worstDeviation", c.worstDeviation},
                     {"mirrored", c.mirrored}});
      return a;
    };
    d["repetition"] = {{"tolerance", repetition->tolerance},
                       {"mirror", repetition->mirror},
                       {"members", repetition->members.classOf.size()},
                       {"ribs", repetition->ribs.classOf.size()},
                       {"memberClasses", classes(repetition->members)},
                       {"ribClasses", classes(repetition->ribs)}};
  } else {
    d["repetition"] = nullptr;
  }

  const std::string u = web.units;
  d["figures"] = json::array({
      {{"key", "kappa_g"}, {"label", "κg (max per polyline)"}, {"unit", "1/" + u}, {"scale", diag}},
      {{"key", "planarity"}, {"label", "planarity"}, {"unit", u}, {"scale", 1.0 / diag}},
      {{"key", "circularity"}, {"label", "circularity"}, {"unit", u}, {"scale", 1.0 / diag}},
      {{"key", "distance"},
       {"label", "distance to reference"},
       {"unit", u},
       {"scale", 1.0 / diag},
       {"perVertex", true}},
      {{"key", "fairness_ii"}, {"label", "fairness II"}, {"unit", u}, {"scale", 1.0 / diag}},
      {{"key", "fairness_iii"}, {"label", "fairness III"}, {"unit", u}, {"scale", 1.0 / diag}},
  });
  json rows = json::array();
  for (const analysis::Figure* f : q.figures()) {
    if (!f->applies()) continue;
    json fam = json::array();
    for (int r = 0; r < 3; ++r) fam.push_back(f->family[r] ? json(*f->family[r]) : json(nullptr));
    rows.push_back({{"key", f->name},
                    {"label", figureLabel(f->name)},
                    {"absolute", *f->overall},
                    {"relative", *f->relative()},
                    {"family", fam}});
  }
  d["quality"] = {{"numVertices", q.numVertices},
                  {"numTriangles", q.numTriangles},
                  {"bboxDiagonal", q.bboxDiagonal},
                  {"meanEdge", q.meanEdge},
                  {"rows", rows}};
  // The Fig. 4 picture: Z and its projections onto the planes (finite Z), or per plane a
  // segment along the direction (ideal Z); the verdict and its figures for the panel.
  if (const auto& t = q.triviality) {
    std::vector<Eigen::Vector3d> projections, segments;
    for (const auto& f : t->planeFigures) {
      projections.push_back(f.projection);
      segments.push_back(f.segment[0]);
      segments.push_back(f.segment[1]);
    }
    d["triviality"] = {
        {"finite", t->finite},
        {"trivial", t->trivial},
        {"planes", t->planes},
        {"Z", t->finite ? pointsJson({t->Z}, origin, step) : json(nullptr)},
        {"direction", {t->direction.x(), t->direction.y(), t->direction.z()}},
        {"distanceDiagonals", t->finite ? json(t->distanceInDiagonals) : json(nullptr)},
        {"maxSpread", t->maxSpread},
        {"rmsSpread", t->rmsSpread},
        {"quantile", t->quantile},
        {"quantileSpread", t->quantileSpread},
        {"tolerance", t->tolerance},
        {"projections", t->finite ? pointsJson(projections, origin, step) : json::array()},
        {"segments", pointsJson(segments, origin, step)},
        {"text", trivialityLine(t)},
        {"warning", t->trivial ? json(trivialityWarning(*t)) : json(nullptr)}};
  } else {
    d["triviality"] = nullptr;
  }
  d["colormap"] = heatStops();
  d["familyColors"] = json::array({{0.17, 0.42, 0.69}, {0.80, 0.36, 0.13}, {0.18, 0.55, 0.35}});

  if (surface) {
    const Eigen::MatrixX3d& SV = surface->vertices();
    const Eigen::MatrixX3i& SF = surface->triangles();
    std::vector<Eigen::Vector3d> sp(SV.rows());
    for (Eigen::Index v = 0; v < SV.rows(); ++v) sp[v] = SV.row(v).transpose();
    json tri = json::array();
    for (Eigen::Index t = 0; t < SF.rows(); ++t)
      for (int c = 0; c < 3; ++c) tri.push_back(SF(t, c));
    d["surface"] = {{"vertices", pointsJson(sp, origin, step)}, {"triangles", tri}};
  } else {
    d["surface"] = nullptr;
  }
  if (untrimmed) {
    // The margin: edges of the untrimmed web's triangles that are no edge of the trimmed web,
    // matched by lattice coordinates (trimToCurve keeps them).
    const lattice::Lattice& U = untrimmed->lattice;
    std::set<std::array<int, 4>> kept;
    auto key = [](const lattice::IJ& a, const lattice::IJ& b) {
      return std::make_pair(a.i, a.j) < std::make_pair(b.i, b.j)
                 ? std::array<int, 4>{a.i, a.j, b.i, b.j}
                 : std::array<int, 4>{b.i, b.j, a.i, a.j};
    };
    for (const auto& t : L.triangles())
      for (int c = 0; c < 3; ++c) kept.insert(key(L.ij(t[c]), L.ij(t[(c + 1) % 3])));
    std::set<std::array<int, 4>> seen;
    std::vector<Eigen::Vector3d> ends;
    for (const auto& t : U.triangles())
      for (int c = 0; c < 3; ++c) {
        const int a = t[c], b = t[(c + 1) % 3];
        const auto k = key(U.ij(a), U.ij(b));
        if (kept.count(k) || !seen.insert(k).second) continue;
        ends.push_back(untrimmed->V.row(a).transpose());
        ends.push_back(untrimmed->V.row(b).transpose());
      }
    d["margin"] = {{"segments", pointsJson(ends, origin, step)},
                   {"vertices", untrimmed->lattice.numVertices()}};
  } else {
    d["margin"] = nullptr;
  }
  if (boundary)
    d["boundary"] = {{"points", pointsJson(boundary->points(), origin, step)},
                     {"closed", boundary->closed()}};
  else
    d["boundary"] = nullptr;
  d["guides"] = json::array();
  for (const auto* g : guides)
    d["guides"].push_back(
        {{"points", pointsJson(g->points(), origin, step)}, {"closed", g->closed()}});

  // Inside <script>: '<' only occurs in JSON strings, where \u003c means the same.
  std::string data;
  for (char c : d.dump()) data += c == '<' ? std::string("\\u003c") : std::string(1, c);

  std::string modules;
  for (const viewer::Asset& a : viewer::modules()) {
    modules += "<script type=\"text/plain\" data-module=\"";
    modules += a.name;
    if (a.gzip) {
      modules += "\" data-gzip=\"base64\">";
      modules += base64(a.text);
    } else {
      modules += "\">";
      modules.append(a.text.data(), a.text.size());
    }
    modules += "</script>\n";
  }
  std::string page(viewer::reportTemplate());
  const std::string t = htmlEscape(title);
  replaceOnce(page, "@HEXWEB_TITLE@", t);
  replaceOnce(page, "@HEXWEB_TITLE@", t);
  replaceOnce(page, "@HEXWEB_STYLE@", std::string(viewer::style()));
  // Data and modules last: their text is not searched for placeholders.
  const size_t dataAt = page.find("@HEXWEB_DATA@"), modAt = page.find("@HEXWEB_MODULES@");
  if (dataAt == std::string::npos || modAt == std::string::npos || modAt < dataAt)
    throw std::logic_error("report.html template: data/module placeholders missing");
  return page.substr(0, dataAt) + data + page.substr(dataAt + 13, modAt - dataAt - 13) + modules +
         page.substr(modAt + 16);
}

}  // namespace hexweb::io
