// io/cad repetition classes (issue 13, part 2): webs whose members are congruent by
// construction (a surface of revolution, a translational surface, a closed non-circular
// section repeated with a shift of its start), one where nothing repeats, a mirror pair, the
// export block's "repetition" options, and the files of `hexweb export` / `hexweb run`.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/cad/export.h"
#include "io/job.h"
#include "io/json_reader.h"
#include "io/web_io.h"
#include "kernel/lattice/plane_fit.h"
#include "tests/io/temp_dir.h"

namespace hexweb::io::cad {
namespace {

using io::testing::TempDir;
constexpr double kPi = 3.14159265358979323846;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A surface of revolution about z on a cylinder lattice (`around` x `rows`): vertex (i, j) at
// angle 2πj/around on the parallel of radius r_i = 1 + 0.15 i + 0.02 i² at height 0.4 i. So
// L1(i) are closed parallels (circles, all radii different), L2(j) the meridians (planar,
// rotations of each other), L3 spirals (rotations of each other, not planar).
lattice::Web revolutionWeb(int around, int rows) {
  lattice::Web w;
  w.lattice = lattice::Lattice::cylinder(around, rows);
  w.V.resize(w.lattice.numVertices(), 3);
  const auto radius = [](int i) { return 1.0 + 0.15 * i + 0.02 * i * i; };
  for (int v = 0; v < w.lattice.numVertices(); ++v) {
    const auto ij = w.lattice.ij(v);
    const double t = 2 * kPi * ij.j / around;
    w.V.row(v) << radius(ij.i) * std::cos(t), radius(ij.i) * std::sin(t), 0.4 * ij.i;
  }
  w.resetInfo();
  for (size_t k = 0; k < w.lattice.polylines(1).size(); ++k) {  // parallels: exact circles
    const auto& pl = w.lattice.polylines(1)[k];
    auto& info = w.info[0][k];
    const double z = w.V(pl.vertices.front(), 2);
    info.properties = {"circular"};
    info.circle = lattice::Circle{Eigen::Vector3d(0, 0, z), Eigen::Vector3d::UnitZ(),
                                  radius(w.lattice.ij(pl.vertices.front()).i)};
    info.plane = lattice::Plane{Eigen::Vector3d::UnitZ(), z};
  }
  for (size_t k = 0; k < w.lattice.polylines(2).size(); ++k) {  // meridians: planes through z
    const auto& pl = w.lattice.polylines(2)[k];
    auto& info = w.info[1][k];
    const double t = 2 * kPi * w.lattice.ij(pl.vertices.front()).j / around;
    info.properties = {"planar"};
    info.plane = lattice::Plane{Eigen::Vector3d(-std::sin(t), std::cos(t), 0), 0.0};
  }
  return w;
}

// A translational surface on an n1 x n2 parallelogram lattice: vertex (i, j) = a(i) + b(j),
// a in the plane y = 0, b in the plane x = 0. L1(i) = a(i) + b (n2 vertices) are translates of
// one another, so are L2(j) = a + b(j) (n1 vertices); each lies in a plane x or y = const.
lattice::Web translationalWeb(int n1, int n2) {
  lattice::Web w;
  w.lattice = lattice::Lattice::parallelogram(n1, n2);
  w.V.resize(w.lattice.numVertices(), 3);
  for (int v = 0; v < w.lattice.numVertices(); ++v) {
    const auto ij = w.lattice.ij(v);
    const Eigen::Vector3d a(0.5 * ij.i, 0, 0.2 * std::sin(0.7 * ij.i));
    const Eigen::Vector3d b(0, 0.5 * ij.j, 0.15 * std::cos(0.6 * ij.j) + 0.02 * ij.j * ij.j);
    w.V.row(v) = (a + b).transpose();
  }
  w.resetInfo();
  for (int r = 1; r <= 2; ++r)
    for (size_t k = 0; k < w.lattice.polylines(r).size(); ++k) {
      const auto& pl = w.lattice.polylines(r)[k];
      auto& info = w.info[r - 1][k];
      info.properties = {"planar"};
      const Eigen::Vector3d n = r == 1 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      info.plane = lattice::Plane{n, n.dot(w.V.row(pl.vertices.front()).transpose())};
    }
  return w;
}

// Keeps the polylines of families 1 and 2 only (all indices up to `n`).
TriHexOptions keepFamilies12(int n) {
  TriHexOptions t;
  std::array<std::vector<int>, 3> lists;
  for (int i = 0; i < n; ++i) lists[0].push_back(i), lists[1].push_back(i);
  t.keep = lists;
  return t;
}

ExportOptions repetitionOptions(double tolerance, bool mirror = false, bool profiles = true) {
  ExportOptions o;
  o.cutlist = true;
  if (profiles) o.profiles = ProfileOptions{0.05, 0.01};
  o.repetition = RepetitionOptions{tolerance, mirror};
  o.file = "job.json";
  return o;
}

// The class of each member by family, as sets of class names.
std::map<int, std::set<std::string>> classesByFamily(const CadExport& cad) {
  std::map<int, std::set<std::string>> out;
  const Repetition& rep = *cad.repetition;
  for (size_t m = 0; m < cad.set.members.size(); ++m)
    out[cad.set.members[m].family].insert(rep.members.classes[rep.members.classOf[m]].name);
  return out;
}

TEST(Repetition, SurfaceOfRevolutionHasOneClassPerParallelAndOneForEachOtherFamily) {
  const int around = 24, rows = 6;
  const CadExport cad = buildExport(revolutionWeb(around, rows), repetitionOptions(0.002));
  ASSERT_TRUE(cad.repetition);
  const Repetition& rep = *cad.repetition;
  ASSERT_EQ(cad.set.members.size(), static_cast<size_t>(rows + 2 * around));
  // By construction: every parallel has its own radius (classes differ by at least 0.15 in
  // RMS radius, > 2 x tolerance), the meridians are rotations of one another, so are the
  // spirals; a (planar) meridian is no spiral.
  EXPECT_EQ(rep.members.classes.size(), static_cast<size_t>(rows + 2));
  const auto fam = classesByFamily(cad);
  EXPECT_EQ(fam.at(1).size(), static_cast<size_t>(rows));
  EXPECT_EQ(fam.at(2).size(), 1u);
  EXPECT_EQ(fam.at(3).size(), 1u);
  EXPECT_NE(*fam.at(2).begin(), *fam.at(3).begin());
  for (const auto& c : rep.members.classes) EXPECT_LT(c.worstDeviation, 1e-9) << c.name;
  // Ribs: one per parallel (annuli of different radii) and one for all meridians.
  ASSERT_EQ(cad.ribs.size(), static_cast<size_t>(rows + around));
  EXPECT_EQ(rep.ribs.classes.size(), static_cast<size_t>(rows + 1));
  for (const auto& c : rep.ribs.classes) EXPECT_LT(c.worstDeviation, 1e-9) << c.name;
  // Mirror images change nothing here (the parallels and meridians are planar, and a spiral's
  // mirror image is a spiral of the other hand, which the web does not have).
  const CadExport mirrored =
      buildExport(revolutionWeb(around, rows), repetitionOptions(0.002, true));
  EXPECT_EQ(mirrored.repetition->members.classes.size(), static_cast<size_t>(rows + 2));
}

TEST(Repetition, TranslationalSurfaceHasOneClassPerFamily) {
  const int n1 = 9, n2 = 7;
  ExportOptions o = repetitionOptions(0.002);
  o.trihex = keepFamilies12(std::max(n1, n2));
  const CadExport cad = buildExport(translationalWeb(n1, n2), o);
  ASSERT_EQ(cad.set.members.size(), static_cast<size_t>(n1 + n2));
  // L1: n1 translates of b (n2 vertices), L2: n2 translates of a (n1 vertices).
  EXPECT_EQ(cad.repetition->members.classes.size(), 2u);
  ASSERT_EQ(cad.ribs.size(), static_cast<size_t>(n1 + n2));
  EXPECT_EQ(cad.repetition->ribs.classes.size(), 2u);
  std::multiset<size_t> counts;
  for (const auto& c : cad.repetition->members.classes) counts.insert(c.items.size());
  EXPECT_EQ(counts, (std::multiset<size_t>{static_cast<size_t>(n1), static_cast<size_t>(n2)}));
}

TEST(Repetition, RandomPerturbationGivesOneClassPerMemberAndRib) {
  const int n1 = 9, n2 = 7;
  lattice::Web w = translationalWeb(n1, n2);
  // Every vertex moved by up to 0.03 per coordinate (15 x the tolerance): no two members or
  // ribs stay within 0.002 of each other.
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  for (int v = 0; v < w.V.rows(); ++v)
    for (int c = 0; c < 3; ++c) w.V(v, c) += u(rng);
  for (int r = 1; r <= 2; ++r)
    for (size_t k = 0; k < w.lattice.polylines(r).size(); ++k) {
      std::vector<Eigen::Vector3d> pts;
      for (int v : w.lattice.polylines(r)[k].vertices) pts.push_back(w.V.row(v).transpose());
      w.info[r - 1][k].plane = lattice::fitPlane(pts);
    }
  ExportOptions o = repetitionOptions(0.002, true);
  o.trihex = keepFamilies12(std::max(n1, n2));
  const CadExport cad = buildExport(w, o);
  EXPECT_EQ(cad.repetition->members.classes.size(), cad.set.members.size());
  EXPECT_EQ(cad.repetition->ribs.classes.size(), cad.ribs.size());
  for (const auto& c : cad.repetition->members.classes) EXPECT_EQ(c.items.size(), 1u);
  // With a tolerance above the perturbation: back to one class per family.
  const CadExport loose = buildExport(w, [&] {
    ExportOptions l = o;
    l.repetition->tolerance = 0.2;
    return l;
  }());
  EXPECT_EQ(loose.repetition->members.classes.size(), 2u);
}

// A closed polygon without symmetry, its copies with other start vertices (and one traversed
// backwards), moved rigidly: one class, found only through the cyclic shifts; a scaled copy is
// another class.
TEST(Repetition, ClassifierMatchesClosedPartsWithAnyStartAndDirection) {
  const int n = 17;
  std::vector<Eigen::Vector3d> poly;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * kPi * k / n + 0.05 * std::sin(3.0 * k);
    const double rho = 1 + 0.2 * std::cos(t) + 0.1 * std::sin(3 * t);
    poly.emplace_back(rho * std::cos(t), rho * std::sin(t), 0.05 * std::sin(2 * t));
  }
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const auto part = [&](int start, bool backwards, double scale) {
    PartShape s;
    s.closed = true;
    s.stride = 1;
    for (int k = 0; k < n; ++k) {
      const int q = ((backwards ? start - k : start + k) % n + n) % n;
      s.points.push_back(R * (scale * poly[q]) + Eigen::Vector3d(3, -1, 2));
    }
    s.samples = n;
    return s;
  };
  const std::vector<PartShape> parts = {part(0, false, 1), part(5, false, 1), part(11, true, 1),
                                        part(3, false, 1.01)};
  const ClassSet c = classifyParts(parts, 0.002, false);
  ASSERT_EQ(c.classes.size(), 2u);
  EXPECT_EQ(c.classOf, (std::vector<int>{0, 0, 0, 1}));
  EXPECT_LT(c.classes[0].worstDeviation, 1e-9);
}

// A closed section without symmetry, ρ(θ) = 1 + 0.2 cos θ + 0.1 sin 3θ, repeated at every
// height with its start vertex one step further round: L1(i) = L1(0) lifted, its vertices
// shifted by i. One class, found only through the cyclic shift.
TEST(Repetition, ClosedMembersMatchWithAnyStartVertex) {
  const int around = 20, rows = 5;
  lattice::Web w;
  w.lattice = lattice::Lattice::cylinder(around, rows);
  w.V.resize(w.lattice.numVertices(), 3);
  for (int v = 0; v < w.lattice.numVertices(); ++v) {
    const auto ij = w.lattice.ij(v);
    const double t = 2 * kPi * (ij.j + ij.i) / around;
    const double rho = 1 + 0.2 * std::cos(t) + 0.1 * std::sin(3 * t);
    w.V.row(v) << rho * std::cos(t), rho * std::sin(t), 0.3 * ij.i;
  }
  w.resetInfo();
  // The exported periodic B-splines (GeomAPI_Interpolate) depend on where their seam is: here
  // they differ by 7.4 mm between the vertices, which agree to 1e-15. A tolerance of 1 cm
  // accepts that; without the cyclic shift the fit would be off by tenths of the radius.
  ExportOptions o = repetitionOptions(0.01, false, false);
  o.trihex = TriHexOptions{};
  std::array<std::vector<int>, 3> keep;
  for (int i = 0; i < rows; ++i) keep[0].push_back(i);
  o.trihex->keep = keep;
  const CadExport cad = buildExport(w, o);
  ASSERT_EQ(cad.set.members.size(), static_cast<size_t>(rows));
  ASSERT_TRUE(cad.set.members[0].closed);
  EXPECT_EQ(cad.repetition->members.classes.size(), 1u);
  EXPECT_LT(cad.repetition->members.classes[0].worstDeviation, 0.01);
  // At the vertices alone (every other sample) the members agree exactly, with a shift.
  const auto vertices = [&](int m) {
    PartShape s = memberShape(cad, m), v = s;
    v.points.clear();
    for (int k = 0; k < s.samples; k += 2) v.points.push_back(s.points[k]);
    v.samples = static_cast<int>(v.points.size());
    v.stride = 1;
    return v;
  };
  for (int m = 1; m < rows; ++m) EXPECT_LT(partDeviation(vertices(0), vertices(m), false), 1e-9);
}

// Two helices of opposite hand, mirror images in the plane x = 2.5 (one lattice row each):
// congruent only through a mirror.
lattice::Web helixPair() {
  lattice::Web w;
  const int n = 12;
  w.lattice = lattice::Lattice::parallelogram(2, n);
  w.V.resize(w.lattice.numVertices(), 3);
  for (int v = 0; v < w.lattice.numVertices(); ++v) {
    const auto ij = w.lattice.ij(v);
    const double t = 0.5 * ij.j;
    const double x = std::cos(t);
    w.V.row(v) << (ij.i == 0 ? x : 5.0 - x), std::sin(t), 0.2 * ij.j;
  }
  w.resetInfo();
  return w;
}

TEST(Repetition, MirrorPairIsOneClassOnlyWithMirror) {
  ExportOptions o = repetitionOptions(0.002, false, false);
  o.trihex = TriHexOptions{};
  std::array<std::vector<int>, 3> keep;
  keep[0] = {0, 1};
  o.trihex->keep = keep;
  const CadExport rigid = buildExport(helixPair(), o);
  ASSERT_EQ(rigid.set.members.size(), 2u);
  EXPECT_EQ(rigid.repetition->members.classes.size(), 2u);
  o.repetition->mirror = true;
  const CadExport mirror = buildExport(helixPair(), o);
  ASSERT_EQ(mirror.repetition->members.classes.size(), 1u);
  EXPECT_EQ(mirror.repetition->members.classes[0].mirrored, 1);
  EXPECT_LT(mirror.repetition->members.classes[0].worstDeviation, 1e-9);
  // The same through the classifier directly, the second helix traversed backwards.
  PartShape a = memberShape(rigid, 0), b = memberShape(rigid, 1);
  std::reverse(b.points.begin(), b.points.end());
  bool mirrored = false;
  EXPECT_LT(partDeviation(a, b, true, &mirrored), 1e-9);
  EXPECT_TRUE(mirrored);
  EXPECT_GT(partDeviation(a, b, false), 0.1);
}

TEST(Repetition, OptionsParseAndBadValuesNameFileAndField) {
  const auto parse = [](const char* text) {
    return parseExportOptions(nlohmann::json::parse(text), "job.json");
  };
  EXPECT_FALSE(parse(R"({"cutlist": true})").repetition);
  EXPECT_FALSE(parse(R"({"repetition": false})").repetition);
  const ExportOptions on = parse(R"({"repetition": true})");
  ASSERT_TRUE(on.repetition);
  EXPECT_FALSE(on.repetition->tolerance);
  EXPECT_FALSE(on.repetition->mirror);
  const ExportOptions full = parse(R"({"repetition": {"tolerance": 0.005, "mirror": true}})");
  EXPECT_DOUBLE_EQ(*full.repetition->tolerance, 0.005);
  EXPECT_TRUE(full.repetition->mirror);
  EXPECT_FALSE(ExportOptions::all().repetition);  // cutlist.csv keeps its columns
  // Default: 2 mm in the web's units.
  EXPECT_DOUBLE_EQ(repetitionTolerance(RepetitionOptions{}, "m"), 0.002);
  EXPECT_DOUBLE_EQ(repetitionTolerance(RepetitionOptions{}, "mm"), 2.0);
  EXPECT_DOUBLE_EQ(repetitionTolerance(RepetitionOptions{0.01, false}, "mm"), 0.01);
  EXPECT_DOUBLE_EQ(repetitionTolerance(RepetitionOptions{}, "in"), 0.002 / 0.0254);
  for (const std::string& u : knownUnits()) EXPECT_GT(metresPerUnit(u), 0) << u;
  try {
    repetitionTolerance(RepetitionOptions{}, "furlong");
    ADD_FAILURE() << "an unknown unit must not be taken as metres";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"furlong\""), std::string::npos) << e.what();
  }

  const auto err = [&](const char* text) { return errorOf([&] { parse(text); }); };
  EXPECT_EQ(err(R"({"repetition": {"tolerance": -1}})"),
            "job.json: export.repetition.tolerance: expected > 0, got -1");
  EXPECT_EQ(err(R"({"repetition": {"tolerance": 0}})"),
            "job.json: export.repetition.tolerance: expected > 0, got 0");
  EXPECT_NE(err(R"({"repetition": {"tolerance": "2mm"}})")
                .find("job.json: export.repetition.tolerance: expected a number > 0"),
            std::string::npos);
  EXPECT_NE(err(R"({"repetition": {"mirror": 1}})")
                .find("job.json: export.repetition.mirror: expected true or false"),
            std::string::npos);
  EXPECT_NE(err(R"({"repetition": {"tolerence": 0.1}})").find("job.json: export.repetition"),
            std::string::npos);
  EXPECT_NE(err(R"({"repetition": {"tolerence": 0.1}})").find("tolerance"), std::string::npos);
  EXPECT_NE(err(R"({"repetition": 2})")
                .find("job.json: export.repetition: expected true, false or an object"),
            std::string::npos);
}

// ---- the files, through the real command line

const std::string kHexweb = std::string(HEXWEB_BINARY_DIR) + "/bin/hexweb";

int run(const std::string& args, const std::filesystem::path& log) {
  const std::string cmd = kHexweb + " " + args + " >" + log.string() + " 2>&1";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::vector<std::vector<std::string>> readCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, ',')) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.push_back("");
    rows.push_back(f);
  }
  return rows;
}

size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? std::string::npos : static_cast<size_t>(it - header.begin());
}

TEST(RepetitionFiles, ExportCommandWritesClassColumnAndClassesCsv) {
  TempDir tmp;
  const int around = 16, rows = 5;
  tmp.write("web.json", webToJson(revolutionWeb(around, rows)));
  tmp.write("job.json", R"({"export": {"cutlist": true, "profiles": {"depth": 0.05,
      "thickness": 0.01}, "repetition": {"tolerance": 0.002}}})");
  ASSERT_EQ(run("export " + (tmp / "web.json").string() + " --job " + (tmp / "job.json").string() +
                    " -o " + (tmp / "out").string(),
                tmp / "log.txt"),
            0)
      << io::testing::readFile(tmp / "log.txt");
  EXPECT_NE(io::testing::readFile(tmp / "log.txt").find("member classes"), std::string::npos);
  const auto cut = readCsv(io::testing::readFile(tmp / "out" / "cutlist.csv"));
  ASSERT_EQ(cut.size(), static_cast<size_t>(rows + 2 * around) + 1);
  const size_t cls = column(cut[0], "class"), ribCls = column(cut[0], "rib_class");
  ASSERT_NE(cls, std::string::npos);
  ASSERT_NE(ribCls, std::string::npos);
  EXPECT_EQ(cut[0].back(), "nodes");
  std::map<std::string, int> memberCount, ribCount;
  for (size_t k = 1; k < cut.size(); ++k) {
    ASSERT_EQ(cut[k].size(), cut[0].size());
    ASSERT_FALSE(cut[k][cls].empty()) << cut[k][0];
    ++memberCount[cut[k][cls]];
    if (!cut[k][ribCls].empty()) ++ribCount[cut[k][ribCls]];
  }
  EXPECT_EQ(memberCount.size(), static_cast<size_t>(rows + 2));
  EXPECT_EQ(ribCount.size(), static_cast<size_t>(rows + 1));

  const auto classes = readCsv(io::testing::readFile(tmp / "out" / "classes.csv"));
  ASSERT_GE(classes.size(), 2u);
  const size_t name = column(classes[0], "class"), kind = column(classes[0], "kind"),
               count = column(classes[0], "count"), worst = column(classes[0], "worst_deviation");
  ASSERT_NE(count, std::string::npos);
  ASSERT_NE(worst, std::string::npos);
  int members = 0, ribs = 0;
  for (size_t k = 1; k < classes.size(); ++k) {
    const int n = std::stoi(classes[k][count]);
    EXPECT_LE(std::stod(classes[k][worst]), 0.002);
    if (classes[k][kind] == "member") {
      members += n;
      EXPECT_EQ(memberCount.at(classes[k][name]), n) << classes[k][name];
    } else {
      ASSERT_EQ(classes[k][kind], "rib");
      ribs += n;
      EXPECT_EQ(ribCount.at(classes[k][name]), n) << classes[k][name];
    }
  }
  EXPECT_EQ(members, rows + 2 * around);
  EXPECT_EQ(ribs, rows + around);
}

TEST(RepetitionFiles, BadRepetitionBlockExitsTwoNamingTheFieldAndWritesNothing) {
  TempDir tmp;
  tmp.write("web.json", webToJson(revolutionWeb(12, 3)));
  const auto job = tmp.write("job.json", R"({"export": {"cutlist": true,
      "repetition": {"tolerance": -0.5}}})");
  EXPECT_EQ(run("export " + (tmp / "web.json").string() + " --job " + job.string() + " -o " +
                    (tmp / "out").string(),
                tmp / "log.txt"),
            2);
  const std::string log = io::testing::readFile(tmp / "log.txt");
  EXPECT_NE(log.find(job.string() + ": export.repetition.tolerance: expected > 0, got -0.5"),
            std::string::npos)
      << log;
  EXPECT_FALSE(std::filesystem::exists(tmp / "out" / "cutlist.csv"));
}

// `hexweb run` with an export block: report.md has the section, report.html the classes.
TEST(RepetitionFiles, RunReportsClassesInReportMdAndHtml) {
  TempDir tmp;
  nlohmann::json job = nlohmann::json::parse(io::testing::readFile(
      std::filesystem::path(HEXWEB_SOURCE_DIR) / "models" / "jobs" / "fig06_planar_web.json"));
  if (job.contains("reference") && job["reference"].contains("surface") &&
      job["reference"]["surface"].is_string())
    job["reference"]["surface"] = (std::filesystem::path(HEXWEB_SOURCE_DIR) / "models" / "jobs" /
                                   job["reference"]["surface"].get<std::string>())
                                      .lexically_normal()
                                      .string();
  job["lattice"]["vertices"] = 300;
  job["export"] = {{"cutlist", true}, {"repetition", {{"tolerance", 0.002}}}};
  const auto jobFile = tmp.write("job.json", job.dump(1));
  ASSERT_EQ(run("run " + jobFile.string() + " -o " + (tmp / "out").string() + " --quiet",
                tmp / "log.txt"),
            0)
      << io::testing::readFile(tmp / "log.txt");
  const std::string md = io::testing::readFile(tmp / "out" / "report.md");
  EXPECT_NE(md.find("## Repetition classes (fabrication)"), std::string::npos);
  const auto cut = readCsv(io::testing::readFile(tmp / "out" / "cutlist.csv"));
  const std::string members = "| members | " + std::to_string(cut.size() - 1) + " | ";
  EXPECT_NE(md.find(members), std::string::npos) << md;
  const std::string html = io::testing::readFile(tmp / "out" / "report.html");
  EXPECT_NE(html.find("\"repetition\":{"), std::string::npos);
  EXPECT_NE(html.find("\"memberClasses\":["), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(tmp / "out" / "classes.csv"));
}

}  // namespace
}  // namespace hexweb::io::cad
