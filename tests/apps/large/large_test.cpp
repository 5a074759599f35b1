// The bundled 100k-vertex job (issue 15, item 2): models/jobs/tower_top_planar_100k.json, a
// planar web on the tower top at twenty times the paper's Fig. 6 vertex count, names only its
// properties, weights and reference. `hexweb run` must give at least 100,000 vertices, the Fig. 11
// row "4, 6" figures recomputed from web.json by the test oracles (tests/oracles.h: each planar
// polyline's distance to its own least-squares plane, fairness III), and a non-trivial planar web
// (paper Sec. 2, Fig. 4) by an independent homogeneous test: the planes (n, −d/D) of the planar
// polylines, as unit 4-vectors, have a common point (finite, or at infinity for one common
// direction) exactly when the smallest eigenvalue of Σ p pᵀ is 0; its rms residual must exceed
// the program's tolerance 0.005. The time is measured by bench-large (README), not here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/apps/web_json.h"
#include "tests/oracles.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kHexweb = std::string(HEXWEB_BINARY_DIR) + "/bin/hexweb";
const fs::path kJob =
    fs::path(HEXWEB_SOURCE_DIR) / "models" / "jobs" / "tower_top_planar_100k.json";

json readJson(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

TEST(Large, HundredThousandVertexPlanarWebMeetsFig11Row46AndIsNotTrivial) {
  const fs::path dir = fs::temp_directory_path() / ("hexweb_large_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cmd = kHexweb + " run " + kJob.string() + " -o " + (dir / "out").string() +
                          " --quiet 2>" + (dir / "err.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const hexweb::oracle::Web w = hexweb::oracle::readWebJson(dir / "out" / "web.json");
  const json q = readJson(dir / "out" / "quality.json");
  const double D = w.diagonal();
  EXPECT_GE(w.V.size(), 100000u);
  // Fig. 11 row "4, 6": m_planar <= 0.009, m_fair,III <= 0.01, m_prox <= 0.002 (relative).
  const double planarity = hexweb::oracle::planarity(w).overall() / D;
  const double fairness = hexweb::oracle::fairness(w, {1, 2, 3}, 3).overall() / D;
  EXPECT_LE(planarity, 0.009);
  EXPECT_LE(fairness, 0.01);
  EXPECT_NEAR(planarity, q["figures"]["planarity"]["relative"].get<double>(), 1e-9);
  EXPECT_NEAR(fairness, q["figures"]["fairness_iii"]["relative"].get<double>(), 1e-9);
  EXPECT_LE(q["figures"]["proximity"]["relative"].get<double>(), 0.002);
  // Fig. 4, homogeneous: no common point of the planes, finite or at infinity.
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  int planes = 0;
  for (const auto& pl : w.polylines) {
    if (!pl.has("planar") || pl.vertices.size() < 4) continue;
    const auto P = w.points(pl);
    const auto axes = hexweb::oracle::principalAxes(P);
    const Eigen::Vector3d& n = axes.normal;
    Eigen::Vector4d h(n.x(), n.y(), n.z(), -n.dot(axes.mean) / D);
    h.normalize();
    M += h * h.transpose();
    ++planes;
  }
  ASSERT_GE(planes, 1000);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(M);
  const double rms = std::sqrt(std::max(0.0, eig.eigenvalues()[0]) / planes);
  EXPECT_GT(rms, 0.005) << "a trivial planar web: the planes share a point or a direction";
  EXPECT_FALSE(q["triviality"]["trivial"].get<bool>());
  fs::remove_all(dir);
}

}  // namespace
