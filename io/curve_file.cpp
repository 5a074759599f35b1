#include "io/curve_file.h"

#include <stdexcept>

#include "io/job.h"
#include "io/json_reader.h"
#include "io/planar_file.h"

namespace hexweb::io {

namespace {
constexpr int kBsplineSamples = 2000;
}  // namespace

reference::BoundaryCurve parseMasterCurve(const std::string& text,
                                          const std::filesystem::path& file) {
  const std::string name = file.string();
  const Json doc = parseJsonText(text, name);
  const JsonNode root(doc, name);
  if (!doc.is_object())
    root.fail("a curve object ({\"points\": [...]} or a B-spline {\"degree\", \"poles\", ...})",
              describeJson(doc));
  if (root.has("points")) {
    root.requireObject({"points", "closed", "name", "note"});
    const JsonNode pts = root.get("points", "");
    pts.requireArray(2, "an array of at least 2 [x, y, z] points");
    std::vector<Eigen::Vector3d> p;
    for (size_t k = 0; k < pts.size(); ++k) {
      const JsonNode q = pts[k];
      q.requireArray(0, "[x, y, z]");
      if (q.size() != 3) q.failValue("[x, y, z]");
      p.emplace_back(q[0].toFinite(), q[1].toFinite(), q[2].toFinite());
    }
    bool closed = false;
    if (const auto c = root.find("closed")) closed = c->toBool();
    // Distinct as reference::BoundaryCurve counts them: consecutive points apart by more than
    // 1e-12 of the bounding box diagonal (and, closed, the last apart from the first).
    Eigen::Vector3d lo = p.front(), hi = p.front();
    for (const auto& q : p) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const double tol = 1e-12 * (hi - lo).norm();
    std::vector<Eigen::Vector3d> distinct;
    for (const auto& q : p)
      if (distinct.empty() || (q - distinct.back()).norm() > tol) distinct.push_back(q);
    if (closed && distinct.size() > 1 && (distinct.back() - distinct.front()).norm() <= tol)
      distinct.pop_back();
    const size_t total = p.size();
    try {
      return reference::BoundaryCurve(std::move(p), closed);
    } catch (const std::invalid_argument&) {
      pts.fail(std::string("at least ") + (closed ? "3" : "2") + " distinct points",
               std::to_string(total) + " points, " + std::to_string(distinct.size()) +
                   " of them distinct");
    }
  }
  if (root.has("poles")) {
    const planar::NormalPlaneFamily c = readPlanarCurve(root);
    std::vector<Eigen::Vector3d> p;
    for (int k = 0; k <= kBsplineSamples; ++k)
      p.push_back(c.evaluate(c.first() + (c.last() - c.first()) * k / kBsplineSamples).c);
    const bool closed =
        (p.front() - p.back()).norm() <= 1e-12 * (p.front() - p[p.size() / 2]).norm();
    if (closed) p.pop_back();
    try {
      return reference::BoundaryCurve(std::move(p), closed);
    } catch (const std::invalid_argument& e) {
      root.fail("a curve that is not a point", e.what());
    }
  }
  root.requireObject({"points", "closed", "name", "note"});  // names a stray key first
  root.failMissing("points",
                   "a curve: {\"points\": [[x, y, z], ...]} or a B-spline in the hexweb-planar/1 "
                   "curve form {\"degree\", \"poles\", \"knots\", \"multiplicities\"}");
}

reference::BoundaryCurve readMasterCurve(const std::filesystem::path& file) {
  return parseMasterCurve(readTextFile(file, "a readable curve file"), file);
}

}  // namespace hexweb::io
