// Issue 3, "what it must show 2": the bundled Fig. 11 row jobs, copied byte for byte as a new
// user would copy an example and changed only in the reference they point at, work on boundary
// curves and surfaces the project never bundled. The figures in quality.json are checked against
// the paper's bounds and against an independent recomputation from web.json (the test oracles
// of tests/oracles.h, nothing of hexweb's but its command line).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/apps/run_folder.h"
#include "tests/apps/web_json.h"
#include "tests/oracles.h"

namespace fs = std::filesystem;
using Eigen::Vector2d;
using Eigen::Vector3d;
using nlohmann::json;

namespace {

const std::string kHexweb = std::string(HEXWEB_BINARY_DIR) + "/bin/hexweb";
const fs::path kJobs = fs::path(HEXWEB_SOURCE_DIR) / "models" / "jobs";

struct Result {
  int code;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

json readJson(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

Result runHexweb(const std::string& args, const fs::path& errFile) {
  const std::string cmd = kHexweb + " " + args + " >/dev/null 2>" + errFile.string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(errFile)};
}

class TempDir {
 public:
  TempDir() {
    static int n = 0;
    path_ = fs::temp_directory_path() /
            ("hexweb_unseen_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path operator/(const std::string& s) const { return path_ / s; }

 private:
  fs::path path_;
};

// A copy of a bundled job with one quoted string replaced (exactly one occurrence), checked to
// differ from the original in that JSON value only.
std::string copyJobReplacing(const std::string& jobName, const std::string& from,
                             const std::string& to, const json::json_pointer& where) {
  const std::string original = slurp(kJobs / jobName);
  const std::string quoted = "\"" + from + "\"";
  const std::size_t at = original.find(quoted);
  EXPECT_NE(at, std::string::npos) << jobName << " does not reference " << from;
  EXPECT_EQ(original.find(quoted, at + 1), std::string::npos) << from << " occurs twice";
  std::string copy = original;
  copy.replace(at, quoted.size(), "\"" + to + "\"");
  json expect = json::parse(original);
  expect[where] = to;
  EXPECT_EQ(json::parse(copy), expect) << "the copy must change " << where << " only";
  return copy;
}

using hexweb::testing::untrimmedOf;

// ---- web.json, read independently: tests/apps/web_json.h; figures: tests/oracles.h ------------

using hexweb::oracle::Web;

Web readWeb(const fs::path& p) { return hexweb::oracle::readWebJson(p); }

// The plane of the curve's outline (the trimmed web must lie inside it): its principal axes.
struct Plane {
  Vector3d mean, u, v;
  Vector2d toPlane(const Vector3d& p) const { return {u.dot(p - mean), v.dot(p - mean)}; }
};

Plane fitPlane(const std::vector<Vector3d>& P) {
  const hexweb::oracle::Axes ax = hexweb::oracle::principalAxes(P);
  return {ax.mean, ax.line, ax.normal.cross(ax.line)};
}

bool insidePolygon(const std::vector<Vector2d>& poly, const Vector2d& q) {
  bool in = false;
  for (std::size_t k = 0, m = poly.size() - 1; k < poly.size(); m = k++) {
    const Vector2d &a = poly[k], &b = poly[m];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < a.x() + (q.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      in = !in;
  }
  return in;
}

// ---- unseen boundary curves --------------------------------------------------------------------

struct CurveCase {
  const char* name;
  std::function<std::vector<Vector3d>()> make;
};

void PrintTo(const CurveCase& c, std::ostream* os) { *os << c.name; }

constexpr int kCurvePoints = 480;

// (a) A kidney/bean plan 24 x 14 m; the height goes up and down 2 m twice around.
std::vector<Vector3d> kidney() {
  std::vector<Vector3d> P;
  for (int k = 0; k < kCurvePoints; ++k) {
    const double t = 2 * M_PI * k / kCurvePoints;
    // y in [-1.5, 0.75] (max at t = π/6), dented to 0.5 at t = π/2.
    P.emplace_back(12 * std::cos(t), 14 / 2.25 * (std::sin(t) + 0.5 * std::cos(2 * t) + 0.375),
                   2 * std::cos(2 * t));
  }
  return P;
}

// (b) A rounded triangle 20 m across (straight sides, corner arcs of radius 3 m), lifted at the
// corner on +x by 3 m (z quadratic in x, so the curve is not planar).
std::vector<Vector3d> roundedTriangle() {
  const double rho = 3, across = 20, Rt = (across - 2 * rho) / 1.5;
  std::vector<Vector2d> corner;
  for (int k = 0; k < 3; ++k)
    corner.emplace_back(Rt * std::cos(2 * M_PI * k / 3), Rt * std::sin(2 * M_PI * k / 3));
  const double side = Rt * std::sqrt(3.0), arc = 2 * M_PI / 3 * rho;
  const double total = 3 * (side + arc);
  std::vector<Vector3d> P;
  for (int k = 0; k < kCurvePoints; ++k) {
    double s = total * k / kCurvePoints;
    const int c = static_cast<int>(s / (side + arc));
    s -= c * (side + arc);
    const double a0 = 2 * M_PI * c / 3 - M_PI / 3;  // outward normal at the arc's start
    Vector2d p;
    if (s < arc) {
      const double a = a0 + s / rho;
      p = corner[c] + rho * Vector2d(std::cos(a), std::sin(a));
    } else {
      const double a1 = a0 + 2 * M_PI / 3;
      const Vector2d from = corner[c] + rho * Vector2d(std::cos(a1), std::sin(a1));
      const Vector2d to = corner[(c + 1) % 3] + rho * Vector2d(std::cos(a1), std::sin(a1));
      p = from + (to - from) * ((s - arc) / side);
    }
    P.emplace_back(p.x(), p.y(), 0);
  }
  double lo = 1e300, hi = -1e300;
  for (const auto& p : P) lo = std::min(lo, p.x()), hi = std::max(hi, p.x());
  for (auto& p : P) p.z() = 3 * std::pow((p.x() - lo) / (hi - lo), 2);
  return P;
}

// (c) A near-circle of radius 8 m with a small saddle rim.
std::vector<Vector3d> saddleCircle() {
  std::vector<Vector3d> P;
  for (int k = 0; k < kCurvePoints; ++k) {
    const double t = 2 * M_PI * k / kCurvePoints, r = 8 + 0.3 * std::sin(3 * t);
    P.emplace_back(r * std::cos(t), r * std::sin(t), 1.2 * std::cos(2 * t));
  }
  return P;
}

class UnseenCurves : public ::testing::TestWithParam<CurveCase> {};

TEST_P(UnseenCurves, Fig07JobGivesGeodesicWebThroughTheCurve) {
  const CurveCase& cc = GetParam();
  TempDir d;
  const std::vector<Vector3d> curve = cc.make();
  json cj;
  cj["closed"] = true;
  for (const auto& p : curve) cj["points"].push_back({p.x(), p.y(), p.z()});
  write(d / "curve.json", cj.dump());
  write(d / "job.json",
        copyJobReplacing("fig07_geodesic_boundary.json", "../surfaces/fig07_boundary.json",
                         "curve.json", json::json_pointer("/reference/boundary")));
  const Result r =
      runHexweb("run " + (d / "job.json").string() + " -o " + (d / "out").string() + " --quiet",
                d / "err.txt");
  ASSERT_EQ(r.code, 0) << cc.name << ": " << r.err;

  const json q = readJson(untrimmedOf(d / "out", "quality.json"));
  const json& f = q.at("figures");
  const Web web = readWeb(untrimmedOf(d / "out", "web.json"));
  const double diag = web.diagonal();
  EXPECT_NEAR(q.at("bbox_diagonal").get<double>(), diag, 1e-9 * diag);

  // Geodesic curvature, all three families (tests/oracles.h: ring angles by Kahan's formula).
  const std::array<double, 3> kg = hexweb::oracle::maxKappaG(web).family;
  const double kgMax = *std::max_element(kg.begin(), kg.end());
  for (int r3 = 0; r3 < 3; ++r3) {
    const std::string L = "L" + std::to_string(r3 + 1);
    ASSERT_GE(kg[r3], 0.0) << L << " has no geodesic polyline";
    EXPECT_NEAR(f["max_kappa_g"]["per_family"][L]["absolute"].get<double>(), kg[r3], 1e-9 * kg[r3])
        << cc.name << " " << L;
  }
  EXPECT_NEAR(f["max_kappa_g"]["relative"].get<double>(), kgMax * diag, 1e-9 * kgMax * diag);
  EXPECT_LE(f["max_kappa_g"]["relative"].get<double>(), 0.05) << cc.name;

  // Boundary on the web: the curve's distance to the web's triangles at quality.json's 8000
  // arc-length samples of the curve (tests/oracles.h arcLengthSamples), by brute force.
  const double bdry = hexweb::oracle::maxDistanceToMesh(
      hexweb::oracle::arcLengthSamples(curve, true, 8000), web.mesh());
  const double reported = f["boundary"]["absolute"].get<double>();
  EXPECT_NEAR(reported, bdry, 1e-9 * diag) << cc.name;
  EXPECT_LE(f["boundary"]["relative"].get<double>(), 0.001) << cc.name;
  EXPECT_LE(bdry / diag, 0.001) << cc.name;

  // The trimmed web lies inside the curve's plan outline (in the curve's best-fit plane).
  const Plane plane = fitPlane(curve);
  std::vector<Vector2d> outline;
  for (const auto& p : curve) outline.push_back(plane.toPlane(p));
  const Web trimmed = readWeb(d / "out" / "web.json");  // the result: trimmed
  int outside = 0;
  for (const auto& v : trimmed.V) outside += insidePolygon(outline, plane.toPlane(v)) ? 0 : 1;
  EXPECT_EQ(outside, 0) << cc.name << ": trimmed vertices outside the curve";
  EXPECT_GT(trimmed.V.size(), web.V.size() / 3) << cc.name;

  std::cout << "[unseen curve " << cc.name << "] vertices " << web.V.size() << " (trimmed "
            << trimmed.V.size() << "), diag " << diag << "; max kappa_g relative: quality "
            << f["max_kappa_g"]["relative"].get<double>() << ", recomputed " << kgMax * diag
            << " (L1 " << kg[0] * diag << ", L2 " << kg[1] * diag << ", L3 " << kg[2] * diag
            << "); boundary relative: quality " << f["boundary"]["relative"].get<double>()
            << ", recomputed " << bdry / diag
            << "; solver: " << q["solver"]["message"].get<std::string>() << std::endl;
}

INSTANTIATE_TEST_SUITE_P(Unseen, UnseenCurves,
                         ::testing::Values(CurveCase{"kidney", kidney},
                                           CurveCase{"rounded_triangle", roundedTriangle},
                                           CurveCase{"saddle_circle", saddleCircle}),
                         [](const auto& info) { return std::string(info.param.name); });

// ---- unseen surfaces for the circular case -----------------------------------------------------

struct SurfaceCase {
  const char* name;
  std::function<void(const fs::path&)> write;
};

void writeObj(const fs::path& p, const std::vector<Vector3d>& V,
              const std::vector<std::array<int, 3>>& F) {
  std::ofstream o(p);
  o.precision(10);
  for (const auto& v : V) o << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& f : F) o << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << "\n";
}

// A barrel vault z = sqrt(R² − y²) − c, R = 18 m, over x in [−14, 14], y in [−9, 9] (a 60 x 40
// grid), its rim at z = 0, with the axis slightly bent in plan (y shifted by 0.008 x²).
void writeBentVault(const fs::path& p) {
  const int nx = 60, ny = 40;
  const double R = 18, c = std::sqrt(R * R - 81);
  std::vector<Vector3d> V;
  std::vector<std::array<int, 3>> F;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double x = -14 + 28.0 * i / (nx - 1), y = -9 + 18.0 * j / (ny - 1);
      V.emplace_back(x, y + 0.008 * x * x, std::sqrt(R * R - y * y) - c);
    }
  for (int i = 0; i + 1 < nx; ++i)
    for (int j = 0; j + 1 < ny; ++j) {
      const int a = i * ny + j, b = (i + 1) * ny + j, cc = a + 1, dd = b + 1;
      F.push_back({a, b, cc});
      F.push_back({b, dd, cc});
    }
  writeObj(p, V, F);
}

// The cap of the ellipsoid with semi-axes 16, 12, 5 m above z = 2, moved down to stand on z = 0:
// 48 rings of 120 vertices around a centre vertex.
void writeEllipsoidCap(const fs::path& p) {
  const int rings = 48, around = 120;
  const double smax = std::sqrt(1 - 0.16);  // 5 sqrt(1 − s²) = 2
  std::vector<Vector3d> V{{0, 0, 3}};
  std::vector<std::array<int, 3>> F;
  for (int k = 1; k <= rings; ++k)
    for (int m = 0; m < around; ++m) {
      const double s = smax * k / rings, t = 2 * M_PI * m / around;
      V.emplace_back(16 * s * std::cos(t), 12 * s * std::sin(t), 5 * std::sqrt(1 - s * s) - 2);
    }
  const auto at = [&](int k, int m) { return k == 0 ? 0 : 1 + (k - 1) * around + m % around; };
  for (int m = 0; m < around; ++m) F.push_back({0, at(1, m), at(1, m + 1)});
  for (int k = 1; k < rings; ++k)
    for (int m = 0; m < around; ++m) {
      F.push_back({at(k, m), at(k + 1, m), at(k + 1, m + 1)});
      F.push_back({at(k, m), at(k + 1, m + 1), at(k, m + 1)});
    }
  writeObj(p, V, F);
}

void PrintTo(const SurfaceCase& c, std::ostream* os) { *os << c.name; }

class UnseenSurfaces : public ::testing::TestWithParam<SurfaceCase> {};

TEST_P(UnseenSurfaces, Fig10JobGivesCircularArcs) {
  const SurfaceCase& sc = GetParam();
  TempDir d;
  sc.write(d / "roof.obj");
  write(d / "job.json",
        copyJobReplacing("fig10_geodesic_circular.json", "../surfaces/fig10_cap.obj", "roof.obj",
                         json::json_pointer("/reference/surface")));
  const Result r =
      runHexweb("run " + (d / "job.json").string() + " -o " + (d / "out").string() + " --quiet",
                d / "err.txt");
  ASSERT_EQ(r.code, 0) << sc.name << ": " << r.err;

  const json q = readJson(untrimmedOf(d / "out", "quality.json"));
  const json& f = q.at("figures");
  const Web web = readWeb(untrimmedOf(d / "out", "web.json"));
  const double diag = web.diagonal();
  EXPECT_NEAR(q.at("bbox_diagonal").get<double>(), diag, 1e-9 * diag);

  // Circularity of the polylines of family 3 asked to be circular, by the test oracle (its own
  // PCA plane by Jacobi rotations and Pratt circle by Chernov's Newton iteration): the same
  // definition, so the same value.
  int circular = 0;
  for (const auto& pl : web.polylines)
    if (pl.family == 3 && pl.has("circular") && pl.vertices.size() >= 4) ++circular;
  EXPECT_GT(circular, 10) << sc.name;
  const double circ = hexweb::oracle::circularity(web).family[2];
  const double reported = f["circularity"]["absolute"].get<double>();
  EXPECT_NEAR(reported, circ, 1e-9 * diag) << sc.name;
  EXPECT_LE(f["circularity"]["relative"].get<double>(), 0.002) << sc.name;

  // Geodesic curvature of families 1 and 2.
  const std::array<double, 3> kg = hexweb::oracle::maxKappaG(web).family;
  for (int r2 = 0; r2 < 2; ++r2) {
    const std::string L = "L" + std::to_string(r2 + 1);
    ASSERT_GE(kg[r2], 0.0) << L << " has no geodesic polyline";
    EXPECT_NEAR(f["max_kappa_g"]["per_family"][L]["absolute"].get<double>(), kg[r2], 1e-9 * kg[r2])
        << sc.name << " " << L;
    EXPECT_NEAR(f["max_kappa_g"]["per_family"][L]["relative"].get<double>(), kg[r2] * diag,
                1e-9 * kg[r2] * diag)
        << sc.name << " " << L;
  }
  EXPECT_LT(kg[2], 0.0) << "family 3 is not asked to be geodesic";

  std::cout << "[unseen surface " << sc.name << "] vertices " << web.V.size() << ", diag " << diag
            << ", circular polylines " << circular << "; circularity relative: quality "
            << f["circularity"]["relative"].get<double>() << ", recomputed " << circ / diag
            << "; max kappa_g relative: quality L1 "
            << f["max_kappa_g"]["per_family"]["L1"]["relative"].get<double>() << " L2 "
            << f["max_kappa_g"]["per_family"]["L2"]["relative"].get<double>() << ", recomputed L1 "
            << kg[0] * diag << " L2 " << kg[1] * diag << "; planarity "
            << f["planarity"]["relative"].get<double>() << ", proximity "
            << f["proximity"]["relative"].get<double>() << ", boundary "
            << f["boundary"]["relative"].get<double>()
            << "; solver: " << q["solver"]["message"].get<std::string>() << std::endl;
}

INSTANTIATE_TEST_SUITE_P(Unseen, UnseenSurfaces,
                         ::testing::Values(SurfaceCase{"bent_vault", writeBentVault},
                                           SurfaceCase{"ellipsoid_cap", writeEllipsoidCap}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
