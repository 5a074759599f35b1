// Job file "hexweb-job/1" (ARCHITECTURE.md, File contracts): the parsed, validated form.
// io::readJob checks everything a user can get wrong and throws io::InputError with a message
// "FILE: json.path: what was expected, got what" on the first problem.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hexweb::io {

// Bad user input: the message names the file and the field. Exit code 2 in apps.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Valid input that the solve cannot satisfy (deformation constraints violated, a web that
// collapses to non-finite positions): the message says what failed and what to change. Exit
// code 3 in apps (io/README.md, "Exit codes").
class SolveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ReferenceSpec {
  std::filesystem::path surface;  // empty: no surface (a boundary-only job, paper Example 5)
  // "surface-boundary", a curve file path (resolved against the job file), or empty.
  std::string boundary;
  bool boundaryIsSurfaceBoundary = false;
  std::filesystem::path boundaryFile;  // when a file was given
  double meshTolerance = 0.0;          // BRepMesh deflection; 0 = 1e-3 of the bbox diagonal
  // Web evolution (paper Fig. 15): the closed curve the first rim follows and the curves that
  // lie on the web; no surface, no boundary then (reference::GuidedSweep).
  std::filesystem::path base;
  std::vector<std::filesystem::path> guides;
  bool evolution() const { return !base.empty(); }
};

struct LatticeSpec {
  // "footprint", "parallelogram", "hexagon", "triangle", "cylinder"
  std::string domain = "footprint";
  int vertices = 0;       // footprint: target vertex count (>= this many)
  double edge = 0.0;      // footprint: edge length instead of vertices
  std::vector<int> size;  // parallelogram [n1,n2]; hexagon/triangle [side]; cylinder [around, rows]
  double spacing = 0.0;   // parallelogram/hexagon/triangle: edge length of the flat start (0 = fit)
  double margin = 0.0;    // footprint: keep points this many edge lengths outside the outline too
  bool marginGiven = false;  // the job set margin (else it is chosen, see chooseDefaults)
};

struct InitSpec {
  // "project", "closest", "pca-plane", "planar-web", "file", "sweep" (an evolution's start)
  std::string method = "project";
  std::filesystem::path file;  // for "planar-web" and "file"
  bool methodGiven = false;    // the job set method (else it is chosen, see chooseDefaults)
};

struct PropertySpec {
  int family = 1;        // 1, 2, 3
  std::string property;  // geodesic, planar, horizontal, vertical, circular
  int every = 1;         // every k-th polyline
  int offset = 0;        // starting at this index
  double weight = 1.0;   // normalized weight w (> 0)
  // planar: "plane" (f_planar, an auxiliary plane per polyline) or "local" (f̃_planar, the
  // distance of the lines v0v1, v2v3 of every four consecutive vertices; paper Sec. 3.1).
  std::string form = "plane";
  // congruent (paper Sec. 3.3, remark after Example 7): the master curve C, a file (a
  // "hexweb-planar/1" curve or {"points": [...]}), or curveEachOther: C is the first selected
  // polyline's current shape.
  std::filesystem::path curveFile = {};
  bool curveEachOther = false;
};

struct FairingSpec {
  std::vector<int> families = {1, 2, 3};
  int order = 3;  // 2 or 3
  double weight = 0.01;
};

struct ProximitySpec {
  bool enabled = false;
  std::string mode = "web-to-reference";  // or "reference-to-web"
  bool modeGiven = false;
  double weight = 1.0;
  int samples = 0;  // reference-to-web: sample count (0 = 2 x #V)
};

struct BoundarySpec {
  bool enabled = false;
  // "closest": the web's boundary polyline to the curve; "tangent": the same by tangent-line
  // distance (paper Fig. 9); "on-web": the curve lies on the web surface (paper's primary f_bdry,
  // the web reaching past the curve: lattice.margin, then trim, Fig. 7).
  std::string mode = "closest";
  bool modeGiven = false;
  double weight = 1.0;
  int samples = 0;    // closest, on-web: samples of the curve (0 = 4 x boundary vertices)
  bool trim = false;  // the result is the web trimmed to the curve (web-untrimmed.* beside it)
  bool trimGiven = false;
};

// Web evolution: the guide curves on the web (the on-web boundary term applied inside).
struct GuidesSpec {
  double weight = 1.0;
  int samples = 0;  // per guide (0 = 4 per mean edge length of the start)
};

struct SolverSpec {
  int maxIterations = 200;
  double timeLimitS = 120.0;
  double functionTolerance = 1e-9;  // relative decrease of the energy
  double gradientTolerance = 1e-12;
  double stepTolerance = 1e-10;  // relative to the bbox diagonal
  double initialLambda = 1e-4;
  std::string linearSolver = "auto";  // "auto", "direct" (CHOLMOD) or "pcg" (see solve::Options)
  double pcgTolerance = 1e-3;         // relative residual of the inexact PCG step
  double pcgModelTolerance = 0.01;    // solve::Options::pcgModelTolerance; 0: off
  // "block-jacobi" or "vertex-decoupled" (solve::Options); unset (""): block-Jacobi, which on
  // the small coarsest level of a nested iteration moves on to vertex-decoupled steps after 100
  // CG iterations instead of 1000 (io/pipeline/run.cpp).
  std::string pcgPreconditioner;
  // Nested iteration: solve first on levels-1 coarser lattices (every other lattice line, edge
  // doubled each time), carrying each result to the next finer lattice. 1: the job's lattice only;
  // 0: chosen from the lattice's vertex count (levelsFor).
  int levels = 0;
  int coarseIterations = 0;  // iteration limit on each coarse level (0: max_iterations)
  // "figures" (default): also stop once the figures stop improving (see run_job.cpp
  // FigureStall); "energy": only the tolerances and limits stop the solve.
  bool stopWhenFiguresStall = true;
  // Stop as soon as every listed relative quality figure (quality.json names) is at or below
  // its value, e.g. {"planarity": 0.009}. Empty: run to convergence.
  std::vector<std::pair<std::string, double>> targets;
};

struct ProfileSpec {
  double depth = 0.05;
  double thickness = 0.01;
};

struct ExportSpec {
  bool present = false;  // the job has an "export" block
  std::string block;     // that block as JSON text (io::cad::parseExportOptions reads it)
  bool step = false;
  bool iges = false;
  std::optional<ProfileSpec> profiles;
};

struct JobSpec {
  std::filesystem::path file;  // the job file itself (absolute)
  std::string name;            // default: the job file's stem
  std::string description;     // free text, not interpreted
  std::string units = "m";
  ReferenceSpec reference;
  LatticeSpec lattice;
  InitSpec init;
  std::vector<PropertySpec> properties;
  std::vector<FairingSpec> fairing;
  ProximitySpec proximity;
  BoundarySpec boundary;
  GuidesSpec guides;
  SolverSpec solver;
  ExportSpec exportSpec;
  // The defaults chosen for keys the job left out, each "key: value (why)", in the order chosen
  // (reports and progress print them, so a user sees what the program decided).
  std::vector<std::string> chosenDefaults;
};

// Nested iteration levels for a lattice of `vertices` vertices when the job does not set
// solver.levels: coarsen while the coarser lattice keeps at least kMinCoarseVertices.
constexpr int kMinCoarseVertices = 400;
// An evolution (reference.base) has no surface holding it: its shape is all in the coarse
// levels, which still shape it down to ~100 vertices (models/README.md, Fig. 15).
constexpr int kMinCoarseVerticesEvolution = 100;
int levelsFor(int vertices, int minCoarseVertices = kMinCoarseVertices);

// Reads and validates a job file; relative paths are resolved against its folder and must exist.
JobSpec readJob(const std::filesystem::path& file);
// Same, from text already read (for sweeps and tests); `file` is used for messages and paths.
JobSpec parseJob(const std::string& text, const std::filesystem::path& file);

}  // namespace hexweb::io
