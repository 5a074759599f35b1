// Issue 15, part 1: the Gauss-Newton SQP (the default) keeps the result of SLSQP on the bundled
// Fig. 12 setups (models/planar/fig13_*.json). Row 1 (15 control points): the same minimum, i.e.
// the target reached within the same distance, every Cor. 4 constraint satisfied, the fairing
// energy within 5% and the energy no higher. Row 2 (21 control points): SLSQP stops in a shallow
// valley of eq. 12 (b2: "stalled"); Gauss-Newton must end no worse where it matters: the target
// at most as far, Cor. 4 satisfied, the energy within 0.5%. The time is the benchmark's
// (hexweb-bench-planar), never asserted here.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "io/planar_file.h"
#include "kernel/deform/deformation.h"

namespace hexweb::deform {
namespace {

struct Solved {
  Summary S;
  bool cor4 = false;
};

Solved solveWith(const io::DeformFile& F, Algorithm algorithm) {
  Options o = F.options;
  o.algorithm = algorithm;
  const Deformation def(*F.planar.surface, F.planar.domain, F.targets, o);
  Solved r;
  const planar::PlanarWebSurface out = def.solve(&r.S);
  r.cor4 = def.constraints().report(out.poleVector()).minSignedDet >= def.epsilon() * (1 - 1e-6);
  return r;
}

io::DeformFile load(const std::string& name) {
  return io::readDeformFile(std::filesystem::path(HEXWEB_SOURCE_DIR) / "models" / "planar" / name);
}

void print(const std::string& name, const Solved& gn, const Solved& sq) {
  std::cout << name << ": gauss-newton " << gn.S.evaluations << " evaluations, energy "
            << gn.S.finalEnergy << ", fairing " << gn.S.fairingEnergy << ", target "
            << gn.S.targetDistances[0] << "; slsqp " << sq.S.evaluations << " evaluations, energy "
            << sq.S.finalEnergy << ", fairing " << sq.S.fairingEnergy << ", target "
            << sq.S.targetDistances[0] << "\n";
}

TEST(Fig12Result, Row1GaussNewtonReachesTheSlsqpMinimum) {
  for (const char* name : {"fig13_b1_euclidean.json", "fig13_c1_parametric.json"}) {
    const io::DeformFile F = load(name);
    const Solved gn = solveWith(F, Algorithm::kGaussNewton);
    const Solved sq = solveWith(F, Algorithm::kSlsqp);
    print(name, gn, sq);
    ASSERT_TRUE(gn.S.success) << gn.S.message;
    ASSERT_TRUE(sq.S.success) << sq.S.message;
    EXPECT_TRUE(gn.cor4 && gn.S.constraintsSatisfied) << name;
    EXPECT_LE(gn.S.finalEnergy, sq.S.finalEnergy * (1 + 1e-5)) << name;
    EXPECT_LE(gn.S.targetDistances[0], sq.S.targetDistances[0] * 1.01) << name;
    EXPECT_NEAR(gn.S.fairingEnergy, sq.S.fairingEnergy, 0.05 * sq.S.fairingEnergy) << name;
    EXPECT_LT(gn.S.evaluations, sq.S.evaluations) << name;
  }
}

TEST(Fig12Result, Row2GaussNewtonEndsNoWorseThanSlsqp) {
  for (const char* name : {"fig13_b2_euclidean.json", "fig13_c2_parametric.json"}) {
    const io::DeformFile F = load(name);
    const Solved gn = solveWith(F, Algorithm::kGaussNewton);
    const Solved sq = solveWith(F, Algorithm::kSlsqp);
    print(name, gn, sq);
    ASSERT_TRUE(gn.S.success) << gn.S.message;
    EXPECT_TRUE(gn.cor4 && gn.S.constraintsSatisfied) << name;
    EXPECT_LE(gn.S.targetDistances[0], sq.S.targetDistances[0] * 1.01) << name;
    EXPECT_LE(gn.S.finalEnergy, sq.S.finalEnergy * 1.005) << name;
  }
}

}  // namespace
}  // namespace hexweb::deform
