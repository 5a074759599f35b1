// The Fig. 4 triviality test in every report: quality.json, report.md and report.html
// (io/report.cpp, io/report_html.cpp), on webs whose centre is known by construction.
#include "io/report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "io/report_html.h"
#include "kernel/analysis/quality.h"
#include "tests/kernel/planar/trivial_webs.h"

namespace hexweb::io {
namespace {

using nlohmann::json;
namespace pt = planar::testing;

const Eigen::Vector3d kZ0(0.4, -0.3, 5.0);
const Eigen::Vector3d kT = Eigen::Vector3d(0.2, -0.3, 1.0).normalized();

// The JSON the page embeds.
json pageData(const std::string& page) {
  const std::string open = "id=\"hexweb-data\">";
  const size_t a = page.find(open) + open.size(), b = page.find("</script>", a);
  return json::parse(page.substr(a, b - a));
}

TEST(Report, TrivialWebIsFlaggedInQualityJsonAndMarkdown) {
  const lattice::Web web = pt::parallelProjection(kT);
  const analysis::QualityReport q = analysis::measureQuality(web, {});
  const json j = json::parse(qualityToJson(q, &q, nullptr, nullptr, "trivial"));
  const json& t = j["triviality"];
  ASSERT_TRUE(t.is_object()) << j.dump(1);
  EXPECT_EQ(t["verdict"], "trivial");
  EXPECT_TRUE(t["trivial"].get<bool>());
  EXPECT_FALSE(t["finite"].get<bool>());
  EXPECT_TRUE(t["Z"].is_null());
  EXPECT_TRUE(t["distance_to_planes"].is_null());
  const Eigen::Vector3d d(t["direction"][0], t["direction"][1], t["direction"][2]);
  EXPECT_LE((d - kT).norm(), 1e-9);
  EXPECT_LE(t["max_spread"].get<double>(), 1e-12);
  EXPECT_LE(t["quantile_spread"].get<double>(), t["max_spread"].get<double>());
  EXPECT_EQ(t["quantile"].get<double>(), 0.9);
  EXPECT_EQ(t["planes"].get<int>(), 39);
  EXPECT_EQ(t["tolerance"].get<double>(), 5e-3);
  EXPECT_EQ(j["initial_triviality"], t);

  const std::string md = reportMarkdown(q, nullptr, nullptr, nullptr, "trivial", "job.json");
  EXPECT_NE(md.find("Fig. 4 triviality test: TRIVIAL"), std::string::npos) << md;
  EXPECT_NE(md.find("Warning: this is a trivial planar web"), std::string::npos) << md;
  EXPECT_NE(md.find("exists on every surface"), std::string::npos) << md;
}

TEST(Report, NonTrivialWebGivesZAndDistances) {
  lattice::Web web = pt::centralProjection(kZ0);
  pt::perturbPlanes(web, 0.1, 3);
  const analysis::QualityReport q = analysis::measureQuality(web, {});
  const json t = json::parse(qualityToJson(q, nullptr, nullptr, nullptr, "x"))["triviality"];
  EXPECT_EQ(t["verdict"], "not trivial");
  EXPECT_TRUE(t["finite"].get<bool>());
  ASSERT_TRUE(t["Z"].is_array());
  EXPECT_GT(t["max_spread"].get<double>(), 5e-2);
  EXPECT_GE(t["max_spread"].get<double>(), t["rms_spread"].get<double>());
  EXPECT_GT(t["distance_to_planes"]["max"].get<double>(), 0.0);
  const std::string md = reportMarkdown(q, nullptr, nullptr, nullptr, "x", "job.json");
  EXPECT_NE(md.find("Fig. 4 triviality test: not trivial"), std::string::npos) << md;
  EXPECT_EQ(md.find("Warning"), std::string::npos) << md;
}

TEST(Report, TrivialityThatDoesNotApplyIsSaid) {
  lattice::Web web = pt::centralProjection(kZ0);
  for (int r = 2; r <= 3; ++r)
    for (auto& info : web.info[r - 1]) info = lattice::PolylineInfo{{"geodesic"}, {}, {}};
  const analysis::QualityReport q = analysis::measureQuality(web, {});
  ASSERT_FALSE(q.triviality.has_value());
  EXPECT_TRUE(
      json::parse(qualityToJson(q, nullptr, nullptr, nullptr, "x"))["triviality"].is_null());
  const std::string md = reportMarkdown(q, nullptr, nullptr, nullptr, "x", "job.json");
  EXPECT_NE(md.find("Fig. 4 triviality test: does not apply"), std::string::npos) << md;
  EXPECT_TRUE(pageData(reportHtml(web, q, nullptr, nullptr, "x"))["triviality"].is_null());
}

// report.html: the layer's checkbox and, in the data, Z and its projections onto the planes
// (finite Z) or one segment per plane (ideal Z), in the page's integer coordinates.
TEST(ReportHtml, CarriesTheTrivialityLayer) {
  const lattice::Web central = pt::centralProjection(kZ0);
  const analysis::QualityReport q = analysis::measureQuality(central, {});
  const std::string page = reportHtml(central, q, nullptr, nullptr, "central");
  EXPECT_NE(page.find("id=\"showTriviality\""), std::string::npos);
  const json d = pageData(page);
  const json& t = d["triviality"];
  ASSERT_TRUE(t.is_object());
  EXPECT_TRUE(t["finite"].get<bool>());
  EXPECT_TRUE(t["trivial"].get<bool>());
  EXPECT_EQ(t["projections"].size(), 3u * 39);
  EXPECT_EQ(t["segments"].size(), 6u * 39);
  // Point k of array `key` of the layer, in job coordinates.
  auto at = [](const json& data, const char* key, size_t k) -> Eigen::Vector3d {
    const json& a = data["triviality"][key];
    const Eigen::Vector3d o(data["origin"][0], data["origin"][1], data["origin"][2]);
    return Eigen::Vector3d(a[3 * k].get<double>(), a[3 * k + 1].get<double>(),
                           a[3 * k + 2].get<double>()) *
               data["scale"].get<double>() +
           o;
  };
  const double step = d["scale"];
  EXPECT_LE((at(d, "Z", 0) - kZ0).norm(), 2 * step);
  for (size_t k = 0; k < 39; ++k) EXPECT_LE((at(d, "projections", k) - kZ0).norm(), 2 * step);
  EXPECT_NE(t["warning"].get<std::string>().find("trivial planar web"), std::string::npos);

  const lattice::Web parallel = pt::parallelProjection(kT);
  const json pd =
      pageData(reportHtml(parallel, analysis::measureQuality(parallel, {}), nullptr, nullptr, "p"));
  const json& p = pd["triviality"];
  EXPECT_FALSE(p["finite"].get<bool>());
  EXPECT_TRUE(p["projections"].empty());
  ASSERT_EQ(p["segments"].size(), 6u * 39);
  for (size_t k = 0; k < 39; ++k) {
    const Eigen::Vector3d s = at(pd, "segments", 2 * k + 1) - at(pd, "segments", 2 * k);
    EXPECT_LE(s.normalized().cross(kT).norm(), 1e-4);
  }
}

}  // namespace
}  // namespace hexweb::io
