#include "io/web_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "io/job.h"
#include "tests/io/temp_dir.h"

namespace hexweb::io {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::json;
using lattice::Lattice;
using lattice::Web;

// A web on `L` with random positions that need all 17 digits, plus awkward doubles.
Web randomWeb(const Lattice& L, unsigned seed) {
  Web web;
  web.lattice = L;
  web.V.resize(L.numVertices(), 3);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int v = 0; v < L.numVertices(); ++v)
    for (int c = 0; c < 3; ++c) web.V(v, c) = u(rng) / 3.0;
  web.V(0, 0) = -0.0;
  web.V(0, 1) = std::numeric_limits<double>::denorm_min();
  web.V(0, 2) = 1e300;
  web.V(1, 0) = 0.1;
  web.V(1, 1) = std::nextafter(1.0, 2.0);
  web.V(1, 2) = -std::numeric_limits<double>::max();
  web.resetInfo();
  return web;
}

void expectSameWeb(const Web& a, const Web& b) {
  ASSERT_EQ(a.lattice.numVertices(), b.lattice.numVertices());
  for (int v = 0; v < a.lattice.numVertices(); ++v) EXPECT_EQ(a.lattice.ij(v), b.lattice.ij(v));
  ASSERT_EQ(a.V.rows(), b.V.rows());
  // Bit for bit (also -0.0 against 0.0).
  EXPECT_EQ(std::memcmp(a.V.data(), b.V.data(), sizeof(double) * a.V.size()), 0);
  EXPECT_EQ(a.lattice.periodic(), b.lattice.periodic());
  EXPECT_EQ(a.lattice.period(), b.lattice.period());
  EXPECT_EQ(a.lattice.triangles(), b.lattice.triangles());
  EXPECT_EQ(a.units, b.units);
  for (int r = 1; r <= 3; ++r) {
    const auto& pa = a.lattice.polylines(r);
    const auto& pb = b.lattice.polylines(r);
    ASSERT_EQ(pa.size(), pb.size());
    for (size_t k = 0; k < pa.size(); ++k) {
      EXPECT_EQ(pa[k].index, pb[k].index);
      EXPECT_EQ(pa[k].part, pb[k].part);
      EXPECT_EQ(pa[k].vertices, pb[k].vertices);
      EXPECT_EQ(pa[k].closed, pb[k].closed);
      const auto& ia = a.info[r - 1][k];
      const auto& ib = b.info[r - 1][k];
      EXPECT_EQ(ia.properties, ib.properties);
      ASSERT_EQ(ia.plane.has_value(), ib.plane.has_value());
      if (ia.plane) {
        EXPECT_EQ(ia.plane->n, ib.plane->n);
        EXPECT_EQ(ia.plane->d, ib.plane->d);
      }
      ASSERT_EQ(ia.circle.has_value(), ib.circle.has_value());
      if (ia.circle) {
        EXPECT_EQ(ia.circle->center, ib.circle->center);
        EXPECT_EQ(ia.circle->axis, ib.circle->axis);
        EXPECT_EQ(ia.circle->radius, ib.circle->radius);
      }
    }
  }
}

Web roundTrip(const Web& web) { return webFromJson(webToJson(web), "web.json"); }

TEST(WebIo, ParallelogramRoundTripIsBitExact) {
  Web web = randomWeb(Lattice::parallelogram(6, 5), 1);
  web.units = "mm";
  lattice::Plane plane;
  plane.n = Eigen::Vector3d(1, 2, 2) / 3.0;
  plane.d = 1.0 / 7.0;
  web.info[0][1].properties = {"planar", "geodesic"};
  web.info[0][1].plane = plane;
  lattice::Circle circle;
  circle.center = {0.1, 0.2, 1.0 / 3.0};
  circle.axis = Eigen::Vector3d(0, 0.6, 0.8);
  circle.radius = 2.0 / 3.0;
  web.info[2][3].properties = {"circular"};
  web.info[2][3].circle = circle;
  web.info[2][3].plane = plane;
  const Web back = roundTrip(web);
  expectSameWeb(web, back);
  // And writing again gives the same text.
  EXPECT_EQ(webToJson(back), webToJson(web));
}

TEST(WebIo, HexagonTriangleAndGappedFootprintRoundTrip) {
  expectSameWeb(randomWeb(Lattice::hexagon(5), 2), roundTrip(randomWeb(Lattice::hexagon(5), 2)));
  expectSameWeb(randomWeb(Lattice::triangle(6), 3), roundTrip(randomWeb(Lattice::triangle(6), 3)));
  // A footprint with a hole: some lattice lines have two parts.
  std::vector<lattice::IJ> pts;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j)
      if (std::abs(i - 4) > 1 || std::abs(j - 4) > 1) pts.push_back({i, j});
  const Lattice L = Lattice::fromPoints(pts);
  bool hasParts = false;
  for (const auto& pl : L.polylines(1)) hasParts = hasParts || pl.part > 0;
  ASSERT_TRUE(hasParts);
  const Web web = randomWeb(L, 4);
  expectSameWeb(web, roundTrip(web));
}

TEST(WebIo, CylinderRoundTripKeepsThePeriod) {
  const Web web = randomWeb(Lattice::cylinder(8, 4), 5);
  const std::string text = webToJson(web);
  EXPECT_THAT(text, HasSubstr("\"period\": 8"));
  const Web back = webFromJson(text, "web.json");
  EXPECT_TRUE(back.lattice.periodic());
  EXPECT_TRUE(back.lattice.polylines(1).front().closed);
  expectSameWeb(web, back);
}

// The file may list vertices in any order; the result is in the lattice's order.
TEST(WebIo, ShuffledVertexOrderAndMissingIjAreRecovered) {
  const Web web = randomWeb(Lattice::hexagon(4), 6);
  Json j = Json::parse(webToJson(web));
  const int n = web.lattice.numVertices();
  std::vector<int> order(n);                               // file position -> original id
  for (int v = 0; v < n; ++v) order[v] = (v * 7 + 3) % n;  // 7 is prime to n = 37
  std::vector<int> newId(n);
  for (int k = 0; k < n; ++k) newId[order[k]] = k;
  Json vs = Json::array(), ij = Json::array();
  for (int k = 0; k < n; ++k) {
    vs.push_back(j["vertices"][order[k]]);
    ij.push_back(j["ij"][order[k]]);
  }
  j["vertices"] = vs;
  j["ij"] = ij;
  for (auto& t : j["triangles"])
    for (auto& v : t) v = newId[v.get<int>()];
  for (auto& p : j["polylines"])
    for (auto& v : p["vertices"]) v = newId[v.get<int>()];
  expectSameWeb(web, webFromJson(j.dump(), "web.json"));
  j.erase("ij");
  expectSameWeb(web, webFromJson(j.dump(), "web.json"));
}

TEST(WebIo, ReadWebFromFile) {
  testing::TempDir dir;
  const Web web = randomWeb(Lattice::parallelogram(3, 3), 7);
  dir.write("web.json", webToJson(web));
  expectSameWeb(web, readWeb(dir / "web.json"));
  EXPECT_THROW(readWeb(dir / "none.json"), InputError);
}

TEST(WebIo, WriterRejectsNonFinitePositions) {
  Web web = randomWeb(Lattice::parallelogram(3, 3), 8);
  web.V(4, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(webToJson(web), std::invalid_argument);
  web.V(4, 1) = 0.0;
  web.V.conservativeResize(5, 3);
  EXPECT_THROW(webToJson(web), std::invalid_argument);
}

TEST(WebIo, InfiniteRadiusIsWrittenAsAStraightLine) {
  Web web = randomWeb(Lattice::parallelogram(3, 3), 9);
  web.info[1][0].circle = lattice::Circle{};
  web.info[1][0].circle->radius = std::numeric_limits<double>::infinity();
  const Web back = roundTrip(web);
  ASSERT_TRUE(back.info[1][0].circle.has_value());
  EXPECT_EQ(back.info[1][0].circle->radius, 0.0);
}

TEST(WebIo, ObjHasVerticesTrianglesAndPolylineGroups) {
  const Web web = randomWeb(Lattice::cylinder(5, 3), 10);
  const std::string obj = webToObj(web);
  std::istringstream in(obj);
  std::string line;
  int v = 0, f = 0, l = 0;
  std::vector<std::string> groups;
  std::string firstL1;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) ++v;
    if (line.rfind("f ", 0) == 0) ++f;
    if (line.rfind("l ", 0) == 0) {
      ++l;
      if (firstL1.empty()) firstL1 = line;
    }
    if (line.rfind("g ", 0) == 0) groups.push_back(line.substr(2));
  }
  EXPECT_EQ(v, web.lattice.numVertices());
  EXPECT_EQ(f, static_cast<int>(web.lattice.triangles().size()));
  size_t lines = 0;
  for (int r = 1; r <= 3; ++r) lines += web.lattice.polylines(r).size();
  EXPECT_EQ(l, static_cast<int>(lines));
  ASSERT_FALSE(groups.empty());
  EXPECT_EQ(groups[0], "web");
  EXPECT_EQ(groups[1], "L1(0)");
  // L1(0) is closed around the cylinder: 5 vertices and the first again.
  EXPECT_EQ(firstL1, "l 1 2 3 4 5 1");
  // Positions with round-trip precision.
  std::istringstream first(obj.substr(obj.find("\nv ") + 3));
  double x = 0;
  first >> x;
  EXPECT_EQ(x, web.V(0, 0));
}

// A web file broken in one way and the message it must give (after "web.json: ").
struct BadWeb {
  const char* label;
  std::function<void(Json&)> change;
  const char* message;
};

void PrintTo(const BadWeb& b, std::ostream* os) { *os << b.label; }

class BadWebTest : public ::testing::TestWithParam<BadWeb> {};

TEST_P(BadWebTest, MessageNamesFileAndPath) {
  Web web = randomWeb(Lattice::parallelogram(4, 3), 11);
  Json j = Json::parse(webToJson(web));
  GetParam().change(j);
  std::string msg;
  try {
    webFromJson(j.dump(), "out/web.json");
  } catch (const InputError& e) {
    msg = e.what();
  }
  ASSERT_FALSE(msg.empty()) << "accepted";
  EXPECT_THAT(msg, HasSubstr(std::string("out/web.json: ") + GetParam().message));
}

using J = Json;
const BadWeb kBadWebs[] = {
    {"format", [](J& j) { j["format"] = "hexweb-job/1"; },
     "format: expected \"hexweb-web/1\", got \"hexweb-job/1\""},
    {"unknown_key", [](J& j) { j["vertex"] = J::array(); },
     "vertex: expected one of the keys format, units"},
    {"nan_as_null", [](J& j) { j["vertices"][1][2] = nullptr; },
     "vertices[1][2]: expected a finite number, got null"},
    {"vertex_shape",
     [](J& j) {
       j["vertices"][2] = {1.0, 2.0};
     },
     "vertices[2]: expected [x, y, z], got [1.0,2.0]"},
    {"vertex_string", [](J& j) { j["vertices"][0][0] = "1"; },
     "vertices[0][0]: expected a finite number, got \"1\""},
    {"too_few_vertices", [](J& j) { j["vertices"] = J::array(); },
     "vertices: expected an array of at least 3 [x, y, z], got []"},
    {"ij_count", [](J& j) { j["ij"].erase(0); },
     "ij: expected an array of 12 [i, j], one per vertex, got an array of 11"},
    {"ij_duplicate", [](J& j) { j["ij"][1] = j["ij"][0]; },
     "ij: expected each lattice point once, got [0, 0] for vertices 0 and 1"},
    {"ij_fraction", [](J& j) { j["ij"][3][1] = 0.5; },
     "ij[3][1]: expected an integer in [-10000000, 10000000], got 0.5"},
    {"triangle_id_range", [](J& j) { j["triangles"][2][1] = 12; },
     "triangles[2][1]: expected a vertex id in [0, 11], got 12"},
    {"triangle_not_in_lattice",
     [](J& j) {
       j["triangles"][0] = {0, 1, 11};
     },
     "triangles[0]: expected a triangle of the lattice given by ij, oriented as it, got [0,1,11]"},
    {"triangle_flipped", [](J& j) { std::swap(j["triangles"][0][1], j["triangles"][0][2]); },
     "triangles[0]: expected a triangle of the lattice given by ij, oriented as it"},
    {"triangle_missing", [](J& j) { j["triangles"].erase(0); },
     "triangles: expected the 12 triangles of the lattice given by ij, got 11"},
    {"polyline_family", [](J& j) { j["polylines"][0]["family"] = 0; },
     "polylines[0].family: expected 1, 2 or 3, got 0"},
    {"polyline_unknown_key", [](J& j) { j["polylines"][1]["plan"] = J::object(); },
     "polylines[1].plan: expected one of the keys family, index"},
    {"polyline_order",
     [](J& j) { std::swap(j["polylines"][0]["vertices"][0], j["polylines"][0]["vertices"][1]); },
     "polylines[0].vertices: expected the vertices of L1(0) in lattice order [0,1,2]"},
    {"polyline_not_in_lattice", [](J& j) { j["polylines"][0]["index"] = 40; },
     "polylines[0]: expected a polyline of the lattice given by ij, got L1(40) which it does not "
     "have"},
    {"polyline_missing", [](J& j) { j["polylines"].erase(2); },
     "polylines: expected every polyline of the lattice given by ij, got no L1(2)"},
    {"polyline_twice", [](J& j) { j["polylines"].push_back(j["polylines"][0]); },
     "polylines[11]: expected each polyline once, got L1(0) again"},
    {"polyline_closed", [](J& j) { j["polylines"][0]["closed"] = true; },
     "polylines[0]: expected \"closed\": false for L1(0), got true"},
    {"polyline_short", [](J& j) { j["polylines"][0]["vertices"] = {0}; },
     "polylines[0].vertices: expected an array of at least 2 elements, got [0]"},
    {"property_name", [](J& j) { j["polylines"][0]["properties"] = {"flat"}; },
     "polylines[0].properties[0]: expected one of \"geodesic\", \"planar\""},
    {"plane_not_unit",
     [](J& j) { j["polylines"][0]["plane"] = J::parse(R"({"n": [0, 0, 2], "d": 1})"); },
     "polylines[0].plane.n: expected a unit vector [x, y, z], got [0,0,2] of length 2"},
    {"circle_missing_radius",
     [](J& j) {
       j["polylines"][0]["circle"] = J::parse(R"({"center": [0,0,0], "axis": [1,0,0]})");
     },
     "polylines[0].circle.radius: expected the radius (<= 0 for a straight line), got nothing"},
    {"period_makes_other_lattice", [](J& j) { j["period"] = 3; },
     "triangles: expected the 18 triangles of the lattice given by ij, got 12"},
    {"period_not_full", [](J& j) { j["period"] = 4; },
     "ij: expected a full cylinder lattice (rows x period = 4 x 4 vertices), got 12 vertices"},
    {"period_j_range",
     [](J& j) {
       j["period"] = 3;
       j["ij"][5] = {-1, 2};
     },
     "ij: expected i >= 0 and 0 <= j < period (3) on a cylinder, got [-1, 2] for vertex 5"},
    {"no_polylines_no_ij",
     [](J& j) {
       j.erase("ij");
       J keep = J::array();
       for (auto& p : j["polylines"])
         if (p["family"] != 2) keep.push_back(p);
       j["polylines"] = keep;
     },
     "ij: expected lattice coordinates, or L1 and L2 polylines through every vertex (vertex 0 "
     "is on no L2 polyline)"},
};

INSTANTIATE_TEST_SUITE_P(All, BadWebTest, ::testing::ValuesIn(kBadWebs),
                         [](const auto& info) { return std::string(info.param.label); });

TEST(WebIo, MalformedWebJson) {
  const auto messageOf = [](const std::string& text) -> std::string {
    try {
      webFromJson(text, "w.json");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_THAT(messageOf(R"({"format": "hexweb-web/1", "vertices": [[1, 2, 3]]})"),
              HasSubstr("w.json: vertices: expected an array of at least 3 [x, y, z], got "
                        "[[1,2,3]]"));
  EXPECT_THAT(messageOf(R"({"format": "hexweb-web/1", "vertices": [[1, 2, 3e999]]})"),
              HasSubstr("w.json: expected valid JSON, got number overflow parsing '3e999'"));
  EXPECT_THAT(messageOf("{\"format\": \n\"hexweb-web/1\" \"units\"}"),
              HasSubstr("w.json: expected valid JSON, got parse error at line 2, column"));
  EXPECT_THAT(messageOf(R"({"format": "hexweb-web/1", "units": "m", "units": "mm"})"),
              HasSubstr("w.json: units: expected each key once per object"));
}

}  // namespace
}  // namespace hexweb::io
