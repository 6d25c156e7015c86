#include "axzb/core/validate.h"

#include <limits>

#include <gtest/gtest.h>

#include "axzb/core/so3.h"
#include "test_util.h"

namespace axzb {
namespace {

TEST(Validate, AcceptsRoundedRotations) {
  Eigen::Matrix4d m = PaperZ().ToMatrix();
  // The paper's Z as printed, 5 digits: ||R^T R - I|| ~ 2e-5.
  m.topLeftCorner<3, 3>() << -0.99908, -0.03266, 0.02786, 0.02737, 0.01553, 0.99950,
      -0.03308, 0.99935, -0.01462;
  EXPECT_TRUE(CheckHomogeneous(m, "Z").ok());
}

TEST(Validate, RejectsBadBottomRow) {
  Eigen::Matrix4d m = PaperX().ToMatrix();
  m(3, 2) = 0.5;
  const Check c = CheckHomogeneous(m, "pairs[1].A");
  EXPECT_EQ(c.status, Status::kInvalidInput);
  EXPECT_NE(c.message.find("pairs[1].A: bottom row"), std::string::npos) << c.message;
}

TEST(Validate, RejectsNonFiniteEntryNamingIt) {
  Eigen::Matrix4d m = PaperX().ToMatrix();
  m(1, 3) = std::numeric_limits<double>::infinity();
  const Check c = CheckHomogeneous(m, "pairs[0].B");
  EXPECT_NE(c.message.find("pairs[0].B: entry [1][3]"), std::string::npos) << c.message;
}

TEST(Validate, RejectsScaledShearedAndReflectedRotations) {
  Eigen::Matrix4d m = PaperX().ToMatrix();
  m.topLeftCorner<3, 3>() *= 1.01;
  EXPECT_NE(CheckHomogeneous(m, "x").message.find("not a rotation"), std::string::npos);
  m = PaperX().ToMatrix();
  m(0, 1) += 0.01;
  EXPECT_FALSE(CheckHomogeneous(m, "x").ok());
  m = PaperX().ToMatrix();
  m.topLeftCorner<3, 3>() *= -1.0;
  EXPECT_NE(CheckHomogeneous(m, "x").message.find("reflection"), std::string::npos);
}

TEST(Validate, CheckPairsCountsAndNamesThePair) {
  const Simulation sim = testing::PaperData(5, NoiseCase::kNone);
  EXPECT_TRUE(CheckPairs(sim.problem.pairs, 3).ok());
  EXPECT_EQ(CheckPairs(sim.problem.pairs, 6).status, Status::kTooFewPairs);
  std::vector<PosePair> bad = sim.problem.pairs;
  bad[3].B.rotation(0, 0) = std::numeric_limits<double>::quiet_NaN();
  const Check c = CheckPairs(bad, 3);
  EXPECT_NE(c.message.find("pairs[3].B"), std::string::npos) << c.message;
}

TEST(Validate, NoiseMustBeFiniteAndNonNegative) {
  NoiseModel noise;
  EXPECT_TRUE(CheckNoise(noise).ok());
  noise.B.translation = -0.1;
  EXPECT_NE(CheckNoise(noise).message.find("noise.B.translation"), std::string::npos);
}

TEST(Validate, ObservabilityNeedsTwoRotationAxes) {
  EXPECT_TRUE(CheckObservable(testing::PaperData(3, NoiseCase::kNone).problem.pairs).ok());
  const Check one_axis = CheckObservable(testing::SingleAxisPairs(6));
  EXPECT_EQ(one_axis.status, Status::kDegenerate);
  EXPECT_NE(one_axis.message.find("one axis"), std::string::npos);
  const Check fixed = CheckObservable(testing::PureTranslationPairs(6));
  EXPECT_NE(fixed.message.find("pure translations"), std::string::npos);
  // Two pairs have one relative motion: one axis.
  EXPECT_EQ(CheckObservable(testing::PaperData(2, NoiseCase::kNone).problem.pairs).status,
            Status::kDegenerate);
}

TEST(Validate, RelativeRotationSpreadOfOneAxisMotion) {
  const Eigen::Vector3d s = RelativeRotationSpread(testing::SingleAxisPairs(6), false);
  EXPECT_GT(s(0), 1.0);
  EXPECT_LT(s(1), 1e-12);
}

}  // namespace
}  // namespace axzb
