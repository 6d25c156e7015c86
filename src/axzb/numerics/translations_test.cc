#include "axzb/numerics/translations.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;

TEST(Translations, ExactGivenTheTrueRotation) {
  const Simulation sim = PaperData(6, NoiseCase::kNone, 2);
  const StatusOr<Translations> t = SolveTranslations(sim.problem.pairs, sim.Z_true.rotation);
  ASSERT_TRUE(t.ok());
  EXPECT_LT((t.value.t_X - sim.X_true.translation).norm(), 1e-9);
  EXPECT_LT((t.value.t_Z - sim.Z_true.translation).norm(), 1e-9);
  const StatusOr<Translations> single = SolveTranslations(testing::SingleAxisPairs(5), sim.Z_true.rotation);
  EXPECT_EQ(single.check.status, Status::kDegenerate);
  EXPECT_NE(single.check.message.find("one axis"), std::string::npos);
  EXPECT_FALSE(SolveTranslations({}, sim.Z_true.rotation).ok());
}

// The accumulated equations give the one-pass answer, pair by pair.
TEST(Translations, AccumulatedEqualsOnePass) {
  const Simulation sim = PaperData(9, NoiseCase::kOnBoth, 5);
  TranslationNormalEquations normal;
  for (const PosePair& pair : sim.problem.pairs) normal.Add(pair);
  EXPECT_EQ(normal.num_pairs(), 9);
  const StatusOr<Translations> a = normal.Solve(sim.Z_true.rotation);
  const StatusOr<Translations> b = SolveTranslations(sim.problem.pairs, sim.Z_true.rotation);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a.value.t_X, b.value.t_X);
  // Noise moves them, by the noise's order.
  EXPECT_LT((a.value.t_X - sim.X_true.translation).norm(), 10.0);
  EXPECT_GT((a.value.t_X - sim.X_true.translation).norm(), 1e-6);
}

}  // namespace
}  // namespace axzb
