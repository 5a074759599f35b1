// The pipeline library (io/pipeline) without the command line: trimming (trimToCurve), nested
// iteration (solver.levels), jobs given as text, progress and cancel, a web started past the
// reference's border.
#include "io/pipeline/run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "io/web_io.h"
#include "kernel/lattice/multilevel.h"
#include "tests/io/temp_dir.h"

using namespace hexweb;

namespace {

// A flat parallelogram web in a tilted plane: (i + j/2, j·√3/2) on the axes a, b.
const Eigen::Vector3d kA = Eigen::Vector3d(1.0, 0.0, 0.3).normalized();
const Eigen::Vector3d kB = Eigen::Vector3d(0.0, 1.0, -0.2).normalized();
const Eigen::Vector3d kO(-2.0, 1.0, 0.5);

Eigen::Vector3d onPlane(double u, double v) { return kO + u * kA + v * kB; }

lattice::Web tiltedParallelogram(int n) {
  lattice::Web web;
  web.lattice = lattice::Lattice::parallelogram(n, n);
  web.V.resize(web.lattice.numVertices(), 3);
  for (int v = 0; v < web.lattice.numVertices(); ++v) {
    const auto p = web.lattice.ij(v);
    web.V.row(v) = onPlane(p.i + 0.5 * p.j, 0.8660254037844386 * p.j).transpose();
  }
  web.resetInfo();
  return web;
}

// (u, v) of a point of the plane (kA, kB are not orthogonal: solve).
Eigen::Vector2d planeCoords(const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 3, 2> M;
  M << kA, kB;
  return M.colPivHouseholderQr().solve(p - kO);
}

io::JobSpec trimJob() {
  io::JobSpec job;
  job.file = "trim_test.json";
  job.name = "trim-test";
  job.properties.push_back({1, "geodesic", 2, 0, 1.0});
  job.properties.push_back({3, "planar", 3, 1, 1.0});
  return job;
}

}  // namespace

TEST(TrimToCurve, KeepsTheWholeTrianglesInsideTheCircle) {
  const lattice::Web web = [] {
    lattice::Web w = tiltedParallelogram(24);
    for (auto& info : w.info[2]) info.plane = lattice::Plane{};  // a fit, to be dropped
    return w;
  }();
  const Eigen::Vector2d c(13.0, 9.0);
  const double r = 7.3;
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 180; ++k) {
    const double t = 2.0 * M_PI * k / 180;
    pts.push_back(onPlane(c.x() + r * std::cos(t), c.y() + r * std::sin(t)));
  }
  const reference::BoundaryCurve curve(pts, true);
  const io::JobSpec job = trimJob();
  const lattice::Web out = pipeline::trimToCurve(job, web, curve);
  // The polygon's inradius: a safe "inside".
  const double rin = r * std::cos(M_PI / 180);
  auto inside = [&](const Eigen::Vector3d& p) { return (planeCoords(p) - c).norm() < rin; };

  ASSERT_GT(out.lattice.numVertices(), 0);
  std::set<std::pair<int, int>> kept;
  for (int v = 0; v < out.lattice.numVertices(); ++v) {
    const auto q = out.lattice.ij(v);
    kept.insert({q.i, q.j});
    const int f = web.lattice.vertex(q.i, q.j);
    ASSERT_GE(f, 0);
    EXPECT_EQ(out.V.row(v), web.V.row(f)) << "positions carried by (i,j)";
    EXPECT_LT((planeCoords(out.V.row(v).transpose()) - c).norm(), r)
        << "kept vertex (" << q.i << "," << q.j << ") outside the circle";
  }
  // Every lattice triangle with its three vertices inside is kept, as a triangle.
  std::set<std::array<int, 3>> outTris;
  for (const auto& t : out.lattice.triangles()) {
    std::array<int, 3> key;
    for (int k = 0; k < 3; ++k)
      key[k] = web.lattice.vertex(out.lattice.ij(t[k]).i, out.lattice.ij(t[k]).j);
    outTris.insert(key);
  }
  int insideTriangles = 0;
  for (const auto& t : web.lattice.triangles()) {
    if (!(inside(web.V.row(t[0]).transpose()) && inside(web.V.row(t[1]).transpose()) &&
          inside(web.V.row(t[2]).transpose())))
      continue;
    ++insideTriangles;
    EXPECT_TRUE(outTris.count(t)) << "inside triangle " << t[0] << "," << t[1] << "," << t[2];
  }
  EXPECT_GT(insideTriangles, 100);
  EXPECT_EQ(static_cast<int>(out.lattice.triangles().size()), insideTriangles);
  // Properties re-assigned to the new polylines (by lattice index), fits dropped.
  for (int r2 = 1; r2 <= 3; ++r2) {
    const auto& pls = out.lattice.polylines(r2);
    ASSERT_EQ(out.info[r2 - 1].size(), pls.size()) << "family " << r2;
    for (size_t k = 0; k < pls.size(); ++k) {
      const auto& props = out.info[r2 - 1][k].properties;
      const bool want = (r2 == 1 && lattice::selectsIndex(pls[k].index, 2, 0)) ||
                        (r2 == 3 && lattice::selectsIndex(pls[k].index, 3, 1));
      EXPECT_EQ(props.size(), want ? 1u : 0u) << "family " << r2 << " index " << pls[k].index;
      if (want) {
        EXPECT_EQ(props[0], r2 == 1 ? "geodesic" : "planar");
      }
      EXPECT_FALSE(out.info[r2 - 1][k].plane.has_value());
      EXPECT_FALSE(out.info[r2 - 1][k].circle.has_value());
    }
  }
  // A curve beside the web: nothing to keep.
  std::vector<Eigen::Vector3d> away;
  for (int k = 0; k < 60; ++k) {
    const double t = 2.0 * M_PI * k / 60;
    away.push_back(onPlane(100.0 + std::cos(t), 100.0 + std::sin(t)));
  }
  EXPECT_THROW(pipeline::trimToCurve(job, web, reference::BoundaryCurve(away, true)),
               io::InputError);
}

namespace {

// A small Fig. 7-like job: a wavy closed curve, a footprint lattice reaching past it, geodesic
// on all three families, fairing II, the curve on the web.
std::filesystem::path writeGeodesicJob(const io::testing::TempDir& dir, int levels) {
  nlohmann::json curve;
  curve["closed"] = true;
  curve["points"] = nlohmann::json::array();
  for (int k = 0; k < 240; ++k) {
    const double t = 2.0 * M_PI * k / 240;
    curve["points"].push_back(
        {10.0 * std::cos(t), 7.0 * std::sin(t), 0.8 * std::cos(2.0 * t) + 0.3 * std::sin(t)});
  }
  dir.write("curve.json", curve.dump());
  nlohmann::json job = {
      {"format", "hexweb-job/1"},
      {"name", "levels-" + std::to_string(levels)},
      {"units", "m"},
      {"reference", {{"boundary", "curve.json"}}},
      {"lattice", {{"domain", "footprint"}, {"vertices", 1200}, {"margin", 2}}},
      {"init", {{"method", "pca-plane"}}},
      {"properties",
       {{{"family", 1}, {"property", "geodesic"}, {"weight", 1e-3}},
        {{"family", 2}, {"property", "geodesic"}, {"weight", 1e-3}},
        {{"family", 3}, {"property", "geodesic"}, {"weight", 1e-3}}}},
      {"fairing", {{{"family", {1, 2, 3}}, {"order", 2}, {"weight", 1}}}},
      {"boundary", {{"mode", "on-web"}, {"weight", 1}, {"trim", true}}},
      {"solver",
       {{"levels", levels},
        {"max_iterations", 40},
        {"time_limit_s", 60},
        {"targets", {{"max_kappa_g", 0.05}, {"fairness_ii", 0.001}, {"boundary", 0.001}}}}}};
  return dir.write("job-" + std::to_string(levels) + ".json", job.dump(2));
}

}  // namespace

TEST(Pipeline, NestedIterationOnAGeodesicBoundaryJob) {
  io::testing::TempDir dir;
  for (int levels : {1, 3}) {
    const auto t0 = std::chrono::steady_clock::now();
    const pipeline::LoadedJob lj = pipeline::loadJob(writeGeodesicJob(dir, levels));
    ASSERT_EQ(lj.job.solver.levels, levels);
    const pipeline::RunResult r = pipeline::runJob(lj, {});
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(r.summary.usable()) << r.summary.message;
    EXPECT_GE(r.web.lattice.numVertices(), 1200);
    EXPECT_EQ(r.web.lattice.numVertices(), r.initial.lattice.numVertices());
    EXPECT_TRUE(r.web.V.allFinite());
    const bool mentionsCoarse = r.summary.message.find("coarse levels") != std::string::npos;
    EXPECT_EQ(mentionsCoarse, levels > 1) << "levels " << levels << ": " << r.summary.message;
    if (levels == 3) {
      // Both coarse levels, by their vertex counts (the chain of coarsen()).
      const auto c1 = lattice::coarsen(r.initial.lattice);
      ASSERT_TRUE(c1.has_value());
      const auto c2 = lattice::coarsen(*c1);
      ASSERT_TRUE(c2.has_value());
      ASSERT_GE(c2->numVertices(), 64);
      for (const auto& c : {*c1, *c2})
        EXPECT_NE(r.summary.message.find(" on " + std::to_string(c.numVertices()) + " vertices"),
                  std::string::npos)
            << r.summary.message;
    }
    // boundary.trim: the web cut to the curve.
    EXPECT_TRUE(r.trimmed);
    EXPECT_GT(r.trimmedWeb.lattice.numVertices(), 0);
    EXPECT_LT(r.trimmedWeb.lattice.numVertices(), r.web.lattice.numVertices());
    ASSERT_TRUE(r.quality.kappaG.applies());
    EXPECT_LE(*r.quality.kappaG.relative(), 0.05)
        << "levels " << levels << ": " << r.summary.message;
    ASSERT_TRUE(r.quality.boundary.applies());
    EXPECT_LE(*r.quality.boundary.relative(), 0.001) << "levels " << levels;
    std::printf("levels %d: %s, kappa_g %.4g, boundary %.3g, %.2f s\n", levels,
                r.summary.message.c_str(), *r.quality.kappaG.relative(),
                *r.quality.boundary.relative(), s);
  }
}

namespace {

// A small planar job on a paraboloid patch given as an OBJ next to the job (relative path).
std::string planarJobText(const io::testing::TempDir& dir, int maxIterations) {
  std::ostringstream obj;
  const int n = 12;
  for (int a = 0; a <= n; ++a)
    for (int b = 0; b <= n; ++b) {
      const double x = -6.0 + 12.0 * a / n, y = -6.0 + 12.0 * b / n;
      obj << "v " << x << " " << y << " " << 0.05 * x * x - 0.03 * y * y << "\n";
    }
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const int v = a * (n + 1) + b + 1;
      obj << "f " << v << " " << v + n + 1 << " " << v + 1 << "\n"
          << "f " << v + 1 << " " << v + n + 1 << " " << v + n + 2 << "\n";
    }
  dir.write("patch.obj", obj.str());
  const nlohmann::json job = {
      {"format", "hexweb-job/1"},
      {"name", "in-memory"},
      {"units", "m"},
      {"reference", {{"surface", "patch.obj"}}},
      {"lattice", {{"vertices", 400}}},
      {"init", {{"method", "closest"}}},
      {"properties",
       {{{"family", 1}, {"property", "planar"}, {"weight", 1}},
        {{"family", 2}, {"property", "planar"}, {"weight", 1}},
        {{"family", 3}, {"property", "planar"}, {"weight", 1}}}},
      {"fairing", {{{"family", {1, 2, 3}}, {"order", 2}, {"weight", 0.01}}}},
      {"proximity", {{"weight", 1}}},
      {"solver", {{"max_iterations", maxIterations}, {"levels", 1}}}};
  return job.dump(2);
}

}  // namespace

// A job as text resolves its reference against the origin's folder, and its messages name the
// origin and the field, as a file's do.
TEST(Pipeline, JobTextResolvesPathsAndNamesTheOrigin) {
  io::testing::TempDir dir;
  const std::string text = planarJobText(dir, 30);
  const pipeline::LoadedJob lj = pipeline::loadJobText(text, dir / "variant.json");
  ASSERT_NE(lj.surface, nullptr);
  EXPECT_EQ(lj.job.name, "in-memory");
  nlohmann::json bad = nlohmann::json::parse(text);
  bad["lattice"]["vertices"] = -3;
  try {
    pipeline::loadJobText(bad.dump(), dir / "variant.json");
    FAIL() << "a negative vertex count was accepted";
  } catch (const io::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("variant.json"), std::string::npos) << m;
    EXPECT_NE(m.find("lattice.vertices"), std::string::npos) << m;
  }
  bad = nlohmann::json::parse(text);
  bad["reference"]["surface"] = "missing.obj";
  try {
    pipeline::loadJobText(bad.dump(), dir / "variant.json");
    FAIL() << "a missing reference was accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.obj"), std::string::npos) << e.what();
  }
}

// Progress sees every iteration with the term names; the same job from the file and from text
// gives the same web.
TEST(Pipeline, ProgressAndTextEqualsFile) {
  io::testing::TempDir dir;
  const std::string text = planarJobText(dir, 30);
  const auto file = dir.write("job.json", text);
  int calls = 0, last = -1;
  std::vector<std::string> names;
  pipeline::RunControl control;
  control.progress = [&](const solve::IterationInfo& it, const std::vector<std::string>& n) {
    ++calls;
    EXPECT_GT(it.iteration, last);
    last = it.iteration;
    names = n;
  };
  const pipeline::RunResult fromFile = pipeline::runJob(pipeline::loadJob(file), control);
  EXPECT_FALSE(fromFile.cancelled);
  EXPECT_GE(calls, fromFile.summary.iterations);
  EXPECT_GT(calls, 0);
  EXPECT_EQ(names, fromFile.summary.termNames);
  EXPECT_TRUE(std::any_of(names.begin(), names.end(),
                          [](const std::string& n) { return n.rfind("planar", 0) == 0; }))
      << names.size() << " terms, the first " << (names.empty() ? "" : names[0]);
  const pipeline::RunResult fromText = pipeline::runJob(pipeline::loadJobText(text, file));
  EXPECT_EQ(fromText.summary.iterations, fromFile.summary.iterations);
  EXPECT_LT((fromText.web.V - fromFile.web.V).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(fromFile.solveSeconds, 0.0);
}

// The cancel flag stops the solve after the iteration it is seen in; the web is where the solve
// was, finite, and the summary says the caller stopped it. Set before the run, no iteration runs.
TEST(Pipeline, CancelStopsTheSolve) {
  io::testing::TempDir dir;
  const pipeline::LoadedJob lj = pipeline::loadJobText(planarJobText(dir, 200), dir / "job.json");
  std::atomic<bool> cancel{false};
  int calls = 0;
  pipeline::RunControl control;
  control.cancel = &cancel;
  control.progress = [&](const solve::IterationInfo&, const std::vector<std::string>&) {
    if (++calls == 3) cancel = true;
  };
  const pipeline::RunResult r = pipeline::runJob(lj, control);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.summary.termination, solve::Termination::UserStopped);
  EXPECT_EQ(r.summary.message, "stopped by the caller");
  EXPECT_EQ(calls, 3);
  EXPECT_TRUE(r.web.V.allFinite());
  EXPECT_GT((r.web.V - r.initial.V).norm(), 0.0);  // three iterations moved it

  cancel = true;
  const pipeline::RunResult before = pipeline::runJob(lj, control);
  EXPECT_TRUE(before.cancelled);
  EXPECT_EQ(before.summary.iterations, 0);
  EXPECT_EQ((before.web.V - before.initial.V).norm(), 0.0);
}

// A planar web started 2% wider than the dome z = 0.9 - 0.25x² - 0.18y² + 0.05xy over
// [-1.3, 1.3] x [-1, 1] (the bench's dome; the start's vertices on the dome continued past its
// border, as prolongation extrapolates a coarse web's border row): the proximity term brings
// every vertex back over the footprint. With the distance along the direction to the closest
// point alone as its model, planarity and fairing held 20 vertices up to 7.9 mm past the
// border after these 30 iterations (E 4.7e-7; 1.9e-10 with the border line's distance; checked
// by building this test on the former term). With `stop: energy` as in the bench's runs: the
// default stop (figures stall) left the former model's web over the footprint here.
TEST(Pipeline, AWebStartedPastTheBorderComesBackOverTheReference) {
  io::testing::TempDir dir;
  std::ostringstream obj;
  const int nx = 121, ny = 93;
  auto dome = [](double x, double y) { return 0.9 - 0.25 * x * x - 0.18 * y * y + 0.05 * x * y; };
  obj.precision(12);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = -1.3 + 2.6 * i / (nx - 1), y = -1.0 + 2.0 * j / (ny - 1);
      obj << "v " << x << " " << y << " " << dome(x, y) << "\n";
    }
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i + 1;
      obj << "f " << a << " " << a + 1 << " " << a + nx + 1 << "\nf " << a << " " << a + nx + 1
          << " " << a + nx << "\n";
    }
  dir.write("dome.obj", obj.str());
  nlohmann::json job = {{"format", "hexweb-job/1"},
                        {"name", "past-the-border"},
                        {"units", "m"},
                        {"reference", {{"surface", "dome.obj"}}},
                        {"lattice", {{"domain", "footprint"}, {"vertices", 1500}}},
                        {"init", {{"method", "closest"}}},
                        {"properties",
                         {{{"family", 1}, {"property", "planar"}, {"weight", 9}},
                          {{"family", 2}, {"property", "planar"}, {"weight", 9}},
                          {{"family", 3}, {"property", "planar"}, {"weight", 9}}}},
                        {"fairing", {{{"family", {1, 2, 3}}, {"order", 3}, {"weight", 0.01}}}},
                        {"proximity", {{"mode", "web-to-reference"}, {"weight", 1}}},
                        {"solver", {{"levels", 1}, {"time_limit_s", 1e-9}}}};
  lattice::Web start =
      pipeline::runJob(pipeline::loadJobText(job.dump(), dir / "start.json")).initial;
  auto past = [](const lattice::Web& w, int* count) {
    double worst = 0.0;
    *count = 0;
    for (int v = 0; v < w.V.rows(); ++v) {
      const double d = std::max(std::abs(w.V(v, 0)) - 1.3, std::abs(w.V(v, 1)) - 1.0);
      if (d > 0.0) ++*count;
      worst = std::max(worst, d);
    }
    return worst;
  };
  for (int v = 0; v < start.V.rows(); ++v) {
    start.V(v, 0) *= 1.02;
    start.V(v, 1) *= 1.02;
    start.V(v, 2) = dome(start.V(v, 0), start.V(v, 1));
  }
  int out = 0;
  EXPECT_GT(past(start, &out), 0.01);
  EXPECT_GT(out, 20);
  dir.write("start-web.json", io::webToJson(start));
  job.erase("lattice");  // the file's
  job["init"] = {{"method", "file"}, {"file", "start-web.json"}};
  job["solver"] = {{"levels", 1}, {"max_iterations", 30}, {"stop", "energy"}};
  const pipeline::RunResult r =
      pipeline::runJob(pipeline::loadJobText(job.dump(), dir / "job.json"));
  // Within 0.1 mm (measured: 7.6e-6 m; the former model 7.9 mm).
  EXPECT_LT(past(r.web, &out), 1e-4) << out << " vertices past the border";
  EXPECT_LT(r.summary.finalEnergy, 1e-8);
}
