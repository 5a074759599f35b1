#include "io/web_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include "io/json_reader.h"

namespace hexweb::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "hexweb-web/1";
constexpr double kUnitTolerance = 1e-6;  // |n| and |axis| must be 1 within this
constexpr int kMaxLatticeCoordinate = 10'000'000;

using OJson = nlohmann::ordered_json;  // keeps keys in the documented order

OJson vec3(const Eigen::Vector3d& v, const char* what) {
  if (!v.allFinite()) throw std::invalid_argument(std::string("webToJson: non-finite ") + what);
  return OJson::array({v.x(), v.y(), v.z()});
}

std::string polylineName(const lattice::Polyline& pl) {
  std::string s = "L" + std::to_string(pl.family) + "(" + std::to_string(pl.index) + ")";
  if (pl.part > 0) s += "." + std::to_string(pl.part);
  return s;
}

// Writes `name: [` + one element per line + `]`.
template <class F>
void writeArray(std::string& out, const char* name, size_t n, F element, bool last = false) {
  out += std::string("\"") + name + "\": [";
  for (size_t k = 0; k < n; ++k) {
    out += k == 0 ? "\n  " : ",\n  ";
    out += element(k);
  }
  out += n == 0 ? "]" : "\n]";
  out += last ? "\n" : ",\n";
}

Eigen::Vector3d readVec3(const JsonNode& node, const std::string& expected) {
  node.requireArray(0, expected);
  if (node.size() != 3) node.failValue(expected);
  return {node[0].toFinite(), node[1].toFinite(), node[2].toFinite()};
}

Eigen::Vector3d readUnit(const JsonNode& node) {
  const Eigen::Vector3d v = readVec3(node, "a unit vector [x, y, z]");
  if (std::abs(v.norm() - 1.0) > kUnitTolerance)
    node.fail("a unit vector [x, y, z]",
              node.json().dump() + " of length " + std::to_string(v.norm()));
  return v;
}

// Vertex id in [0, n).
int readId(const JsonNode& node, int n) {
  return node.toInt(0, n - 1, "a vertex id in [0, " + std::to_string(n - 1) + "]");
}

// One polyline as read from the file (ids in the file's vertex order).
struct FilePolyline {
  lattice::Polyline line;
  lattice::PolylineInfo info;
};

FilePolyline readPolyline(const JsonNode& p, int n) {
  p.requireObject(
      {"family", "index", "part", "vertices", "closed", "properties", "plane", "circle"});
  FilePolyline f;
  lattice::Polyline& l = f.line;
  l.family = p.get("family", "1, 2 or 3").toInt(1, 3, "1, 2 or 3");
  l.index = p.get("index", "the lattice index of the polyline")
                .toInt(-2LL * kMaxLatticeCoordinate, 2LL * kMaxLatticeCoordinate);
  if (const auto part = p.find("part")) l.part = part->toInt(0, kMaxLatticeCoordinate);
  const JsonNode ids = p.get("vertices", "an array of at least 2 vertex ids");
  ids.requireArray(2);
  for (size_t k = 0; k < ids.size(); ++k) l.vertices.push_back(readId(ids[k], n));
  if (const auto c = p.find("closed")) l.closed = c->toBool();
  if (const auto props = p.find("properties")) {
    props->requireArray();
    for (size_t k = 0; k < props->size(); ++k) {
      const std::string s = (*props)[k].toChoice(polylineProperties());
      if (std::find(f.info.properties.begin(), f.info.properties.end(), s) !=
          f.info.properties.end())
        (*props)[k].fail("each property once", "\"" + s + "\" again");
      f.info.properties.push_back(s);
    }
  }
  if (const auto pl = p.find("plane")) {
    pl->requireObject({"n", "d"});
    lattice::Plane plane;
    plane.n = readUnit(pl->get("n", "a unit normal [x, y, z]"));
    plane.d = pl->get("d", "the plane offset d of n·x = d").toFinite();
    f.info.plane = plane;
  }
  if (const auto c = p.find("circle")) {
    c->requireObject({"center", "axis", "radius"});
    lattice::Circle circle;
    circle.center = readVec3(c->get("center", "[x, y, z]"), "[x, y, z]");
    circle.axis = readUnit(c->get("axis", "a unit axis [x, y, z]"));
    circle.radius = c->get("radius", "the radius (<= 0 for a straight line)").toFinite();
    f.info.circle = circle;
  }
  return f;
}

// Lattice coordinates of the file's vertices recovered from L1 (i = index) and L2 (j = index)
// polylines, for web files written without "ij".
std::vector<lattice::IJ> ijFromPolylines(const JsonNode& root,
                                         const std::vector<FilePolyline>& lines, int n) {
  std::vector<int> i(n, 0), j(n, 0);
  std::vector<char> hasI(n, 0), hasJ(n, 0);
  const JsonNode polys = root.get("polylines", "");
  for (size_t k = 0; k < lines.size(); ++k) {
    const lattice::Polyline& l = lines[k].line;
    if (l.family == 3) continue;
    std::vector<int>& c = l.family == 1 ? i : j;
    std::vector<char>& has = l.family == 1 ? hasI : hasJ;
    for (size_t q = 0; q < l.vertices.size(); ++q) {
      const int v = l.vertices[q];
      if (has[v] && c[v] != l.index)
        polys[k].get("vertices", "")[q].fail(
            "a vertex on one L" + std::to_string(l.family) + " polyline",
            "vertex " + std::to_string(v) + " on L" + std::to_string(l.family) + "(" +
                std::to_string(c[v]) + ") and L" + std::to_string(l.family) + "(" +
                std::to_string(l.index) + ")");
      c[v] = l.index;
      has[v] = 1;
    }
  }
  std::vector<lattice::IJ> ij(n);
  for (int v = 0; v < n; ++v) {
    if (!hasI[v] || !hasJ[v])
      root.failMissing("ij",
                       "lattice coordinates, or L1 and L2 polylines through every vertex "
                       "(vertex " +
                           std::to_string(v) + " is on no L" + (hasI[v] ? "2" : "1") +
                           " polyline)");
    ij[v] = {i[v], j[v]};
  }
  return ij;
}

// Triangle with its smallest id first, cyclic order kept (orientation matters).
std::array<int, 3> canonical(std::array<int, 3> t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

}  // namespace

std::string webToJson(const lattice::Web& web) {
  const lattice::Lattice& L = web.lattice;
  const int n = L.numVertices();
  if (web.V.rows() != n)
    throw std::invalid_argument("webToJson: " + std::to_string(web.V.rows()) +
                                " positions for a lattice of " + std::to_string(n) + " vertices");
  for (int r = 0; r < 3; ++r)
    if (!web.info[r].empty() && web.info[r].size() != L.polylines(r + 1).size())
      throw std::invalid_argument("webToJson: info of family " + std::to_string(r + 1) +
                                  " does not match the lattice's polylines");
  for (int v = 0; v < n; ++v)
    if (!web.V.row(v).allFinite())
      throw std::invalid_argument("webToJson: vertex " + std::to_string(v) +
                                  " has a non-finite coordinate");

  std::string out = "{\n";
  out += "\"format\": " + OJson(kFormat).dump() + ",\n";
  out += "\"units\": " + OJson(web.units).dump() + ",\n";
  if (L.periodic()) out += "\"period\": " + std::to_string(L.period()) + ",\n";
  writeArray(out, "vertices", n, [&](size_t v) {
    return OJson::array({web.V(v, 0), web.V(v, 1), web.V(v, 2)}).dump();
  });
  writeArray(out, "ij", n, [&](size_t v) {
    return OJson::array({L.ij(static_cast<int>(v)).i, L.ij(static_cast<int>(v)).j}).dump();
  });
  writeArray(out, "triangles", L.triangles().size(),
             [&](size_t t) { return OJson(L.triangles()[t]).dump(); });

  std::vector<std::pair<int, size_t>> all;  // (family, position in lattice.polylines)
  for (int r = 1; r <= 3; ++r)
    for (size_t k = 0; k < L.polylines(r).size(); ++k) all.emplace_back(r, k);
  writeArray(
      out, "polylines", all.size(),
      [&](size_t q) {
        const auto [r, k] = all[q];
        const lattice::Polyline& pl = L.polylines(r)[k];
        OJson j;
        j["family"] = pl.family;
        j["index"] = pl.index;
        j["part"] = pl.part;
        j["vertices"] = pl.vertices;
        j["closed"] = pl.closed;
        j["properties"] = OJson::array();
        if (!web.info[r - 1].empty()) {
          const lattice::PolylineInfo& info = web.info[r - 1][k];
          j["properties"] = info.properties;
          if (info.plane) {
            if (!std::isfinite(info.plane->d))
              throw std::invalid_argument("webToJson: non-finite plane offset");
            j["plane"] = {{"n", vec3(info.plane->n, "plane normal")}, {"d", info.plane->d}};
          }
          if (info.circle) {
            const double radius = info.circle->radius;
            if (std::isnan(radius)) throw std::invalid_argument("webToJson: NaN circle radius");
            // An infinite radius (straight line) is written as 0: "radius <= 0" means a line.
            j["circle"] = {{"center", vec3(info.circle->center, "circle centre")},
                           {"axis", vec3(info.circle->axis, "circle axis")},
                           {"radius", std::isinf(radius) ? 0.0 : radius}};
          }
        }
        return j.dump();
      },
      true);
  out += "}\n";
  return out;
}

lattice::Web webFromJson(const std::string& text, const fs::path& fileForMessages) {
  const std::string name = fileForMessages.string();
  const Json doc = parseJsonText(text, name);
  const JsonNode root(doc, name);
  root.requireFormat(kFormat);
  root.requireObject({"format", "units", "period", "vertices", "ij", "triangles", "polylines"});

  lattice::Web web;
  if (const auto u = root.find("units")) web.units = u->toChoice(knownUnits());

  // Positions.
  const JsonNode vs = root.get("vertices", "an array of [x, y, z]");
  vs.requireArray(3, "an array of at least 3 [x, y, z]");
  const int n = static_cast<int>(vs.size());
  Eigen::MatrixX3d V(n, 3);
  for (int v = 0; v < n; ++v) V.row(v) = readVec3(vs[v], "[x, y, z]").transpose();

  std::vector<FilePolyline> lines;
  const JsonNode polys = root.get("polylines", "an array of polylines");
  polys.requireArray();
  for (size_t k = 0; k < polys.size(); ++k) lines.push_back(readPolyline(polys[k], n));

  // Lattice coordinates.
  std::vector<lattice::IJ> ij;
  if (const auto ijNode = root.find("ij")) {
    ijNode->requireArray(0, "an array of " + std::to_string(n) + " [i, j], one per vertex");
    if (static_cast<int>(ijNode->size()) != n)
      ijNode->fail("an array of " + std::to_string(n) + " [i, j], one per vertex",
                   "an array of " + std::to_string(ijNode->size()));
    for (int v = 0; v < n; ++v) {
      const JsonNode e = (*ijNode)[v];
      e.requireArray(0, "[i, j] (two integers)");
      if (e.size() != 2) e.failValue("[i, j] (two integers)");
      ij.push_back({e[0].toInt(-kMaxLatticeCoordinate, kMaxLatticeCoordinate),
                    e[1].toInt(-kMaxLatticeCoordinate, kMaxLatticeCoordinate)});
    }
  } else {
    ij = ijFromPolylines(root, lines, n);
  }
  const std::string ijPath = root.has("ij") ? "ij" : "polylines";
  const JsonNode ijWhere(doc, name, ijPath);

  std::map<std::pair<int, int>, int> firstAt;
  for (int v = 0; v < n; ++v) {
    const auto [it, inserted] = firstAt.try_emplace({ij[v].i, ij[v].j}, v);
    if (!inserted)
      ijWhere.fail("each lattice point once", "[" + std::to_string(ij[v].i) + ", " +
                                                  std::to_string(ij[v].j) + "] for vertices " +
                                                  std::to_string(it->second) + " and " +
                                                  std::to_string(v));
  }

  // Rebuild the lattice.
  lattice::Lattice L;
  if (const auto per = root.find("period")) {
    const int period = per->toInt(3, kMaxLatticeCoordinate);
    int rows = 0;
    for (int v = 0; v < n; ++v) {
      if (ij[v].i < 0 || ij[v].j < 0 || ij[v].j >= period)
        ijWhere.fail("i >= 0 and 0 <= j < period (" + std::to_string(period) + ") on a cylinder",
                     "[" + std::to_string(ij[v].i) + ", " + std::to_string(ij[v].j) +
                         "] for vertex " + std::to_string(v));
      rows = std::max(rows, ij[v].i + 1);
    }
    if (static_cast<long long>(rows) * period != n)
      ijWhere.fail("a full cylinder lattice (rows x period = " + std::to_string(rows) + " x " +
                       std::to_string(period) + " vertices)",
                   std::to_string(n) + " vertices");
    L = lattice::Lattice::cylinder(period, rows);
  } else {
    L = lattice::Lattice::fromPoints(ij);
  }
  // File vertex k is lattice vertex perm[k]; the points are distinct, so this is a bijection.
  std::vector<int> perm(n), fileOf(n, -1);
  for (int v = 0; v < n; ++v) {
    perm[v] = L.vertex(ij[v].i, ij[v].j);
    if (perm[v] < 0 || L.numVertices() != n)
      throw std::logic_error("webFromJson: rebuilt lattice misses a point");
    fileOf[perm[v]] = v;
  }
  web.lattice = L;
  web.V.resize(n, 3);
  for (int v = 0; v < n; ++v) web.V.row(perm[v]) = V.row(v);

  // Triangles must be the lattice's.
  const JsonNode tris = root.get("triangles", "an array of [a, b, c]");
  tris.requireArray();
  std::set<std::array<int, 3>> expected;
  for (const auto& t : L.triangles()) expected.insert(canonical(t));
  std::set<std::array<int, 3>> seen;
  for (size_t k = 0; k < tris.size(); ++k) {
    const JsonNode t = tris[k];
    t.requireArray(0, "[a, b, c] (three vertex ids)");
    if (t.size() != 3) t.failValue("[a, b, c] (three vertex ids)");
    const std::array<int, 3> c =
        canonical({perm[readId(t[0], n)], perm[readId(t[1], n)], perm[readId(t[2], n)]});
    if (!expected.count(c))
      t.failValue("a triangle of the lattice given by " + ijPath + ", oriented as it");
    if (!seen.insert(c).second) t.failValue("each triangle once");
  }
  if (seen.size() != expected.size())
    tris.fail(
        "the " + std::to_string(expected.size()) + " triangles of the lattice given by " + ijPath,
        std::to_string(seen.size()));

  // Polylines must be the lattice's, with the same order of vertices.
  web.resetInfo();
  std::map<std::tuple<int, int, int>, size_t> position;
  for (int r = 1; r <= 3; ++r)
    for (size_t k = 0; k < L.polylines(r).size(); ++k) {
      const lattice::Polyline& pl = L.polylines(r)[k];
      position[{r, pl.index, pl.part}] = k;
    }
  std::set<std::tuple<int, int, int>> found;
  for (size_t q = 0; q < lines.size(); ++q) {
    const lattice::Polyline& f = lines[q].line;
    const JsonNode p = polys[q];
    const auto key = std::make_tuple(f.family, f.index, f.part);
    const auto it = position.find(key);
    if (it == position.end())
      p.fail("a polyline of the lattice given by " + ijPath,
             polylineName(f) + " which it does not have");
    if (!found.insert(key).second) p.fail("each polyline once", polylineName(f) + " again");
    const lattice::Polyline& pl = L.polylines(f.family)[it->second];
    std::vector<int> mapped;
    for (int v : f.vertices) mapped.push_back(perm[v]);
    if (mapped != pl.vertices) {
      std::string lat;
      for (int v : pl.vertices) lat += (lat.empty() ? "" : ",") + std::to_string(fileOf[v]);
      p.get("vertices", "")
          .fail("the vertices of " + polylineName(f) + " in lattice order [" +
                    (lat.size() > 60 ? lat.substr(0, 60) + "..." : lat) + "]",
                describeJson(p.get("vertices", "").json()));
    }
    if (f.closed != pl.closed)
      p.fail(
          std::string("\"closed\": ") + (pl.closed ? "true" : "false") + " for " + polylineName(f),
          f.closed ? "true" : "false");
    web.info[f.family - 1][it->second] = lines[q].info;
  }
  for (const auto& [key, k] : position)
    if (!found.count(key))
      polys.fail("every polyline of the lattice given by " + ijPath,
                 "no " + polylineName(L.polylines(std::get<0>(key))[k]));
  return web;
}

lattice::Web readWeb(const fs::path& path) {
  return webFromJson(readTextFile(path, "a readable web file"), path);
}

std::string webToObj(const lattice::Web& web) {
  const lattice::Lattice& L = web.lattice;
  if (web.V.rows() != L.numVertices())
    throw std::invalid_argument("webToObj: positions do not match the lattice");
  std::string out = "# hexweb web, units " + web.units + "\n";
  char buf[96];
  for (int v = 0; v < web.V.rows(); ++v) {
    std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", web.V(v, 0), web.V(v, 1), web.V(v, 2));
    out += buf;
  }
  out += "g web\n";
  for (const auto& t : L.triangles())
    out += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
           std::to_string(t[2] + 1) + "\n";
  for (int r = 1; r <= 3; ++r)
    for (const lattice::Polyline& pl : L.polylines(r)) {
      out += "g " + polylineName(pl) + "\nl";
      for (int v : pl.vertices) out += " " + std::to_string(v + 1);
      if (pl.closed) out += " " + std::to_string(pl.vertices.front() + 1);
      out += "\n";
    }
  return out;
}

}  // namespace hexweb::io
