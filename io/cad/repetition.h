// Repetition classes of the exported members and rib profiles (issue 13, part 2): which parts
// are the same part, up to a rigid motion (and, for members, optionally a mirror image), within
// a tolerance. Fabrication cost depends on how many different parts there are; the classes go
// into cutlist.csv (class columns), classes.csv and report.md / report.html of a run.
//
// What is compared (io/cad/README.md, "Repetition classes"):
// - a member: its exported curve at the parameters of its vertices and at the midpoints between
//   them (2n - 1 points, 2n for a closed member), in space;
// - a rib: its planar profile outline, the member edge and the offset edge at those same
//   parameters (the square ends join their ends), as a plate in space: turning a plate over is a
//   rigid motion, so a rib is always in one class with its mirror image.
// Two parts are compared point to point, in both directions of traversal (and every start
// vertex of a closed part), by the least-squares rigid motion (Kabsch); their deviation is the
// largest point distance after that fit. A part joins the class of the representative it fits
// best (smallest deviation) among those it fits within the tolerance, or starts a new class
// with itself as representative; the count of vertices and closedness must agree (a part is
// its curve with its nodes).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "io/cad/export_options.h"

namespace hexweb::io::cad {

struct CadExport;

// A part as the classifier sees it: `tracks` point sequences of equal length in lockstep
// (a member: 1, a rib: 2 = member edge and offset edge), samples per vertex step `stride`.
struct PartShape {
  std::vector<Eigen::Vector3d> points;  // track-major: tracks x samples
  int tracks = 1;
  int samples = 0;  // per track
  int stride = 2;   // samples between consecutive vertices (cyclic shifts of a closed part)
  bool closed = false;
};

struct RepetitionClass {
  std::string name;           // "M1", "R1"; numbered in the order of first appearance
  int representative = -1;    // item (member / rib index) the others were fitted to
  std::vector<int> items;     // in cut-list order
  double worstDeviation = 0;  // max over the items of their deviation from the representative
  int mirrored = 0;           // items that fit only as a mirror image
};

struct ClassSet {
  std::vector<RepetitionClass> classes;
  std::vector<int> classOf;       // per item: index into classes
  std::vector<double> deviation;  // per item: deviation from its class's representative
  std::vector<char> mirrored;     // per item: matched as a mirror image
  long long fits = 0;             // rigid fits tried (after the descriptor pre-filter)
};

struct Repetition {
  double tolerance = 0;
  bool mirror = false;
  std::string units = "m";
  ClassSet members;  // items: CadExport::set.members
  ClassSet ribs;     // items: CadExport::ribs
  // Member identity per item (for the report page, which knows polylines, not members).
  struct Ref {
    int family = 1, index = 0, part = 0;
    std::string name;
  };
  std::vector<Ref> memberRefs;
  std::vector<int> ribMember;  // per rib: its member
  double seconds = 0;          // classification time (sampling + classes)
};

// Samples of a member / rib for the classifier (see the header comment).
PartShape memberShape(const CadExport& cad, int member);
PartShape ribShape(const CadExport& cad, int rib);

// Classes of `parts` within `tolerance` (absolute). With `mirror`, the mirror image of a part
// fits too. Descriptor pre-filter: count of samples, closedness, the three principal RMS
// extents and (open parts) the chord, which a fit within t moves by at most 2t; then Kabsch.
ClassSet classifyParts(const std::vector<PartShape>& parts, double tolerance, bool mirror);

// Deviation of `b` from `a` after the best rigid fit over the traversals (and mirror images
// with `mirror`); +inf when they cannot correspond (sample counts, closedness). `mirroredOut`
// (may be null): whether the best fit is a mirror image.
double partDeviation(const PartShape& a, const PartShape& b, bool mirror,
                     bool* mirroredOut = nullptr);

// The tolerance `options` means for a web in `units` (the default: 2 mm).
double repetitionTolerance(const RepetitionOptions& options, const std::string& units);

// Classes of the members and ribs of `cad`.
Repetition classifyRepetition(const CadExport& cad, const RepetitionOptions& options);

// classes.csv: class ("M1", "R1"), kind ("member" / "rib"), count, representative, vertices,
// closed (0 / 1), length (of the representative's member), rib_area (rib classes; empty for
// member classes), worst_deviation, mirrored, items (";"-separated). Member classes name
// members in `representative` and `items` ("L1(0);L1(2);..."), rib classes name ribs in both
// ("rib L1(0);rib L1(2);..."); vertices, closed and length are of the representative's member.
std::string classesCsv(const CadExport& cad, const Repetition& rep);

// The report.md section "Repetition classes (fabrication)".
std::string repetitionMarkdown(const Repetition& rep);

}  // namespace hexweb::io::cad
