#include "axzb/solvers/zhuang.h"

#include <gtest/gtest.h>

#include "axzb/model/metrics.h"
#include "axzb/solvers/dornaika.h"
#include "axzb/solvers/kronecker.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;
using testing::RotationErrorDeg;
using testing::TranslationError;

// Exact data whose pair `k` has an A rotation of angle `angle` about a
// fixed axis (B_k = Z^-1 A_k X).
Simulation WithARotationOfAngle(double angle, size_t k) {
  Simulation sim = PaperData(10, NoiseCase::kNone);
  const Rigid3 A(ExpSO3(angle * Eigen::Vector3d(0.3, -0.5, 0.8).normalized()),
                 Eigen::Vector3d(120.0, -40.0, 700.0));
  sim.problem.pairs[k] = {A, sim.Z_true.Inverse() * A * sim.X_true};
  return sim;
}

TEST(Zhuang, RejectsAnARotationOfAngleExactlyPiNamingThePair) {
  const Simulation sim = WithARotationOfAngle(kPi, 4);
  const auto r = SolveZhuang(sim.problem);
  EXPECT_EQ(r.status, Status::kDegenerate) << r.message;
  EXPECT_NE(r.message.find("pairs[4].A"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("angle is pi"), std::string::npos) << r.message;
}

TEST(Zhuang, AcceptsAnARotationJustBelowPiAndStaysExact) {
  const Simulation sim = WithARotationOfAngle(kPi - 1e-3, 4);
  const auto r = SolveZhuang(sim.problem);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.summary.min_abs_scalar_a, 5e-4, 1e-6);
  EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), 1e-8);
  EXPECT_LT(RotationErrorDeg(r.Z, sim.Z_true), 1e-8);
  EXPECT_LT(TranslationError(r.X, sim.X_true), 1e-7);
  EXPECT_LT(TranslationError(r.Z, sim.Z_true), 1e-7);
}

TEST(Zhuang, ToleranceIsAnOption) {
  const Simulation sim = WithARotationOfAngle(kPi - 1e-3, 4);
  ZhuangOptions o;
  o.angle_pi_tolerance_rad = 1e-2;
  const auto r = SolveZhuang(sim.problem, o);
  EXPECT_EQ(r.status, Status::kDegenerate) << r.message;
  EXPECT_NE(r.message.find("pairs[4].A"), std::string::npos) << r.message;
  o.angle_pi_tolerance_rad = -1.0;
  EXPECT_EQ(SolveZhuang(sim.problem, o).status, Status::kInvalidOptions);
}

// The method divides by the scalar part of Z's quaternion too; the closed
// form of Dornaika and Horaud does not.
TEST(Zhuang, RejectsAHalfTurnZWhereDornaikaIsExact) {
  SimulationOptions o;
  o.num_stations = 10;
  o.noise_case = NoiseCase::kNone;
  o.Z = Rigid3(ExpSO3(kPi * Eigen::Vector3d(0.6, 0.0, 0.8)), Eigen::Vector3d(100.0, 300.0, -900.0));
  const Simulation sim = Simulate(o);
  const auto r = SolveZhuang(sim.problem);
  EXPECT_EQ(r.status, Status::kDegenerate) << r.message;
  EXPECT_NE(r.message.find("angle of Z is pi"), std::string::npos) << r.message;
  const auto d = SolveDornaika(sim.problem);
  ASSERT_TRUE(d.ok()) << d.message;
  EXPECT_LT(RotationErrorDeg(d.Z, sim.Z_true), 1e-9);
  EXPECT_LT(RotationErrorDeg(d.X, sim.X_true), 1e-9);
}

// The quaternion method is a sound estimator, but on the paper's simulation
// it is less accurate than the unit-balanced Kronecker method (the paper's
// finding 2, docs/paper.md section 5).
TEST(Zhuang, NoisyAccuracyIsSaneAndBelowKronecker) {
  double zhuang = 0.0, kronecker = 0.0;
  const int trials = 30;
  for (uint64_t seed = 1; seed <= trials; ++seed) {
    const Simulation sim = PaperData(10, NoiseCase::kOnBoth, seed);
    const auto r = SolveZhuang(sim.problem);
    const auto k = SolveKronecker(sim.problem);
    ASSERT_TRUE(r.ok() && k.ok()) << r.message << k.message;
    const TruthError e = CompareToTruth(r.X, r.Z, sim.X_true, sim.Z_true);
    EXPECT_LT(e.rot_err_x_deg, 3.0) << seed;
    EXPECT_LT(e.rot_err_z_deg, 3.0) << seed;
    zhuang += e.paper_error / trials;
    kronecker += CompareToTruth(k.X, k.Z, sim.X_true, sim.Z_true).paper_error / trials;
  }
  EXPECT_LT(zhuang, 100.0);
  EXPECT_GT(zhuang, kronecker);
}

}  // namespace
}  // namespace axzb
