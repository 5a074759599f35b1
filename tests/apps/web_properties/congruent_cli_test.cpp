// Congruence to a master curve (paper Sec. 3.3, remark after Example 7) end to end, on the
// bundled surface of revolution (models/surfaces/make_revolution.py): the meridian job makes
// every L2 polyline congruent to the profile within 1e-4 of the diagonal (checked by an
// independent rigid fit from web.json), the job across the meridians cannot be and its report names
// the worst polylines, "each-other" brings the polylines closer to each other, `hexweb dof` counts
// 2n − 6 per polyline, and bad inputs exit 2 naming the field, writing nothing.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "cli_helpers.h"

using namespace hexweb::cli13;
using nlohmann::json;

namespace {

fs::path congruentModels() { return models() / "congruent"; }

std::vector<Eigen::Vector3d> vertices(const json& web) {
  std::vector<Eigen::Vector3d> V;
  for (const auto& v : web.at("vertices")) V.emplace_back(v[0], v[1], v[2]);
  return V;
}

double diagonal(const std::vector<Eigen::Vector3d>& V) {
  Eigen::Vector3d lo = V[0], hi = V[0];
  for (const auto& p : V) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

// An independent best rigid fit of points P to the polyline C (not hexweb's code): chord-length
// stations of P laid onto C at 2000 start offsets in both directions, Kabsch (SVD) on the
// matched points, the best one refined by 500 rounds of point-to-point ICP with brute-force
// closest points; returns the max distance of the moved points to C. Any rigid motion's max
// distance bounds the best fit's from above, so "<= tol" here proves "within tol of C".
struct Polyline3 {
  std::vector<Eigen::Vector3d> p;
  std::vector<double> s;  // arc length at each point
};

Polyline3 polyline(std::vector<Eigen::Vector3d> p) {
  Polyline3 c{std::move(p), {0.0}};
  for (size_t k = 1; k < c.p.size(); ++k) c.s.push_back(c.s.back() + (c.p[k] - c.p[k - 1]).norm());
  return c;
}

Eigen::Vector3d pointAt(const Polyline3& c, double s) {
  s = std::clamp(s, 0.0, c.s.back());
  size_t k = 1;
  while (k + 1 < c.p.size() && c.s[k] < s) ++k;
  const double t = (s - c.s[k - 1]) / std::max(c.s[k] - c.s[k - 1], 1e-300);
  return c.p[k - 1] + t * (c.p[k] - c.p[k - 1]);
}

Eigen::Vector3d closestOn(const Polyline3& c, const Eigen::Vector3d& x) {
  Eigen::Vector3d best = c.p[0];
  for (size_t k = 0; k + 1 < c.p.size(); ++k) {
    const Eigen::Vector3d a = c.p[k], ab = c.p[k + 1] - c.p[k];
    const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    if ((a + t * ab - x).norm() < (best - x).norm()) best = a + t * ab;
  }
  return best;
}

void rigid(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
           Eigen::Matrix3d& R, Eigen::Vector3d& t) {
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < a.size(); ++k) ca += a[k], cb += b[k];
  ca /= a.size(), cb /= b.size();
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < a.size(); ++k) H += (a[k] - ca) * (b[k] - cb).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  R = svd.matrixV() * D * svd.matrixU().transpose();
  t = cb - R * ca;
}

double independentDeviation(const std::vector<Eigen::Vector3d>& P, const Polyline3& C) {
  std::vector<double> st{0.0};
  for (size_t k = 1; k < P.size(); ++k) st.push_back(st.back() + (P[k] - P[k - 1]).norm());
  double bestE = HUGE_VAL;
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  std::vector<Eigen::Vector3d> q(P.size());
  for (int dir = 0; dir < 2; ++dir)
    for (int k = 0; k <= 2000; ++k) {
      const double s0 = std::max(C.s.back() - st.back(), 0.0) * k / 2000.0;
      for (size_t i = 0; i < P.size(); ++i)
        q[i] = pointAt(C, s0 + (dir ? st.back() - st[i] : st[i]));
      Eigen::Matrix3d R1;
      Eigen::Vector3d t1;
      rigid(P, q, R1, t1);
      double e = 0.0;
      for (size_t i = 0; i < P.size(); ++i) e += (R1 * P[i] + t1 - q[i]).squaredNorm();
      if (e < bestE) bestE = e, R = R1, t = t1;
    }
  for (int it = 0; it < 500; ++it) {
    for (size_t i = 0; i < P.size(); ++i) q[i] = closestOn(C, R * P[i] + t);
    rigid(P, q, R, t);
  }
  double worst = 0.0;
  for (const auto& p : P) worst = std::max(worst, (R * p + t - closestOn(C, R * p + t)).norm());
  return worst;
}

Polyline3 profile() {
  std::vector<Eigen::Vector3d> pts;
  const json curve = readJson(models() / "surfaces" / "revolution_profile.json");
  for (const auto& p : curve["points"])
    pts.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  return polyline(std::move(pts));
}

std::string job(const std::string& properties, const std::string& extra = "") {
  const std::string m = congruentModels().string();
  return R"({ "format": "hexweb-job/1", "name": "congruent-test",
    "reference": { "surface": ")" +
         m + R"(/../surfaces/revolution.obj" },
    "init": { "method": "file", "file": ")" +
         m + R"(/revolution_start.json" },
    "properties": [ )" +
         properties + R"( ],
    "fairing": [ { "family": [1, 2, 3], "order": 3, "weight": 0.0001 } ],
    "proximity": { "weight": 1 } )" +
         extra + "}";
}

}  // namespace

TEST(CongruentCli, MeridiansBecomeCongruentToTheProfile) {
  TempDir d;
  const Result r = run("run " + (congruentModels() / "meridians.json").string() + " -o " +
                       (d / "out").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const json q = readJson(d / "out" / "quality.json");
  ASSERT_TRUE(q.contains("congruence") && q["congruence"].is_object()) << q.dump();
  const auto& c = q["congruence"];
  EXPECT_LE(c["relative"].get<double>(), 1e-4);
  EXPECT_GT(q["initial_congruence"]["relative"].get<double>(), 1e-3);  // the twisted start
  ASSERT_EQ(c["polylines"].size(), 11u);  // every L2 polyline of the 9 x 11 lattice
  for (const auto& p : c["polylines"]) EXPECT_LE(p["relative"].get<double>(), 1e-4) << p.dump();
  // Independently from web.json: each L2 polyline within 1e-4 of the diagonal of the profile.
  // (They end congruent to parts of the profile, not necessarily along meridians: an 8-edge
  // polyline has many near-congruent placements on a 13 m profile.)
  const json web = readJson(d / "out" / "web.json");
  const auto V = vertices(web);
  const double D = diagonal(V);
  const auto prof = profile();
  int checked = 0;
  for (const auto& pl : web["polylines"]) {
    if (pl["family"] != 2) continue;
    std::vector<Eigen::Vector3d> P;
    for (const auto& v : pl["vertices"]) P.push_back(V[v.get<int>()]);
    EXPECT_LE(independentDeviation(P, prof), 1e-4 * D) << "L2(" << pl["index"] << ")";
    ++checked;
  }
  EXPECT_EQ(checked, 11);
  // The start was not congruent: its L2 polylines are twisted by 16 degrees about the axis.
  const json start = readJson(congruentModels() / "revolution_start.json");
  const auto S = vertices(start);
  double startWorst = 0.0;
  for (const auto& pl : start["polylines"]) {
    if (pl["family"] != 2) continue;
    std::vector<Eigen::Vector3d> P;
    for (const auto& v : pl["vertices"]) P.push_back(S[v.get<int>()]);
    startWorst = std::max(startWorst, independentDeviation(P, prof));
  }
  EXPECT_GT(startWorst, 1e-3 * D);
  const std::string md = slurp(d / "out" / "report.md");
  EXPECT_NE(md.find("Congruence to the master curve"), std::string::npos);
}

TEST(CongruentCli, AcrossTheMeridiansTheReportNamesTheWorstPolylines) {
  TempDir d;
  const Result r = run("run " + (congruentModels() / "across.json").string() + " -o " +
                       (d / "out").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const json q = readJson(d / "out" / "quality.json");
  const auto& c = q["congruence"];
  ASSERT_TRUE(c.is_object()) << q.dump();
  ASSERT_EQ(c["polylines"].size(), 9u);  // every L1 polyline
  const auto& worst = c["polylines"][0];
  // Measured 1.45e-4 (5.2e-4 before the exact finish; the meridian job reaches 2.9e-5): not
  // within the 1e-4 the achievable model meets, while the web stays on the surface.
  EXPECT_GT(worst["relative"].get<double>(), 1e-4) << "not achievable on the surface";
  EXPECT_LE(q["figures"]["proximity"]["relative"].get<double>(), 1e-4);
  EXPECT_DOUBLE_EQ(worst["relative"].get<double>(), c["relative"].get<double>());
  for (size_t k = 1; k < c["polylines"].size(); ++k)
    EXPECT_GE(c["polylines"][k - 1]["relative"].get<double>(),
              c["polylines"][k]["relative"].get<double>());
  const std::string md = slurp(d / "out" / "report.md");
  EXPECT_NE(md.find("| " + worst["polyline"].get<std::string>() + " |"), std::string::npos) << md;
}

TEST(CongruentCli, EachOtherRunsAndDofCounts) {
  TempDir d;
  write(d / "each.json",
        job(R"({ "family": 2, "property": "congruent", "curve": "each-other", "weight": 1 })"));
  const Result r =
      run("run " + (d / "each.json").string() + " -o " + (d / "out").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const json q = readJson(d / "out" / "quality.json");
  const auto& c = q["congruence"];
  ASSERT_EQ(c["polylines"].size(), 11u);
  int masters = 0;
  for (const auto& p : c["polylines"]) masters += p["master"].get<bool>() ? 1 : 0;
  EXPECT_EQ(masters, 1);
  // Much closer to each other than at the start (measured: 2.9e-2 at the start, 1.4e-3 after).
  const Result start = run("check " + (congruentModels() / "revolution_start.json").string() +
                           " --job " + (d / "each.json").string() + " --json");
  ASSERT_EQ(start.code, 0) << start.err;
  const double before = json::parse(start.out)["congruence"]["relative"];
  EXPECT_LT(c["relative"].get<double>(), 0.2 * before) << before;
  // d.o.f.: 11 L2 polylines of 9 vertices, 2n - 6 = 12 each; each-other: the master none.
  const Result a = run("dof " + (congruentModels() / "meridians.json").string() + " --json");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(json::parse(a.out)["conditions"].get<long>(), 11 * 12);
  const Result b = run("dof " + (d / "each.json").string() + " --json");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(json::parse(b.out)["conditions"].get<long>(), 10 * 12);
}

TEST(CongruentCli, ABezierMasterCurveInThePlanarFileForm) {
  TempDir d;
  write(d / "bezier.json", R"({"poles": [[9, 0, 0], [10, 0, 4], [7, 0, 8], [4.5, 0, 9.5]]})");
  write(d / "job.json", job(R"({ "family": 2, "property": "congruent", "curve": ")" +
                                (d / "bezier.json").string() + R"(" })",
                            R"(, "solver": { "max_iterations": 3 })"));
  const Result r =
      run("run " + (d / "job.json").string() + " -o " + (d / "out").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(readJson(d / "out" / "quality.json")["congruence"].is_object());
}

TEST(CongruentCli, BadInputsExitTwoNamingTheFieldAndWriteNothing) {
  TempDir d;
  write(d / "one_point.json", R"({"points": [[1, 2, 3]]})");
  write(d / "same_points.json", R"({"points": [[1, 2, 3], [1, 2, 3]]})");
  write(d / "no_curve.json", R"({"vertices": [[1, 2, 3]]})");
  struct Case {
    std::string name, properties, expect1, expect2;
  };
  const std::vector<Case> cases = {
      {"missing_file", R"({ "family": 2, "property": "congruent", "curve": "nowhere.json" })",
       "properties[0].curve", "nowhere.json"},
      {"one_point",
       R"({ "family": 2, "property": "congruent", "curve": ")" + (d / "one_point.json").string() +
           R"(" })",
       "properties[0].curve", "points"},
      {"same_points",
       R"({ "family": 2, "property": "congruent", "curve": ")" + (d / "same_points.json").string() +
           R"(" })",
       "properties[0].curve", "distinct"},
      {"not_a_curve",
       R"({ "family": 2, "property": "congruent", "curve": ")" + (d / "no_curve.json").string() +
           R"(" })",
       "properties[0].curve", "vertices"},
      {"family_out_of_range", R"({ "family": 4, "property": "congruent", "curve": "each-other" })",
       "properties[0].family", "4"},
      {"no_curve_key", R"({ "family": 2, "property": "congruent" })", "properties[0].curve",
       "missing"},
      {"curve_on_planar", R"({ "family": 2, "property": "planar", "curve": "each-other" })",
       "properties[0].curve", "congruent"},
  };
  for (const auto& c : cases) {
    write(d / (c.name + ".job.json"), job(c.properties));
    const Result r =
        run("run " + (d / (c.name + ".job.json")).string() + " -o " + (d / "out").string());
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.name + ".job.json"), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect1), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect2), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(d / "out")) << c.name;
  }
}
