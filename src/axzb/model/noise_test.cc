#include "axzb/model/noise.h"

#include <cmath>

#include <gtest/gtest.h>

#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;

TEST(Noise, GivenMeansGivenAndNotAllZero) {
  Problem p = PaperData(5, NoiseCase::kOnA).problem;
  ASSERT_TRUE(GivenNoise(p).has_value());
  EXPECT_EQ(GivenNoise(p)->A.rotation_rad, p.noise->A.rotation_rad);
  p.noise = NoiseModel{};  // all zero: claims exact data, no scale
  EXPECT_FALSE(GivenNoise(p).has_value());
  p.noise.reset();
  EXPECT_FALSE(GivenNoise(p).has_value());
  NoiseModel only_b;
  only_b.B.translation = 0.1;
  EXPECT_TRUE(HasNoiseScale(only_b));
}

// The estimates find the deviation that made the residuals (noise on A,
// Gaussian, at the truth), the median one too, and both with the one floor
// on exact data.
TEST(Noise, EstimatesRecoverTheDeviations) {
  const Simulation sim = PaperData(400, NoiseCase::kOnA, 3, NoiseDistribution::kGaussian);
  const NoiseLevel truth = sim.problem.noise->A;
  for (const NoiseModel& m : {EstimateNoise(sim.problem.pairs, sim.X_true, sim.Z_true),
                              MedianNoiseEstimate(sim.problem.pairs, sim.X_true, sim.Z_true)}) {
    EXPECT_NEAR(m.A.rotation_rad, truth.rotation_rad, 0.08 * truth.rotation_rad);
    EXPECT_NEAR(m.A.translation, truth.translation, 0.08 * truth.translation);
    EXPECT_EQ(m.B.rotation_rad, 0.0);
  }
  const Simulation exact = PaperData(10, NoiseCase::kNone);
  const NoiseModel floor = EstimateNoise(exact.problem.pairs, exact.X_true, exact.Z_true);
  EXPECT_GT(floor.A.rotation_rad, 0.0);
  EXPECT_GT(floor.A.translation, 0.0);
  EXPECT_LT(floor.A.rotation_rad, 1e-8);
  // `use` selects the pairs: a gross error on an unused pair changes nothing.
  Problem spoiled = sim.problem;
  spoiled.pairs[0].A.translation.x() += 1000.0;
  std::vector<bool> use(spoiled.pairs.size(), true);
  use[0] = false;
  EXPECT_NEAR(EstimateNoise(spoiled.pairs, sim.X_true, sim.Z_true, use).A.translation,
              truth.translation, 0.08 * truth.translation);
}

TEST(Noise, RowBalanceFollowsTheModelAndKeepsScaleOnExactData) {
  NoiseModel m;
  m.A.rotation_rad = 0.01;
  m.A.translation = 1.0;
  const RowNoise row = RowNoiseOf(m, 0.0);
  EXPECT_NEAR(row.rotation, 2.0 / 3.0 * 1e-4, 1e-18);
  EXPECT_NEAR(*BalanceLength(row, 500.0), std::sqrt(1.0 / (2.0 / 3.0 * 1e-4)), 1e-9);
  // |t_X| adds the rotation noise's lever arm to the translation rows.
  EXPECT_GT(RowNoiseOf(m, 100.0).translation, row.translation);
  EXPECT_FALSE(BalanceLength(RowNoise{}, 500.0).has_value());
  EXPECT_EQ(*BalanceLength(RowNoise{1.0, 1e30}, 500.0), 1e4 * 500.0);  // clamped
}

TEST(Noise, FloorKeepsAnExactSideUsable) {
  NoiseModel m;
  m.A.rotation_rad = 0.01;
  m.A.translation = 0.5;
  const NoiseModel f = FloorNoise(m, 1000.0);
  EXPECT_EQ(f.A.rotation_rad, 0.01);
  EXPECT_NEAR(f.B.rotation_rad, 1e-11, 1e-20);
  EXPECT_NEAR(f.B.translation, 5e-10, 1e-19);
}

}  // namespace
}  // namespace axzb
