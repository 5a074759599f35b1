#include "io/cad/repetition.h"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include "io/cad/export.h"

namespace hexweb::io::cad {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v, int digits = 6) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// The parameters a part is sampled at: each vertex's and the midpoint of each span (the closing
// span of a closed member too).
std::vector<double> sampleParams(const Member& m, double period) {
  const size_t n = m.params.size();
  std::vector<double> t;
  t.reserve(2 * n);
  for (size_t k = 0; k < n; ++k) {
    t.push_back(m.params[k]);
    if (k + 1 < n) {
      t.push_back(0.5 * (m.params[k] + m.params[k + 1]));
    } else if (m.closed && period > 0) {
      // The closing span ends at the first vertex one period on, in the traversal's direction.
      const double turns = std::round((m.params[n - 1] - m.params[0]) / period);
      t.push_back(0.5 * (m.params[k] + m.params[0] + turns * period));
    }
  }
  return t;
}

template <class Curve>
double periodOf(const Curve& c) {
  return c->IsPeriodic() ? c->Period() : c->LastParameter() - c->FirstParameter();
}

// Shape descriptors a fit within t moves by at most 2t (Weyl's inequality for the principal
// RMS extents, the triangle inequality for the chords).
struct Descriptor {
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();  // descending
  std::vector<double> chords;                         // per track, open parts only
};

struct Prepared {
  const PartShape* shape = nullptr;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> centred;
  std::vector<double> radius;  // |centred|: a fit within t changes each by at most t
  double sumSq = 0;
  Descriptor d;
};

Prepared prepare(const PartShape& s) {
  Prepared p;
  p.shape = &s;
  const size_t N = s.points.size();
  for (const auto& q : s.points) p.centroid += q;
  if (N) p.centroid /= static_cast<double>(N);
  p.centred.resize(N);
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < N; ++i) {
    p.centred[i] = s.points[i] - p.centroid;
    p.sumSq += p.centred[i].squaredNorm();
    p.radius.push_back(p.centred[i].norm());
    C += p.centred[i] * p.centred[i].transpose();
  }
  if (N) C /= static_cast<double>(N);
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvalues();
  for (int c = 0; c < 3; ++c) p.d.extents[c] = std::sqrt(std::max(0.0, ev[2 - c]));
  if (!s.closed && s.samples > 0)
    for (int k = 0; k < s.tracks; ++k)
      p.d.chords.push_back(
          (s.points[k * s.samples] - s.points[k * s.samples + s.samples - 1]).norm());
  return p;
}

bool compatible(const PartShape& a, const PartShape& b) {
  return a.tracks == b.tracks && a.samples == b.samples && a.closed == b.closed &&
         a.stride == b.stride && a.samples > 0;
}

bool descriptorsAllow(const Descriptor& a, const Descriptor& b, double slack) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(a.extents[c] - b.extents[c]) > slack) return false;
  for (size_t k = 0; k < a.chords.size() && k < b.chords.size(); ++k)
    if (std::abs(a.chords[k] - b.chords[k]) > slack) return false;
  return true;
}

// Best fit of b onto a over the traversals: the smallest max point distance, below `cap`
// (returns a value > cap when no traversal gets there). Rigid motions first; with `mirror`,
// mirror images (improper orthogonal maps) too when no rigid motion fits within `cap` (with an
// infinite cap: always, and a mirror fit counts only when it is clearly better).
double bestFit(const Prepared& a, const Prepared& b, bool mirror, double cap, bool* mirroredOut) {
  const PartShape& s = *a.shape;
  const int S = s.samples, T = s.tracks;
  const double Ntot = static_cast<double>(S) * T;
  double best = kInf;
  bool bestMirrored = false;
  const int shifts = s.closed ? S / s.stride : 1;
  std::vector<int> map(S);
  for (int improper = 0; improper < (mirror ? 2 : 1); ++improper) {
    if (improper == 1 && best <= cap && std::isfinite(cap)) break;
    for (int dir = 0; dir < 2; ++dir)
      for (int sh = 0; sh < shifts; ++sh) {
        const int off = sh * s.stride;
        for (int i = 0; i < S; ++i) {
          if (s.closed)
            map[i] = dir == 0 ? (i + off) % S : ((off - i) % S + S) % S;
          else
            map[i] = dir == 0 ? i : S - 1 - i;
        }
        const double limit = std::min(cap, best);
        // Distances to the centroid: the least-squares fit maps centroid to centroid, so a fit
        // within `limit` changes none of them by more than that (cheap, no fit needed).
        if (std::isfinite(limit)) {
          bool far = false;
          for (int k = 0; k < T && !far; ++k)
            for (int i = 0; i < S; ++i)
              if (std::abs(a.radius[k * S + i] - b.radius[k * S + map[i]]) > limit) {
                far = true;
                break;
              }
          if (far) continue;
        }
        // Cross-covariance of the centred point sets under this correspondence.
        Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
        for (int k = 0; k < T; ++k)
          for (int i = 0; i < S; ++i)
            H.noalias() += a.centred[k * S + i] * b.centred[k * S + map[i]].transpose();
        const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const Eigen::Vector3d sv = svd.singularValues();
        const Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
        const double det = (V * U.transpose()).determinant();
        // The best proper (improper) orthogonal map a -> b: R = V diag(1, 1, ±1) Uᵀ with
        // det R = +1 (-1).
        const double sign3 = (det > 0) == (improper == 0) ? 1.0 : -1.0;
        const double trace = sv[0] + sv[1] + sign3 * sv[2];
        const double sse = std::max(0.0, a.sumSq + b.sumSq - 2.0 * trace);
        // The RMS distance bounds the max from below.
        if (std::sqrt(sse / Ntot) > limit) continue;
        const Eigen::Vector3d dg(1.0, 1.0, sign3);
        const Eigen::Matrix3d R = V * dg.asDiagonal() * U.transpose();
        double worst2 = 0;
        const double limit2 = limit * limit;
        for (int k = 0; k < T && worst2 <= limit2; ++k)
          for (int i = 0; i < S; ++i) {
            worst2 = std::max(worst2,
                              (R * a.centred[k * S + i] - b.centred[k * S + map[i]]).squaredNorm());
            if (worst2 > limit2) break;
          }
        if (worst2 > limit2) continue;
        const double w = std::sqrt(worst2);
        // A mirror fit replaces a rigid one only when clearly better (planar parts fit both).
        const bool better = improper == 0 ? w < best : w < best * (1 - 1e-9) - 1e-300;
        if (better) {
          best = w;
          bestMirrored = improper == 1;
        }
      }
  }
  if (mirroredOut) *mirroredOut = bestMirrored;
  return best;
}

}  // namespace

PartShape memberShape(const CadExport& cad, int member) {
  const Member& m = cad.set.members[member];
  PartShape s;
  s.closed = m.closed;
  s.tracks = 1;
  s.stride = 2;
  for (double t : sampleParams(m, periodOf(m.curve))) {
    const gp_Pnt p = m.curve->Value(t);
    s.points.emplace_back(p.X(), p.Y(), p.Z());
  }
  s.samples = static_cast<int>(s.points.size());
  return s;
}

PartShape ribShape(const CadExport& cad, int rib) {
  const Rib& r = cad.ribs[rib];
  const Member& m = cad.set.members[r.member];
  PartShape s;
  s.closed = m.closed;
  s.tracks = 2;
  s.stride = 2;
  const std::vector<double> t = sampleParams(m, periodOf(m.curve2d));
  // The flat profile (plane coordinates, z = 0): the member edge, then the offset edge.
  for (const Handle(Geom2d_Curve) & c : {m.curve2d, r.inner})
    for (double x : t) {
      const gp_Pnt2d p = c->Value(x);
      s.points.emplace_back(p.X(), p.Y(), 0.0);
    }
  s.samples = static_cast<int>(t.size());
  return s;
}

double partDeviation(const PartShape& a, const PartShape& b, bool mirror, bool* mirroredOut) {
  if (mirroredOut) *mirroredOut = false;
  if (!compatible(a, b)) return kInf;
  return bestFit(prepare(a), prepare(b), mirror, kInf, mirroredOut);
}

ClassSet classifyParts(const std::vector<PartShape>& parts, double tolerance, bool mirror) {
  const size_t n = parts.size();
  std::vector<Prepared> prep(n);
  tbb::parallel_for(size_t(0), n, [&](size_t i) { prep[i] = prepare(parts[i]); });
  ClassSet out;
  out.classOf.assign(n, -1);
  out.deviation.assign(n, 0.0);
  out.mirrored.assign(n, 0);
  // Representatives per (closed, tracks, samples, stride), ordered by their largest extent.
  using Key = std::tuple<bool, int, int, int>;
  std::map<Key, std::multimap<double, int>> reps;
  for (size_t i = 0; i < n; ++i) {
    const PartShape& s = parts[i];
    const Prepared& p = prep[i];
    // A fit within t moves every descriptor by at most 2t; the slack allows for rounding.
    const double slack =
        2.0 * tolerance + 1e-12 * std::max(1.0, p.d.extents[0] + p.centroid.norm());
    auto& bucket = reps[Key{s.closed, s.tracks, s.samples, s.stride}];
    int bestClass = -1;
    double best = kInf;
    bool bestMirrored = false;
    if (s.samples > 0)
      for (auto it = bucket.lower_bound(p.d.extents[0] - slack);
           it != bucket.end() && it->first <= p.d.extents[0] + slack; ++it) {
        const int c = it->second;
        const Prepared& r = prep[out.classes[c].representative];
        if (!descriptorsAllow(r.d, p.d, slack)) continue;
        ++out.fits;
        bool mirrored = false;
        const double dev = bestFit(r, p, mirror, std::min(tolerance, best), &mirrored);
        if (dev <= tolerance && dev < best) {
          best = dev;
          bestClass = c;
          bestMirrored = mirrored;
        }
      }
    if (bestClass < 0) {
      RepetitionClass rc;
      rc.representative = static_cast<int>(i);
      bestClass = static_cast<int>(out.classes.size());
      out.classes.push_back(rc);
      bucket.emplace(p.d.extents[0], bestClass);
      best = 0;
      bestMirrored = false;
    }
    RepetitionClass& rc = out.classes[bestClass];
    rc.items.push_back(static_cast<int>(i));
    rc.worstDeviation = std::max(rc.worstDeviation, best);
    rc.mirrored += bestMirrored ? 1 : 0;
    out.classOf[i] = bestClass;
    out.deviation[i] = best;
    out.mirrored[i] = bestMirrored ? 1 : 0;
  }
  return out;
}

double repetitionTolerance(const RepetitionOptions& options, const std::string& units) {
  return options.tolerance ? *options.tolerance : 0.002 / metresPerUnit(units);
}

Repetition classifyRepetition(const CadExport& cad, const RepetitionOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  Repetition rep;
  rep.units = cad.units;
  rep.mirror = options.mirror;
  rep.tolerance = repetitionTolerance(options, cad.units);
  const int nm = static_cast<int>(cad.set.members.size());
  const int nr = static_cast<int>(cad.ribs.size());
  std::vector<PartShape> members(nm), ribs(nr);
  tbb::parallel_for(0, nm, [&](int i) { members[i] = memberShape(cad, i); });
  tbb::parallel_for(0, nr, [&](int i) { ribs[i] = ribShape(cad, i); });
  rep.members = classifyParts(members, rep.tolerance, options.mirror);
  // A plate turned over is its mirror image: ribs always fit mirrored (their samples are
  // planar, so the proper fit already finds it).
  rep.ribs = classifyParts(ribs, rep.tolerance, false);
  for (size_t c = 0; c < rep.members.classes.size(); ++c)
    rep.members.classes[c].name = "M" + std::to_string(c + 1);
  for (size_t c = 0; c < rep.ribs.classes.size(); ++c)
    rep.ribs.classes[c].name = "R" + std::to_string(c + 1);
  for (const Member& m : cad.set.members)
    rep.memberRefs.push_back({m.family, m.index, m.part, m.name});
  for (const Rib& r : cad.ribs) rep.ribMember.push_back(r.member);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

std::string classesCsv(const CadExport& cad, const Repetition& rep) {
  std::ostringstream o;
  o << "class,kind,count,representative,vertices,closed,length,rib_area,worst_deviation,"
       "mirrored,items\n";
  const auto rows = [&](const ClassSet& set, bool ribs) {
    for (const RepetitionClass& c : set.classes) {
      const int mi = ribs ? cad.ribs[c.representative].member : c.representative;
      const Member& m = cad.set.members[mi];
      o << c.name << "," << (ribs ? "rib" : "member") << "," << c.items.size() << ","
        << (ribs ? cad.ribs[c.representative].name : m.name) << "," << m.vertices.size() << ","
        << (m.closed ? 1 : 0) << "," << num(m.length, 12) << ","
        << (ribs ? num(cad.ribs[c.representative].area, 9) : "") << "," << num(c.worstDeviation, 6)
        << "," << c.mirrored << ",";
      for (size_t k = 0; k < c.items.size(); ++k)
        o << (k ? ";" : "")
          << (ribs ? cad.ribs[c.items[k]].name : cad.set.members[c.items[k]].name);
      o << "\n";
    }
  };
  rows(rep.members, false);
  rows(rep.ribs, true);
  return o.str();
}

std::string repetitionMarkdown(const Repetition& rep) {
  std::ostringstream o;
  o << "\n## Repetition classes (fabrication)\n\n";
  o << "Parts that are the same part up to a rigid motion"
    << (rep.mirror ? " or a mirror image" : "") << ", within " << num(rep.tolerance) << " "
    << rep.units
    << " (absolute: the largest point distance to the class's first part after the best rigid "
       "fit). Members are compared by their curve at the vertices and between them, ribs by "
       "their profile outline (a rib turned over is the same plate). classes.csv lists the "
       "classes, cutlist.csv gives each member's.\n\n";
  o << "| parts | count | classes | largest class | worst deviation |\n|---|---|---|---|---|\n";
  const auto row = [&](const char* what, const ClassSet& s) {
    size_t largest = 0;
    double worst = 0;
    for (const auto& c : s.classes) {
      largest = std::max(largest, c.items.size());
      worst = std::max(worst, c.worstDeviation);
    }
    o << "| " << what << " | " << s.classOf.size() << " | " << s.classes.size() << " | " << largest
      << " | " << num(worst) << " |\n";
  };
  row("members", rep.members);
  if (!rep.ribs.classOf.empty()) row("ribs", rep.ribs);
  // The largest classes by count.
  const auto top = [&](const char* what, const ClassSet& s, bool ribs) {
    std::vector<int> order;
    for (size_t c = 0; c < s.classes.size(); ++c)
      if (s.classes[c].items.size() > 1) order.push_back(static_cast<int>(c));
    if (order.empty()) return;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return s.classes[a].items.size() > s.classes[b].items.size();
    });
    o << "\nRepeated " << what << " (largest classes): ";
    const size_t shown = std::min<size_t>(order.size(), 8);
    for (size_t k = 0; k < shown; ++k) {
      const RepetitionClass& c = s.classes[order[k]];
      const int mi = ribs ? rep.ribMember[c.representative] : c.representative;
      o << (k ? ", " : "") << c.name << " × " << c.items.size() << " (like " << (ribs ? "rib " : "")
        << rep.memberRefs[mi].name << ")";
    }
    if (order.size() > shown) o << ", and " << order.size() - shown << " more";
    o << ".\n";
  };
  top("members", rep.members, false);
  top("ribs", rep.ribs, true);
  o << "\nClassified in " << num(rep.seconds, 3) << " s.\n";
  return o.str();
}

}  // namespace hexweb::io::cad
