// Damaged and unusual reference files (issue 12, "what it must show" 1): a user who opens a
// truncated download, a hand-edited export or another tool's bad file gets exit 2, a message
// that names the file, and no output folder — never a core dump or a process that runs on.
// Each case is made here from a bundled model by changing a few bytes. A hang shows as the
// `timeout` exit (124), not as a wall-clock assertion.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

const std::string kHexweb = std::string(HEXWEB_BINARY_DIR) + "/bin/hexweb";
const fs::path kSurfaces = fs::path(HEXWEB_SOURCE_DIR) / "models" / "surfaces";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

struct Result {
  int code = -1;  // exit code; 128 + n for a signal n, 124 for the hang guard
  std::string err;
};

// `hexweb run JOB -o OUT` under a hang guard of 120 s.
Result run(const fs::path& job, const fs::path& out) {
  const fs::path err = out.string() + ".err";
  const std::string cmd = "timeout -s KILL 120 " + kHexweb + " run " + job.string() + " -o " +
                          out.string() + " --quiet 2>" + err.string();
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.err = slurp(err);
  fs::remove(err);
  return r;
}

// A planar job on `surface` (absolute path), with an optional extra JSON fragment.
std::string jobOn(const fs::path& surface, const std::string& lattice = R"({"vertices": 400})") {
  return R"({"format": "hexweb-job/1", "reference": {"surface": ")" + surface.string() +
         R"("}, "lattice": )" + lattice +
         R"(, "properties": [{"family": 1, "property": "planar"}, {"family": 2, "property": "planar"}],
  "proximity": {"weight": 1}})";
}

class Damaged : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hexweb_damaged_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes `content` as the reference `name`, runs a job on it, and checks the contract: exit 2,
  // the file named in the message (with `expect` in it), nothing written.
  void expectRefused(const std::string& name, const std::string& content, const std::string& expect,
                     const std::string& lattice = R"({"vertices": 400})") {
    const fs::path ref = dir_ / name;
    spit(ref, content);
    spit(dir_ / "job.json", jobOn(ref, lattice));
    const Result r = run(dir_ / "job.json", dir_ / "out");
    EXPECT_EQ(r.code, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << "the message names the file: " << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << "nothing written";
  }

  fs::path dir_;
};

// Replaces the first `from` (which must exist) in `text` by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace

// A control point of the tower top's B-spline surface that names no entity, or an entity of the
// wrong type (the surface itself): OCCT's translator dereferences a null point there
// (StepToGeom::MakeCartesianPoint); the signal is caught and the face is not translated.
TEST_F(Damaged, StepWithABrokenBSplineControlPoint) {
  const std::string step = slurp(kSurfaces / "tower_top.step");
  const std::string poles = "(#57,#58,#59,#60,";
  ASSERT_NE(step.find(poles), std::string::npos);
  expectRefused("dangling.step", replaced(step, poles, "(#57,#58,#59,#99999,"), "no faces");
  expectRefused("wrong_type.step", replaced(step, poles, "(#57,#58,#59,#56,"), "no faces");
}

// The dome's IGES B-spline surface (entity 128) with an upper index far past its poles.
TEST_F(Damaged, IgesWithABrokenBSplineEntity) {
  const std::string iges = slurp(kSurfaces / "dome.igs");
  expectRefused("broken.igs", replaced(iges, "\n128,14,14,3,3,", "\n128,99,14,3,3,"),
                "no transferable shape");
}

// A binary STL whose header counts more triangles than the file holds (OCCT's reader would go on
// reading and allocating), and one that is truncated.
TEST_F(Damaged, BinaryStlWithAWrongTriangleCount) {
  std::string stl = slurp(kSurfaces / "wave.stl");
  ASSERT_GE(stl.size(), 84u);
  uint32_t count = 0;
  std::memcpy(&count, stl.data() + 80, 4);
  ASSERT_EQ(stl.size(), 84 + 50 * static_cast<std::size_t>(count)) << "a valid binary STL";
  std::string wrong = stl;
  const uint32_t more = count + 1000;
  std::memcpy(wrong.data() + 80, &more, 4);
  expectRefused("wrong_count.stl", wrong, "84 + 50 x " + std::to_string(more));
  expectRefused("truncated.stl", stl.substr(0, stl.size() - 1234), "not a valid STL file");
}

// A tube (two boundary loops) with a footprint lattice: seen along its best-fit plane its rims
// enclose nothing; the message says which domain a tube needs.
TEST_F(Damaged, TubeWithAFootprintLattice) {
  expectRefused("tower.obj", slurp(kSurfaces / "fig09_tower.obj"), "\"domain\": \"cylinder\"");
  expectRefused("tower_edge.obj", slurp(kSurfaces / "fig09_tower.obj"), "degenerate",
                R"({"edge": 0.3})");
}

// OBJ files with a NaN coordinate and with a face index past the vertices.
TEST_F(Damaged, ObjWithNanAndOutOfRangeFaces) {
  const std::string obj = slurp(kSurfaces / "saddle.obj");
  const auto v = obj.find("\nv ");
  ASSERT_NE(v, std::string::npos);
  std::string nan = obj;
  nan.insert(v + 1, "v nan 0 0\n");
  expectRefused("nan.obj", nan, "NaN");
  expectRefused("faces.obj", obj + "f 1 2 999999\n", "out of range");
}

// A valid deformation file whose Cor. 4 margin epsilon no web of these curves can keep: "could
// not solve this input" is exit 3 (io/README.md, "Exit codes"), with advice, and the files are
// written with summary.json marking the failure.
TEST_F(Damaged, DeformThatCannotMeetCorollary4ExitsThree) {
  std::string deform =
      slurp(fs::path(HEXWEB_SOURCE_DIR) / "models" / "planar" / "fig13_b1_euclidean.json");
  deform = replaced(deform, "\"epsilon\": 0", "\"epsilon\": 1");
  spit(dir_ / "deform.json", deform);
  const fs::path out = dir_ / "out";
  const std::string cmd = "timeout -s KILL 120 " + kHexweb + " deform " +
                          (dir_ / "deform.json").string() + " -o " + out.string() + " --quiet 2>" +
                          (dir_ / "err").string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  const std::string err = slurp(dir_ / "err");
  EXPECT_EQ(WEXITSTATUS(status), 3) << err;
  EXPECT_NE(err.find("could not solve"), std::string::npos) << err;
  EXPECT_NE(err.find("lower epsilon"), std::string::npos) << err;
  const std::string summary = slurp(out / "summary.json");
  EXPECT_NE(summary.find("\"success\": false"), std::string::npos) << summary;
}

// A boundary curve whose number overflows a double (found by tests/fuzz/cli_mutation.py: it was
// an internal error, exit 1): a JSON error of that file, exit 2.
TEST_F(Damaged, CurveWithANumberThatOverflows) {
  const fs::path curve = dir_ / "overflow.json";
  spit(curve,
       R"({"closed": true, "points": [[0, 0, 0], [10, 0, 1.3E7701], [10, 10, 0], [0, 10, 0]]})");
  spit(
      dir_ / "job.json",
      R"({"format": "hexweb-job/1", "reference": {"boundary": ")" + curve.string() +
          R"("}, "lattice": {"vertices": 300}, "properties": [{"family": 1, "property": "geodesic"}],
  "boundary": {"weight": 1}})");
  const Result r = run(dir_ / "job.json", dir_ / "out");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("overflow.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("number overflow"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}
