#include "axzb/solvers/dornaika_lm.h"

#include <gtest/gtest.h>

#include "axzb/core/random.h"
#include "axzb/model/metrics.h"
#include "axzb/solvers/zhuang.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;
using testing::RotationErrorDeg;
using testing::TranslationError;

TEST(DornaikaLm, NeverEndsAboveItsStartAndReportsBothCosts) {
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const Simulation sim = PaperData(8, NoiseCase::kOnBoth, seed);
    const auto start = SolveZhuang(sim.problem);
    const auto r = SolveDornaikaLm(sim.problem);
    ASSERT_TRUE(r.ok() && start.ok()) << r.message << start.message;
    const double initial = DornaikaLmCost(sim.problem.pairs, start.X, start.Z, 1.0);
    const double final_cost = DornaikaLmCost(sim.problem.pairs, r.X, r.Z, 1.0);
    EXPECT_LT(final_cost, initial) << seed;  // noisy data: LM improves on zhuang
    EXPECT_LT(r.summary.final_cost, r.summary.initial_cost) << seed;
    EXPECT_GT(r.summary.iterations, 0.0) << seed;
    EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  }
}

// The result is a minimizer of (D1): small perturbations of X or Z, on the
// group, never lower the cost.
TEST(DornaikaLm, ResultIsALocalMinimumOfItsCost) {
  const Simulation sim = PaperData(12, NoiseCase::kOnBoth, 5);
  const auto r = SolveDornaikaLm(sim.problem);
  ASSERT_TRUE(r.ok()) << r.message;
  const double f = DornaikaLmCost(sim.problem.pairs, r.X, r.Z, 1.0);
  Rng rng(99);
  for (int k = 0; k < 50; ++k) {
    Eigen::Matrix<double, 12, 1> d;
    for (int j = 0; j < 12; ++j) d(j) = rng.Gaussian();
    d.segment<3>(0) *= 1e-5;  // rad
    d.segment<3>(6) *= 1e-5;
    d.segment<3>(3) *= 1e-3;  // mm
    d.segment<3>(9) *= 1e-3;
    const Rigid3 X(r.X.rotation * ExpSO3(d.segment<3>(0)), r.X.translation + d.segment<3>(3));
    const Rigid3 Z(r.Z.rotation * ExpSO3(d.segment<3>(6)), r.Z.translation + d.segment<3>(9));
    EXPECT_GE(DornaikaLmCost(sim.problem.pairs, X, Z, 1.0), f * (1.0 - 1e-12)) << k;
  }
}

TEST(DornaikaLm, ImprovesOnZhuangOnAverage) {
  double lm = 0.0, zhuang = 0.0;
  const int trials = 30;
  for (uint64_t seed = 1; seed <= trials; ++seed) {
    const Simulation sim = PaperData(10, NoiseCase::kOnBoth, seed);
    const auto r = SolveDornaikaLm(sim.problem);
    const auto z = SolveZhuang(sim.problem);
    ASSERT_TRUE(r.ok() && z.ok()) << r.message << z.message;
    const TruthError e = CompareToTruth(r.X, r.Z, sim.X_true, sim.Z_true);
    EXPECT_LT(e.rot_err_x_deg, 1.0) << seed;
    EXPECT_LT(e.rot_err_z_deg, 1.0) << seed;
    lm += e.paper_error / trials;
    zhuang += CompareToTruth(z.X, z.Z, sim.X_true, sim.Z_true).paper_error / trials;
  }
  EXPECT_LT(lm, zhuang);
}

// lambda has the unit 1 / length^2: scaled with the data, the answer is the
// same; left at its default, it is not (the property suite checks that).
TEST(DornaikaLm, SameAnswerInMetresWhenLambdaIsScaled) {
  const Simulation sim = PaperData(15, NoiseCase::kOnBoth, 9);
  Problem metres = sim.problem;
  metres.pairs = ScaleTranslations(sim.problem.pairs, 1e-3);
  DornaikaLmOptions o;
  o.translation_weight = 1e6;
  const auto a = SolveDornaikaLm(sim.problem);
  const auto b = SolveDornaikaLm(metres, o);
  ASSERT_TRUE(a.ok() && b.ok()) << a.message << b.message;
  EXPECT_LT(RotationErrorDeg(a.X, b.X), 1e-7);
  EXPECT_LT(RotationErrorDeg(a.Z, b.Z), 1e-7);
  EXPECT_LT((a.X.translation - 1e3 * b.X.translation).norm(), 1e-6);
  EXPECT_LT((a.Z.translation - 1e3 * b.Z.translation).norm(), 1e-6);
  EXPECT_NEAR(b.summary.final_cost, a.summary.final_cost, 1e-9 * a.summary.final_cost);
}

TEST(DornaikaLm, StartsFromDornaikaWhenZhuangHitsItsSingularity) {
  Simulation sim = PaperData(10, NoiseCase::kNone);
  const Rigid3 A(ExpSO3(kPi * Eigen::Vector3d(0.3, -0.5, 0.8).normalized()),
                 Eigen::Vector3d(120.0, -40.0, 700.0));
  sim.problem.pairs[4] = {A, sim.Z_true.Inverse() * A * sim.X_true};
  const auto r = SolveDornaikaLm(sim.problem);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("dornaika closed form"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("pairs[4].A"), std::string::npos) << r.warnings[0];
  EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), 1e-9);
  EXPECT_LT(RotationErrorDeg(r.Z, sim.Z_true), 1e-9);
}

TEST(DornaikaLm, WarnsWhenOutOfIterations) {
  const Simulation sim = PaperData(10, NoiseCase::kOnBoth, 3);
  DornaikaLmOptions o;
  o.max_iterations = 1;
  const auto r = SolveDornaikaLm(sim.problem, o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("no convergence"), std::string::npos) << r.warnings[0];
  EXPECT_LE(r.summary.final_cost, r.summary.initial_cost);
}

TEST(DornaikaLm, RejectsInvalidOptions) {
  const Simulation sim = PaperData(5, NoiseCase::kNone);
  DornaikaLmOptions o;
  o.translation_weight = 0.0;
  EXPECT_EQ(SolveDornaikaLm(sim.problem, o).status, Status::kInvalidOptions);
  o = DornaikaLmOptions{};
  o.max_iterations = 0;
  EXPECT_EQ(SolveDornaikaLm(sim.problem, o).status, Status::kInvalidOptions);
  o = DornaikaLmOptions{};
  o.zhuang.angle_pi_tolerance_rad = -1.0;
  const auto r = SolveDornaikaLm(sim.problem, o);
  EXPECT_EQ(r.status, Status::kInvalidOptions);
  EXPECT_NE(r.message.find("zhuang"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace axzb
