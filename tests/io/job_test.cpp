#include "io/job.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>

#include "tests/io/temp_dir.h"

namespace hexweb::io {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::json;
namespace fs = std::filesystem;

// The job of docs/ARCHITECTURE.md "File contracts".
const char* kFullJob = R"({
  "format": "hexweb-job/1", "name": "fig06-planar", "units": "m",
  "reference": { "surface": "surfaces/dome.step", "boundary": "surface-boundary" },
  "lattice":   { "domain": "footprint", "vertices": 5000 },
  "init":      { "method": "project" },
  "properties": [ { "family": 1, "property": "planar" },
                  { "family": 3, "property": "circular", "every": 4, "offset": 0, "weight": 2.3 } ],
  "fairing":   [ { "family": [1, 2, 3], "order": 3, "weight": 0.01 } ],
  "proximity": { "mode": "web-to-reference", "weight": 1 },
  "boundary":  { "mode": "closest", "weight": 1 },
  "solver":    { "max_iterations": 200, "time_limit_s": 120 },
  "export":    { "step": true, "iges": true, "profiles": { "depth": 0.05, "thickness": 0.01 } } })";

class JobTest : public ::testing::Test {
 protected:
  JobTest() {
    dir.write("surfaces/dome.step", "ISO-10303-21;\n");
    dir.write("curves/edge.json", R"({"points": [[0,0,0],[1,0,0],[0,1,0]], "closed": true})");
    dir.write("webs/start.json", "{}");
    dir.write("planar/web.json", "{}");
    fs::create_directories(dir / "surfaces/folder.step");
  }
  JobSpec parse(const Json& j) const { return parseJob(j.dump(2), dir / "job.json"); }
  // The message of the InputError parse(j) throws ("" when it does not throw).
  std::string errorOf(const std::string& text) const {
    try {
      parseJob(text, dir / "job.json");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  testing::TempDir dir;
};

TEST_F(JobTest, FullJobOfTheArchitectureParses) {
  const JobSpec job = parse(Json::parse(kFullJob));
  EXPECT_EQ(job.name, "fig06-planar");
  EXPECT_EQ(job.units, "m");
  EXPECT_TRUE(job.file.is_absolute());
  EXPECT_EQ(job.reference.surface, (dir / "surfaces/dome.step").lexically_normal());
  EXPECT_TRUE(job.reference.boundaryIsSurfaceBoundary);
  EXPECT_EQ(job.reference.boundary, "surface-boundary");
  EXPECT_TRUE(job.reference.boundaryFile.empty());
  EXPECT_EQ(job.lattice.domain, "footprint");
  EXPECT_EQ(job.lattice.vertices, 5000);
  EXPECT_EQ(job.init.method, "project");
  ASSERT_EQ(job.properties.size(), 2u);
  EXPECT_EQ(job.properties[0].family, 1);
  EXPECT_EQ(job.properties[0].property, "planar");
  EXPECT_EQ(job.properties[0].every, 1);
  EXPECT_EQ(job.properties[0].offset, 0);
  EXPECT_EQ(job.properties[0].weight, 1.0);
  EXPECT_EQ(job.properties[1].family, 3);
  EXPECT_EQ(job.properties[1].property, "circular");
  EXPECT_EQ(job.properties[1].every, 4);
  EXPECT_EQ(job.properties[1].weight, 2.3);
  ASSERT_EQ(job.fairing.size(), 1u);
  EXPECT_EQ(job.fairing[0].families, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(job.fairing[0].order, 3);
  EXPECT_EQ(job.fairing[0].weight, 0.01);
  EXPECT_TRUE(job.proximity.enabled);
  EXPECT_EQ(job.proximity.mode, "web-to-reference");
  EXPECT_TRUE(job.boundary.enabled);
  EXPECT_EQ(job.boundary.mode, "closest");
  EXPECT_EQ(job.solver.maxIterations, 200);
  EXPECT_EQ(job.solver.timeLimitS, 120.0);
  EXPECT_TRUE(job.exportSpec.step);
  EXPECT_TRUE(job.exportSpec.iges);
  ASSERT_TRUE(job.exportSpec.profiles.has_value());
  EXPECT_EQ(job.exportSpec.profiles->depth, 0.05);
  EXPECT_EQ(job.exportSpec.profiles->thickness, 0.01);
}

TEST_F(JobTest, MinimalJobGetsTheDocumentedDefaults) {
  const JobSpec job = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step"}, "lattice": {"edge": 0.25}})"));
  const SolverSpec solverDefaults;
  EXPECT_EQ(job.name, "job");  // the file's stem
  EXPECT_EQ(job.units, "m");
  EXPECT_TRUE(job.reference.boundary.empty());
  EXPECT_FALSE(job.reference.boundaryIsSurfaceBoundary);
  EXPECT_EQ(job.reference.meshTolerance, 0.0);
  EXPECT_EQ(job.lattice.domain, "footprint");
  EXPECT_EQ(job.lattice.edge, 0.25);
  EXPECT_EQ(job.lattice.vertices, 0);
  EXPECT_EQ(job.init.method, "project");
  EXPECT_TRUE(job.properties.empty());
  ASSERT_EQ(job.fairing.size(), 1u);
  EXPECT_EQ(job.fairing[0].families, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(job.fairing[0].order, 3);
  EXPECT_EQ(job.fairing[0].weight, 0.01);
  EXPECT_FALSE(job.proximity.enabled);
  EXPECT_FALSE(job.boundary.enabled);
  EXPECT_EQ(job.solver.maxIterations, solverDefaults.maxIterations);
  EXPECT_EQ(job.solver.timeLimitS, solverDefaults.timeLimitS);
  EXPECT_EQ(job.solver.functionTolerance, solverDefaults.functionTolerance);
  // io/README.md: block-Jacobi PCG (unset: on the small coarsest level of a nested iteration
  // it moves on to vertex-decoupled after 100 CG iterations) with truncated steps (η 0.01) and
  // the exact finish.
  EXPECT_EQ(job.solver.pcgPreconditioner, "");
  EXPECT_EQ(job.solver.pcgModelTolerance, 0.01);
  EXPECT_FALSE(job.exportSpec.step);
  EXPECT_FALSE(job.exportSpec.iges);
  EXPECT_FALSE(job.exportSpec.profiles.has_value());
}

TEST_F(JobTest, EmptyBlocksEnableTermsWithDefaults) {
  const JobSpec job = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step", "boundary": "curves/edge.json"},
      "lattice": {"vertices": 100}, "fairing": [], "proximity": {}, "boundary": {},
      "export": {"profiles": {}}})"));
  EXPECT_TRUE(job.fairing.empty());
  EXPECT_TRUE(job.proximity.enabled);
  EXPECT_EQ(job.proximity.mode, "web-to-reference");
  EXPECT_EQ(job.proximity.weight, 1.0);
  EXPECT_TRUE(job.boundary.enabled);
  // A footprint lattice and a boundary curve: the curve on the web, the web reaching past it by
  // the default margin, trimmed to it (io/README.md, Defaults).
  EXPECT_EQ(job.boundary.mode, "on-web");
  EXPECT_EQ(job.lattice.margin, 3.0);
  EXPECT_TRUE(job.boundary.trim);
  EXPECT_EQ(job.reference.boundaryFile, (dir / "curves/edge.json").lexically_normal());
  ASSERT_TRUE(job.exportSpec.profiles.has_value());
  EXPECT_EQ(job.exportSpec.profiles->depth, 0.05);
  EXPECT_EQ(job.exportSpec.profiles->thickness, 0.01);
}

TEST_F(JobTest, BoundaryOnlyJobDefaultsToPcaPlane) {  // paper Example 5
  const JobSpec job = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"boundary": "curves/edge.json"},
      "lattice": {"domain": "hexagon", "size": [8], "spacing": 0.1},
      "boundary": {"mode": "tangent", "weight": 3},
      "properties": [{"family": 1, "property": "horizontal", "every": 2},
                     {"family": 1, "property": "vertical", "every": 2, "offset": 1}]})"));
  EXPECT_TRUE(job.reference.surface.empty());
  EXPECT_EQ(job.init.method, "pca-plane");
  EXPECT_EQ(job.lattice.domain, "hexagon");
  EXPECT_EQ(job.lattice.size, (std::vector<int>{8}));
  EXPECT_EQ(job.lattice.spacing, 0.1);
  EXPECT_EQ(job.boundary.mode, "tangent");
  EXPECT_EQ(job.boundary.weight, 3.0);
  EXPECT_EQ(job.properties.size(), 2u);  // horizontal/vertical on disjoint polylines is fine
}

TEST_F(JobTest, InitFromFileNeedsNoLattice) {
  const JobSpec job = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step"},
      "init": {"method": "file", "file": "webs/start.json"},
      "proximity": {"mode": "reference-to-web", "samples": 4000},
      "fairing": [{"family": 2, "order": 2}, {"family": [1, 2], "order": 3, "weight": 0.5}],
      "solver": {"max_iterations": 5, "time_limit_s": 0.5, "function_tolerance": 1e-6,
                 "gradient_tolerance": 1e-8, "step_tolerance": 1e-7, "initial_lambda": 0.1}})"));
  EXPECT_EQ(job.init.method, "file");
  EXPECT_EQ(job.init.file, (dir / "webs/start.json").lexically_normal());
  EXPECT_EQ(job.proximity.samples, 4000);
  ASSERT_EQ(job.fairing.size(), 2u);
  EXPECT_EQ(job.fairing[0].families, (std::vector<int>{2}));
  EXPECT_EQ(job.fairing[0].order, 2);
  EXPECT_EQ(job.fairing[1].weight, 0.5);
  EXPECT_EQ(job.solver.maxIterations, 5);
  EXPECT_EQ(job.solver.initialLambda, 0.1);
  EXPECT_EQ(job.solver.stepTolerance, 1e-7);
}

TEST_F(JobTest, CylinderAndParallelogramSizes) {
  const JobSpec cyl = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step"},
      "lattice": {"domain": "cylinder", "size": [24, 10]}})"));
  EXPECT_EQ(cyl.lattice.size, (std::vector<int>{24, 10}));
  const JobSpec par = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step"},
      "lattice": {"domain": "parallelogram", "size": [30, 20], "spacing": 0.5}})"));
  EXPECT_EQ(par.lattice.size, (std::vector<int>{30, 20}));
  EXPECT_EQ(par.lattice.spacing, 0.5);
}

// A web evolution (paper Fig. 15): a base curve and guides, no surface. The domain is a cylinder,
// the start the sweep, the base curve's boundary term on (tangent), rows left to the run.
TEST_F(JobTest, EvolutionGetsItsDefaults) {
  dir.write("curves/guide.json", R"({"points": [[1,0,0],[1,0,2]]})");
  const JobSpec job = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"base": "curves/edge.json", "guides": ["curves/guide.json"]},
      "lattice": {"size": [24]}, "guides": {"weight": 2, "samples": 50},
      "properties": [{"family": 1, "property": "horizontal"}]})"));
  EXPECT_TRUE(job.reference.evolution());
  EXPECT_EQ(job.reference.base, (dir / "curves/edge.json").lexically_normal());
  ASSERT_EQ(job.reference.guides.size(), 1u);
  EXPECT_EQ(job.reference.guides[0], (dir / "curves/guide.json").lexically_normal());
  EXPECT_EQ(job.lattice.domain, "cylinder");
  EXPECT_EQ(job.lattice.size, (std::vector<int>{24, 0}));
  EXPECT_EQ(job.init.method, "sweep");
  EXPECT_TRUE(job.boundary.enabled);
  EXPECT_EQ(job.boundary.mode, "tangent");
  EXPECT_EQ(job.guides.weight, 2.0);
  EXPECT_EQ(job.guides.samples, 50);
  // Rows given: kept.
  const JobSpec rows = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"base": "curves/edge.json", "guides": ["curves/guide.json"]},
      "lattice": {"domain": "cylinder", "size": [24, 9]}, "init": {"method": "sweep"}})"));
  EXPECT_EQ(rows.lattice.size, (std::vector<int>{24, 9}));
  // [around] alone is only for an evolution.
  EXPECT_THAT(errorOf(R"({"format": "hexweb-job/1", "reference": {"surface": "surfaces/dome.step"},
      "lattice": {"domain": "cylinder", "size": [24]}})"),
              HasSubstr("lattice.size: expected [around, rows]"));
  EXPECT_THAT(errorOf(R"({"format": "hexweb-job/1", "reference": {"surface": "surfaces/dome.step"},
      "lattice": {"vertices": 100}, "init": {"method": "sweep"}})"),
              HasSubstr("init.method: expected a method other than \"sweep\""));
  EXPECT_THAT(errorOf(R"({"format": "hexweb-job/1", "reference": {"base": "curves/edge.json",
      "guides": ["curves/guide.json"]}, "lattice": {"size": [24]}, "boundary": {"trim": true}})"),
              HasSubstr("boundary.trim: expected no trim with reference.base"));
  EXPECT_THAT(errorOf(R"({"format": "hexweb-job/1", "reference": {"base": "curves/edge.json",
      "guides": ["curves/guide.json"], "boundary": "curves/edge.json"}, "lattice": {"size": [24]}})"),
              HasSubstr("reference.boundary: expected no boundary with reference.base"));
  EXPECT_THAT(errorOf(R"({"format": "hexweb-job/1", "reference": {"surface": "surfaces/dome.step",
      "guides": ["curves/guide.json"]}, "lattice": {"vertices": 100}})"),
              HasSubstr("reference.guides: expected no guides without reference.base"));
}

TEST_F(JobTest, ReadJobUsesThePathAsGiven) {
  const fs::path jobFile = dir.write("job.json", R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step"},
      "lattice": {"vertices": 3},
      "properties": []})");
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.path());
  std::string message;
  try {
    readJob("job.json");
  } catch (const InputError& e) {
    message = e.what();
  }
  fs::current_path(cwd);
  EXPECT_EQ(message, "job.json: lattice.vertices: expected an integer in [7, 10000000], got 3");

  // Relative paths resolve against the job's folder, not the working directory.
  dir.write("job2.json", R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step"}, "lattice": {"vertices": 30}})");
  const JobSpec job = readJob(dir / "job2.json");
  EXPECT_EQ(job.reference.surface, (dir / "surfaces/dome.step").lexically_normal());
  EXPECT_EQ(job.name, "job2");
}

TEST_F(JobTest, UnreadableJobFile) {
  try {
    readJob(dir / "missing.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing.json: expected a readable job file, got no such"));
  }
  try {
    readJob(dir / "surfaces");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("surfaces: expected a readable job file, got a directory"));
  }
}

TEST_F(JobTest, MalformedJsonNamesLineAndColumn) {
  const std::string msg = errorOf("{\n  \"format\": \"hexweb-job/1\",\n  \"name\": x\n}");
  EXPECT_THAT(msg, HasSubstr("job.json: expected valid JSON, got "));
  EXPECT_THAT(msg, HasSubstr("line 3, column"));
  EXPECT_THAT(errorOf("{\"format\": \"hexweb-job/1\", "),
              HasSubstr("job.json: expected valid JSON, got parse error at line 1"));
  EXPECT_THAT(errorOf("{\"format\": \"hexweb-job/1\"} trailing"),
              HasSubstr("job.json: expected valid JSON"));
  EXPECT_THAT(errorOf("[1, 2]"),
              HasSubstr("job.json: expected a JSON object with \"format\": \"hexweb-job/1\", "
                        "got [1,2]"));
}

TEST_F(JobTest, DuplicateKeyIsAnError) {
  EXPECT_THAT(errorOf(R"({"format": "hexweb-job/1", "reference": {"surface": "surfaces/dome.step"},
      "lattice": {"vertices": 100, "domain": "footprint", "vertices": 200}})"),
              HasSubstr("job.json: lattice.vertices: expected each key once per object, got "
                        "\"vertices\" again"));
  EXPECT_THAT(errorOf(R"({"format": "hexweb-job/1", "properties": [{"family": 1},
      {"family": 2, "property": "planar", "family": 3}]})"),
              HasSubstr("job.json: properties[1].family: expected each key once"));
}

TEST_F(JobTest, NewKeysOfNestedIterationOnWebBoundaryAndTrimParse) {
  const JobSpec job = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step", "boundary": "curves/edge.json"},
      "lattice": {"domain": "footprint", "edge": 0.5, "margin": 2.5},
      "boundary": {"mode": "on-web", "samples": 300, "trim": true},
      "solver": {"levels": 3, "coarse_iterations": 40}})"));
  EXPECT_EQ(job.lattice.margin, 2.5);
  EXPECT_EQ(job.boundary.mode, "on-web");
  EXPECT_EQ(job.boundary.samples, 300);
  EXPECT_TRUE(job.boundary.trim);
  EXPECT_EQ(job.solver.levels, 3);
  EXPECT_EQ(job.solver.coarseIterations, 40);
  // The bounds themselves are fine.
  const JobSpec edges = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step"},
      "lattice": {"vertices": 100, "margin": 1000}, "solver": {"levels": 8}})"));
  EXPECT_EQ(edges.lattice.margin, 1000.0);
  EXPECT_EQ(edges.solver.levels, 8);
  EXPECT_EQ(parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step"},
      "lattice": {"vertices": 100, "margin": 0}, "solver": {"levels": 1}})"))
                .lattice.margin,
            0.0);
}

TEST_F(JobTest, OnWebBoundaryWithReferenceToWebTakesAGivenZeroMargin) {
  const JobSpec job = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step", "boundary": "surface-boundary"},
      "lattice": {"vertices": 500, "margin": 0},
      "proximity": {"mode": "reference-to-web"},
      "boundary": {"mode": "on-web"}})"));
  EXPECT_EQ(job.proximity.mode, "reference-to-web");
  EXPECT_EQ(job.boundary.mode, "on-web");
  EXPECT_EQ(job.lattice.margin, 0.0);
  EXPECT_FALSE(job.boundary.trim);  // nothing reaches past the curve: nothing to cut
  EXPECT_TRUE(job.chosenDefaults.empty());
}

// What a job leaves out is chosen from what it references (io/README.md, Defaults); each choice
// is recorded with its reason, and a key the job gives is never overridden.
TEST_F(JobTest, DefaultsFollowWhatTheJobReferences) {
  const auto chosen = [](const JobSpec& j, const std::string& key) {
    return std::any_of(j.chosenDefaults.begin(), j.chosenDefaults.end(),
                       [&](const std::string& d) { return d.rfind(key + ": ", 0) == 0; });
  };
  // A surface with its own border as the boundary: the web reaches past the border, so the
  // reference is to lie on the web.
  const JobSpec roof = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step", "boundary": "surface-boundary"},
      "lattice": {"vertices": 500}, "proximity": {}, "boundary": {},
      "properties": [{"family": 1, "property": "planar"}, {"family": 2, "property": "planar"}]})"));
  EXPECT_EQ(roof.boundary.mode, "on-web");
  EXPECT_EQ(roof.lattice.margin, 3.0);
  EXPECT_TRUE(roof.boundary.trim);
  EXPECT_EQ(roof.proximity.mode, "reference-to-web");
  EXPECT_EQ(roof.init.method, "closest");  // planar polylines: not the trivial projection
  EXPECT_EQ(roof.solver.levels, 0);        // chosen from the lattice's vertex count
  for (const char* key :
       {"boundary.mode", "lattice.margin", "boundary.trim", "proximity.mode", "init.method"})
    EXPECT_TRUE(chosen(roof, key)) << key;

  // A boundary curve inside the surface: the web's vertices on the surface.
  const JobSpec shell = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step", "boundary": "curves/edge.json"},
      "lattice": {"vertices": 500}, "proximity": {}, "boundary": {},
      "properties": [{"family": 1, "property": "geodesic"}]})"));
  EXPECT_EQ(shell.proximity.mode, "web-to-reference");
  EXPECT_EQ(shell.init.method, "project");  // no planar polyline: the projection covers best
  EXPECT_FALSE(chosen(shell, "init.method"));

  // A cylinder: its rims are the boundary polylines, held by tangent lines (Fig. 9).
  const JobSpec tower = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step", "boundary": "surface-boundary"},
      "lattice": {"domain": "cylinder", "size": [12, 6]}, "boundary": {}})"));
  EXPECT_EQ(tower.boundary.mode, "tangent");
  EXPECT_EQ(tower.lattice.margin, 0.0);
  EXPECT_FALSE(tower.boundary.trim);
  EXPECT_EQ(tower.init.method, "project");

  // A fixed domain ends where it ends: its boundary polyline follows the curve.
  const JobSpec hex = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"boundary": "curves/edge.json"},
      "lattice": {"domain": "hexagon", "size": [6]}, "boundary": {}})"));
  EXPECT_EQ(hex.boundary.mode, "closest");
  EXPECT_FALSE(hex.boundary.trim);

  // Given keys stay as given.
  const JobSpec given = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step", "boundary": "surface-boundary"},
      "lattice": {"vertices": 500, "margin": 1.5}, "init": {"method": "project"},
      "proximity": {"mode": "web-to-reference"}, "boundary": {"mode": "on-web", "trim": false},
      "properties": [{"family": 1, "property": "planar"}], "solver": {"levels": 2}})"));
  EXPECT_EQ(given.lattice.margin, 1.5);
  EXPECT_EQ(given.init.method, "project");  // a trivial start, asked for
  EXPECT_EQ(given.proximity.mode, "web-to-reference");
  EXPECT_FALSE(given.boundary.trim);
  EXPECT_EQ(given.solver.levels, 2);
  EXPECT_TRUE(given.chosenDefaults.empty());
}

// Nested iteration levels from the vertex count: every coarser lattice has about a quarter of
// the vertices, and a level is added while it keeps at least kMinCoarseVertices.
TEST(JobDefaults, LevelsFollowTheVertexCount) {
  EXPECT_EQ(levelsFor(100), 1);
  EXPECT_EQ(levelsFor(4 * kMinCoarseVertices - 1), 1);
  EXPECT_EQ(levelsFor(4 * kMinCoarseVertices), 2);
  EXPECT_EQ(levelsFor(16 * kMinCoarseVertices), 3);
  EXPECT_EQ(levelsFor(64 * kMinCoarseVertices), 4);
  EXPECT_EQ(levelsFor(1 << 30), 8);  // solver.levels' upper bound
}

// Combinations that can hold on one polyline at once stay allowed: horizontal is planar, a
// geodesic can be circular (paper), and one property on intersecting selections only repeats.
TEST_F(JobTest, CompatiblePropertiesOnTheSamePolylinesParse) {
  const JobSpec job = parse(Json::parse(R"({"format": "hexweb-job/1",
      "reference": {"surface": "surfaces/dome.step"}, "lattice": {"vertices": 500},
      "properties": [{"family": 1, "property": "planar"},
                     {"family": 1, "property": "horizontal", "every": 2},
                     {"family": 2, "property": "geodesic"},
                     {"family": 2, "property": "circular", "every": 3},
                     {"family": 3, "property": "planar", "every": 2},
                     {"family": 3, "property": "planar", "every": 3},
                     {"family": 3, "property": "vertical", "every": 4, "offset": 1},
                     {"family": 1, "property": "vertical", "every": 2, "offset": 1},
                     {"family": 2, "property": "horizontal", "every": 6, "offset": 1}]})"));
  EXPECT_EQ(job.properties.size(), 9u);
}

// JSON has no infinity, but its text can hold a number beyond a double (1e999, -1e999): the
// reader refuses it as invalid JSON naming the number, instead of reading an infinite weight.
TEST_F(JobTest, NumberTooLargeForADoubleIsAnInputError) {
  for (const std::string number : {"1e999", "-1e999"}) {
    std::string text = kFullJob;
    const std::string from = R"("boundary":  { "mode": "closest", "weight": 1 })";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(),
                 R"("boundary":  { "mode": "closest", "weight": )" + number + " }");
    EXPECT_THAT(errorOf(text), HasSubstr("job.json: expected valid JSON, got number overflow "
                                         "parsing '" +
                                         number + "'"));
  }
}

// One bad job: a change to the full job and the message it must give (after "job.json: ").
struct BadJob {
  const char* label;
  std::function<void(Json&)> change;
  const char* message;
};

void PrintTo(const BadJob& b, std::ostream* os) { *os << b.label; }

class BadJobTest : public JobTest, public ::testing::WithParamInterface<BadJob> {};

TEST_P(BadJobTest, MessageNamesFilePathAndExpectation) {
  Json j = Json::parse(kFullJob);
  GetParam().change(j);
  const std::string msg = errorOf(j.dump(2));
  ASSERT_FALSE(msg.empty()) << "accepted: " << j.dump();
  EXPECT_THAT(msg, HasSubstr(std::string("job.json: ") + GetParam().message));
}

using J = Json;
const BadJob kBadJobs[] = {
    {"wrong_format", [](J& j) { j["format"] = "hexweb-web/1"; },
     "format: expected \"hexweb-job/1\", got \"hexweb-web/1\""},
    {"missing_format", [](J& j) { j.erase("format"); },
     "format: expected \"hexweb-job/1\", got nothing (the key is missing)"},
    {"unknown_top_key", [](J& j) { j["propertys"] = J::array(); },
     "propertys: expected one of the keys format, name"},
    {"unknown_key_suggests", [](J& j) { j["propertys"] = J::array(); },
     "propertys: expected one of the keys format, name, description, units, reference, lattice, "
     "init, properties, fairing, proximity, boundary, guides, solver or export, got unknown key "
     "\"propertys\" (did you mean \"properties\"?)"},
    {"unknown_lattice_key", [](J& j) { j["lattice"]["vertex"] = 3; },
     "lattice.vertex: expected one of the keys domain, vertices, edge, size, spacing or margin, "
     "got "
     "unknown "
     "key \"vertex\""},
    {"unknown_property_key", [](J& j) { j["properties"][1]["familly"] = 3; },
     "properties[1].familly: expected one of the keys family, property"},
    {"unknown_export_key", [](J& j) { j["export"]["colour"] = true; }, "export.colour: "},
    {"family_out_of_range", [](J& j) { j["properties"][1]["family"] = 4; },
     "properties[1].family: expected 1, 2 or 3, got 4"},
    {"family_zero", [](J& j) { j["properties"][0]["family"] = 0; },
     "properties[0].family: expected 1, 2 or 3, got 0"},
    {"family_string", [](J& j) { j["properties"][0]["family"] = "1"; },
     "properties[0].family: expected 1, 2 or 3, got \"1\""},
    {"family_fraction", [](J& j) { j["properties"][0]["family"] = 1.5; },
     "properties[0].family: expected 1, 2 or 3, got 1.5"},
    {"family_missing", [](J& j) { j["properties"][0].erase("family"); },
     "properties[0].family: expected 1, 2 or 3, got nothing (the key is missing)"},
    {"property_name", [](J& j) { j["properties"][0]["property"] = "plannar"; },
     "properties[0].property: expected one of \"geodesic\", \"planar\", \"horizontal\", "
     "\"vertical\", \"circular\" or \"congruent\", got \"plannar\" (did you mean \"planar\"?)"},
    {"every_zero", [](J& j) { j["properties"][1]["every"] = 0; },
     "properties[1].every: expected an integer >= 1, got 0"},
    {"offset_too_large", [](J& j) { j["properties"][1]["offset"] = 4; },
     "properties[1].offset: expected an integer >= 0 and < every (4), got 4"},
    {"offset_negative", [](J& j) { j["properties"][1]["offset"] = -1; },
     "properties[1].offset: expected an integer >= 0 and < every (4), got -1"},
    {"every_negative", [](J& j) { j["properties"][1]["every"] = -4; },
     "properties[1].every: expected an integer >= 1, got -4"},
    {"every_fraction", [](J& j) { j["properties"][1]["every"] = 2.5; },
     "properties[1].every: expected an integer >= 1, got 2.5"},
    {"offset_above_every", [](J& j) { j["properties"][1]["offset"] = 7; },
     "properties[1].offset: expected an integer >= 0 and < every (4), got 7"},
    {"offset_without_every", [](J& j) { j["properties"][0]["offset"] = 1; },
     "properties[0].offset: expected an integer >= 0 and < every (1, the default), got 1"},
    {"weight_negative", [](J& j) { j["properties"][1]["weight"] = -2; },
     "properties[1].weight: expected a finite number > 0, got -2"},
    {"weight_zero", [](J& j) { j["proximity"]["weight"] = 0; },
     "proximity.weight: expected a finite number > 0, got 0"},
    // JSON has no infinity (nlohmann writes an infinite double as null): a null weight here,
    // a number that overflows a double in JobTest.NumberTooLargeForADoubleIsAnInputError.
    {"weight_null", [](J& j) { j["boundary"]["weight"] = nullptr; },
     "boundary.weight: expected a finite number > 0, got null"},
    {"weight_bool", [](J& j) { j["fairing"][0]["weight"] = true; },
     "fairing[0].weight: expected a finite number > 0, got true"},
    {"properties_not_array", [](J& j) { j["properties"] = J::object(); },
     "properties: expected an array, got an empty object"},
    {"property_not_object", [](J& j) { j["properties"][1] = 3; },
     "properties[1]: expected an object, got 3"},
    {"horizontal_vertical_overlap",
     [](J& j) {
       j["properties"] = J::parse(R"([{"family": 2, "property": "vertical", "every": 2},
                                      {"family": 2, "property": "horizontal", "every": 3,
                                       "offset": 1}])");
     },
     "properties[1].property: expected a property compatible with properties[0] (vertical on "
     "family 2, every 2, offset 0), got \"horizontal\" on overlapping polylines (every 3, offset "
     "1; both select the polylines with index 4 mod 6)"},
    {"vertical_on_horizontal_polylines",
     [](J& j) {
       j["properties"] = J::parse(R"([{"family": 1, "property": "planar"},
                                      {"family": 3, "property": "horizontal", "every": 4},
                                      {"family": 2, "property": "vertical"},
                                      {"family": 3, "property": "vertical", "every": 2}])");
     },
     "properties[3].property: expected a property compatible with properties[1] (horizontal on "
     "family 3, every 4, offset 0), got \"vertical\" on overlapping polylines (every 2, offset 0; "
     "both select the polylines with index 0 mod 4)"},
    {"vertical_on_all_horizontal_polylines",
     [](J& j) {
       j["properties"] = J::parse(R"([{"family": 1, "property": "horizontal"},
                                      {"family": 1, "property": "vertical"}])");
     },
     "properties[1].property: expected a property compatible with properties[0] (horizontal on "
     "family 1, every 1, offset 0), got \"vertical\" on overlapping polylines (every 1, offset 0; "
     "both select every polyline)"},
    {"horizontal_vertical_offsets_meet",
     [](J& j) {
       j["properties"] = J::parse(R"([{"family": 2, "property": "horizontal", "every": 4,
                                       "offset": 3},
                                      {"family": 2, "property": "vertical", "every": 6,
                                       "offset": 1}])");
     },
     "properties[1].property: expected a property compatible with properties[0] (horizontal on "
     "family 2, every 4, offset 3), got \"vertical\" on overlapping polylines (every 6, offset 1; "
     "both select the polylines with index 7 mod 12)"},
    {"repeated_property",
     [](J& j) { j["properties"].push_back(J::parse(R"({"family": 1, "property": "planar"})")); },
     "properties[2]: expected one entry per family, property and selection, got a repeat of "
     "properties[0]"},
    {"fairing_order", [](J& j) { j["fairing"][0]["order"] = 4; },
     "fairing[0].order: expected 2 or 3, got 4"},
    {"fairing_family_repeated",
     [](J& j) {
       j["fairing"][0]["family"] = {1, 1};
     },
     "fairing[0].family[1]: expected each family once, got family 1 again"},
    {"fairing_family_range",
     [](J& j) {
       j["fairing"][0]["family"] = {1, 0};
     },
     "fairing[0].family[1]: expected 1, 2 or 3, got 0"},
    {"fairing_family_empty", [](J& j) { j["fairing"][0]["family"] = J::array(); },
     "fairing[0].family: expected 1, 2, 3 or a non-empty array of them, got []"},
    {"fairing_twice",
     [](J& j) { j["fairing"].push_back(J::parse(R"({"family": 2, "weight": 1})")); },
     "fairing[1]: expected families not already faired with order 3 by fairing[0], got family 2 "
     "again"},
    {"lattice_vertices_small", [](J& j) { j["lattice"]["vertices"] = 6; },
     "lattice.vertices: expected an integer in [7, 10000000], got 6"},
    {"lattice_vertices_huge", [](J& j) { j["lattice"]["vertices"] = 1e12; },
     "lattice.vertices: expected an integer in [7, 10000000], got 1000000000000.0"},
    {"lattice_domain", [](J& j) { j["lattice"]["domain"] = "square"; },
     "lattice.domain: expected one of \"footprint\", \"parallelogram\", \"hexagon\", "
     "\"triangle\" or \"cylinder\", got \"square\""},
    {"footprint_vertices_and_edge", [](J& j) { j["lattice"]["edge"] = 0.1; },
     "lattice.edge: expected either lattice.vertices or lattice.edge for domain \"footprint\", "
     "not both"},
    {"footprint_no_size", [](J& j) { j["lattice"].erase("vertices"); },
     "lattice.vertices: expected lattice.vertices or lattice.edge for domain \"footprint\", got "
     "nothing"},
    {"footprint_edge_negative",
     [](J& j) {
       j["lattice"].erase("vertices");
       j["lattice"]["edge"] = -1.0;
     },
     "lattice.edge: expected a finite number > 0, got -1.0"},
    {"parallelogram_size_shape",
     [](J& j) { j["lattice"] = J::parse(R"({"domain": "parallelogram", "size": [10]})"); },
     "lattice.size: expected [n1, n2] with n1, n2 >= 2 for domain \"parallelogram\", got [10]"},
    {"hexagon_size_missing", [](J& j) { j["lattice"] = J::parse(R"({"domain": "hexagon"})"); },
     "lattice.size: expected [side] with side >= 2 for domain \"hexagon\", got nothing"},
    {"hexagon_size_scalar",
     [](J& j) { j["lattice"] = J::parse(R"({"domain": "hexagon", "size": 5})"); },
     "lattice.size: expected [side] with side >= 2 for domain \"hexagon\", got 5"},
    {"cylinder_around_small",
     [](J& j) { j["lattice"] = J::parse(R"({"domain": "cylinder", "size": [2, 5]})"); },
     "lattice.size[0]: expected [around, rows] with around >= 3, rows >= 2 for domain "
     "\"cylinder\", got 2"},
    {"triangle_with_vertices",
     [](J& j) { j["lattice"] = J::parse(R"({"domain": "triangle", "size": [5], "vertices": 9})"); },
     "lattice.vertices: expected no vertices for domain \"triangle\" (use size)"},
    {"margin_negative", [](J& j) { j["lattice"]["margin"] = -0.5; },
     "lattice.margin: expected a number of edge lengths in [0, 1000], got -0.5"},
    {"margin_too_large", [](J& j) { j["lattice"]["margin"] = 1001; },
     "lattice.margin: expected a number of edge lengths in [0, 1000], got 1001"},
    {"margin_string", [](J& j) { j["lattice"]["margin"] = "2"; },
     "lattice.margin: expected a number of edge lengths in [0, 1000], got \"2\""},
    {"margin_bool", [](J& j) { j["lattice"]["margin"] = true; },
     "lattice.margin: expected a number of edge lengths in [0, 1000], got true"},
    {"margin_on_parallelogram",
     [](J& j) {
       j["lattice"] = J::parse(R"({"domain": "parallelogram", "size": [10, 8], "margin": 2})");
     },
     "lattice.margin: expected no margin for domain \"parallelogram\" (it is for "
     "\"footprint\"), got 2"},
    {"margin_on_cylinder",
     [](J& j) {
       j["lattice"] = J::parse(R"({"domain": "cylinder", "size": [12, 4], "margin": 0})");
     },
     "lattice.margin: expected no margin for domain \"cylinder\" (it is for \"footprint\"), got 0"},
    {"footprint_with_size",
     [](J& j) {
       j["lattice"]["size"] = {3, 4};
     },
     "lattice.size: expected no size for domain \"footprint\""},
    {"too_many_vertices",
     [](J& j) { j["lattice"] = J::parse(R"({"domain": "parallelogram", "size": [5000, 5000]})"); },
     "lattice.size: expected at most 10000000 vertices, got [5000,5000] (25000000 vertices)"},
    {"proximity_mode", [](J& j) { j["proximity"]["mode"] = "both"; },
     "proximity.mode: expected one of \"web-to-reference\" or \"reference-to-web\", got \"both\""},
    {"proximity_samples_wrong_mode", [](J& j) { j["proximity"]["samples"] = 100; },
     "proximity.samples: expected no samples for mode \"web-to-reference\""},
    {"boundary_samples_tangent",
     [](J& j) {
       j["boundary"]["mode"] = "tangent";
       j["boundary"]["samples"] = 200;
     },
     "boundary.samples: expected no samples for mode \"tangent\" (they are for \"closest\" and "
     "\"on-web\"), got 200"},
    {"boundary_samples_zero",
     [](J& j) {
       j["boundary"]["mode"] = "on-web";
       j["boundary"]["samples"] = 0;
     },
     "boundary.samples: expected an integer in [1, 10000000], got 0"},
    {"boundary_samples_string", [](J& j) { j["boundary"]["samples"] = "400"; },
     "boundary.samples: expected an integer in [1, 10000000], got \"400\""},
    {"boundary_trim_string", [](J& j) { j["boundary"]["trim"] = "yes"; },
     "boundary.trim: expected true or false, got \"yes\""},
    {"boundary_trim_number", [](J& j) { j["boundary"]["trim"] = 1; },
     "boundary.trim: expected true or false, got 1"},
    {"unknown_boundary_key", [](J& j) { j["boundary"]["trimmed"] = true; },
     "boundary.trimmed: expected one of the keys mode, weight, samples or trim, got unknown key "
     "\"trimmed\""},
    {"boundary_mode", [](J& j) { j["boundary"]["mode"] = "nearest"; },
     "boundary.mode: expected one of \"closest\", \"tangent\" or \"on-web\", got \"nearest\""},
    {"init_method", [](J& j) { j["init"]["method"] = "random"; },
     "init.method: expected one of \"project\", \"closest\", \"pca-plane\", \"planar-web\", "
     "\"file\" or \"sweep\", got \"random\""},
    {"init_file_missing", [](J& j) { j["init"]["method"] = "file"; },
     "init.file: expected a web.json file for init.method \"file\", got nothing"},
    {"init_file_not_found",
     [](J& j) {
       j["init"] = J::parse(R"({"method": "planar-web", "file": "planar/none.json"})");
       j.erase("lattice");
     },
     "init.file: expected an existing file, got \"planar/none.json\""},
    {"init_file_with_lattice",
     [](J& j) { j["init"] = J::parse(R"({"method": "file", "file": "webs/start.json"})"); },
     "lattice: expected no lattice block with init.method \"file\""},
    {"init_project_file", [](J& j) { j["init"]["file"] = "webs/start.json"; },
     "init.file: expected no file for init.method \"project\""},
    {"init_project_without_surface",
     [](J& j) {
       j["reference"] = J::parse(R"({"boundary": "curves/edge.json"})");
       j.erase("proximity");
     },
     "init.method: expected a method other than \"project\" (it needs reference.surface), got "
     "\"project\" and no surface"},
    {"init_pca_without_boundary",
     [](J& j) {
       j["reference"].erase("boundary");
       j.erase("boundary");
       j["init"]["method"] = "pca-plane";
     },
     "init.method: expected a method other than \"pca-plane\" (it needs reference.boundary)"},
    {"cylinder_pca_plane",
     [](J& j) {
       j["lattice"] = J::parse(R"({"domain": "cylinder", "size": [12, 4]})");
       j["init"]["method"] = "pca-plane";
     },
     "init.method: expected \"project\" for domain \"cylinder\""},
    {"no_surface_no_boundary", [](J& j) { j["reference"] = J::object(); },
     "reference: expected a \"surface\" and/or a \"boundary\", or a \"base\" and \"guides\", got "
     "none"},
    {"no_reference", [](J& j) { j.erase("reference"); },
     "reference: expected an object with a \"surface\" and/or a \"boundary\", or a \"base\" and "
     "\"guides\", got nothing"},
    {"proximity_without_surface",
     [](J& j) {
       j["reference"] = J::parse(R"({"boundary": "curves/edge.json"})");
       j["init"]["method"] = "pca-plane";
     },
     "proximity: expected no proximity term without reference.surface, got a proximity block"},
    {"boundary_without_curve", [](J& j) { j["reference"].erase("boundary"); },
     "boundary: expected no boundary term without reference.boundary, got a boundary block"},
    {"surface_boundary_without_surface",
     [](J& j) {
       j["reference"].erase("surface");
       j["init"]["method"] = "pca-plane";
     },
     "reference.boundary: expected a curve file (\"surface-boundary\" needs reference.surface)"},
    {"surface_missing", [](J& j) { j["reference"]["surface"] = "surfaces/none.step"; },
     "reference.surface: expected an existing file, got \"surfaces/none.step\" ("},
    {"surface_is_folder", [](J& j) { j["reference"]["surface"] = "surfaces/folder.step"; },
     "reference.surface: expected a regular file, got \"surfaces/folder.step\""},
    {"surface_extension", [](J& j) { j["reference"]["surface"] = "surfaces/dome.3dm"; },
     "reference.surface: expected a surface file (.step, .stp, .iges, .igs, .brep, .obj, .stl or "
     ".ply), got \"surfaces/dome.3dm\""},
    {"surface_not_string", [](J& j) { j["reference"]["surface"] = 7; },
     "reference.surface: expected a string, got 7"},
    {"boundary_file_missing", [](J& j) { j["reference"]["boundary"] = "curves/none.step"; },
     "reference.boundary: expected an existing file, got \"curves/none.step\""},
    {"mesh_tolerance", [](J& j) { j["reference"]["mesh_tolerance"] = 0; },
     "reference.mesh_tolerance: expected a finite number > 0, got 0"},
    {"units", [](J& j) { j["units"] = "furlong"; },
     "units: expected one of \"m\", \"cm\", \"mm\", \"in\" or \"ft\", got \"furlong\""},
    {"name_empty", [](J& j) { j["name"] = ""; }, "name: expected a non-empty string, got \"\""},
    {"solver_iterations", [](J& j) { j["solver"]["max_iterations"] = 0; },
     "solver.max_iterations: expected an integer in [1, 100000000], got 0"},
    {"solver_time", [](J& j) { j["solver"]["time_limit_s"] = -5; },
     "solver.time_limit_s: expected a finite number > 0, got -5"},
    {"solver_tolerance", [](J& j) { j["solver"]["function_tolerance"] = "small"; },
     "solver.function_tolerance: expected a finite number > 0, got \"small\""},
    {"solver_levels_zero", [](J& j) { j["solver"]["levels"] = 0; },
     "solver.levels: expected an integer in [1, 8], got 0"},
    {"solver_levels_nine", [](J& j) { j["solver"]["levels"] = 9; },
     "solver.levels: expected an integer in [1, 8], got 9"},
    {"solver_levels_string", [](J& j) { j["solver"]["levels"] = "2"; },
     "solver.levels: expected an integer in [1, 8], got \"2\""},
    {"solver_levels_fraction", [](J& j) { j["solver"]["levels"] = 2.5; },
     "solver.levels: expected an integer in [1, 8], got 2.5"},
    {"solver_coarse_iterations_zero", [](J& j) { j["solver"]["coarse_iterations"] = 0; },
     "solver.coarse_iterations: expected an integer in [1, 100000000], got 0"},
    {"solver_coarse_iterations_negative", [](J& j) { j["solver"]["coarse_iterations"] = -3; },
     "solver.coarse_iterations: expected an integer in [1, 100000000], got -3"},
    {"solver_coarse_iterations_string", [](J& j) { j["solver"]["coarse_iterations"] = "50"; },
     "solver.coarse_iterations: expected an integer in [1, 100000000], got \"50\""},
    {"solver_pcg_preconditioner", [](J& j) { j["solver"]["pcg_preconditioner"] = "ilu"; },
     "solver.pcg_preconditioner: expected one of"},
    {"solver_pcg_tolerance_one", [](J& j) { j["solver"]["pcg_tolerance"] = 1.0; },
     "solver.pcg_tolerance: expected a number in (0, 1), got 1"},
    {"solver_pcg_model_tolerance", [](J& j) { j["solver"]["pcg_model_tolerance"] = 1.5; },
     "solver.pcg_model_tolerance: expected a number in [0, 1), got 1.5"},
    {"unknown_solver_key", [](J& j) { j["solver"]["level"] = 2; },
     "solver.level: expected one of the keys max_iterations"},
    {"export_step_string", [](J& j) { j["export"]["step"] = "yes"; },
     "export.step: expected true or false, got \"yes\""},
    {"export_profile_depth", [](J& j) { j["export"]["profiles"]["depth"] = 0; },
     "export.profiles.depth: expected > 0, got 0"},
    {"export_profile_bool", [](J& j) { j["export"]["profiles"] = true; },
     "export.profiles: expected an object, got true"},
};

INSTANTIATE_TEST_SUITE_P(All, BadJobTest, ::testing::ValuesIn(kBadJobs),
                         [](const auto& info) { return std::string(info.param.label); });

}  // namespace
}  // namespace hexweb::io
