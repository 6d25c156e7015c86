#include "axzb/model/observability.h"

#include <gtest/gtest.h>

#include "axzb/core/so3.h"
#include "axzb/model/uncertainty.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;
using testing::SingleAxisPairs;

std::vector<Eigen::Matrix3d> FlangeRotations(const std::vector<PosePair>& pairs) {
  std::vector<Eigen::Matrix3d> out;
  for (const PosePair& p : pairs) out.push_back(p.B.rotation);
  return out;
}

TEST(Motion, OneAxisHasNoSpreadAndSaysSo) {
  const MotionSummary m = SummarizeMotion(FlangeRotations(SingleAxisPairs(6)));
  EXPECT_EQ(m.stations, 6);
  EXPECT_EQ(m.distinct_orientations, 6);
  EXPECT_LT(m.axis_spread_deg, 1e-6);
  EXPECT_NEAR(std::abs(m.dominant_axis.z()), 1.0, 1e-9);
  EXPECT_NEAR(m.max_relative_rotation_deg, 2.0 * kDegPerRad, 1e-9);  // 0.4 * 5 rad
  EXPECT_NE(MotionReason(m).find("about nearly one axis"), std::string::npos) << MotionReason(m);
}

TEST(Motion, RepeatedOrientationsAreCounted) {
  std::vector<Eigen::Matrix3d> R;
  for (int i = 0; i < 7; ++i) R.push_back(ExpSO3(Eigen::Vector3d(0.1, 0.2, 0.3)));
  R.push_back(ExpSO3(Eigen::Vector3d(0.1, 0.2, 0.3 + 0.001)));  // within 1 deg of the first
  R.push_back(ExpSO3(Eigen::Vector3d(0.6, -0.2, 0.3)));
  const MotionSummary m = SummarizeMotion(R);
  EXPECT_EQ(m.distinct_orientations, 2);
  EXPECT_NE(MotionReason(m).find("only 2 distinct flange orientations"), std::string::npos)
      << MotionReason(m);
}

TEST(Motion, SmallRotationsAndAGoodSpread) {
  std::vector<Eigen::Matrix3d> small, wide;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d axis = Eigen::Vector3d(std::cos(1.3 * i), std::sin(1.3 * i), 0.5).normalized();
    small.push_back(ExpSO3(0.03 * axis));
    wide.push_back(ExpSO3(0.8 * axis));
  }
  EXPECT_NE(MotionReason(SummarizeMotion(small)).find("rotates by at most"), std::string::npos);
  EXPECT_EQ(MotionReason(SummarizeMotion(wide)), "");
}

TEST(Observability, WellSpreadStationsAreDetermined) {
  const Simulation sim = PaperData(10, NoiseCase::kOnBoth);
  const Eigen::MatrixXd F = InformationMatrix(sim.problem.pairs, sim.X_true, sim.Z_true, *sim.problem.noise);
  const Observability o = AssessObservability(F, CharacteristicLength(sim.problem.pairs));
  EXPECT_FALSE(o.singular);
  EXPECT_TRUE(o.determined());
  EXPECT_GT(o.worst_sigma(0), 0.0);
}

// Rotations about the base z axis only: the rotation of X about the flange
// axis mapped onto it, and the translation along it, are not determined.
TEST(Observability, OneAxisIsSingularAndNamesThePart) {
  const std::vector<PosePair> pairs = SingleAxisPairs(8);
  NoiseModel noise;
  noise.A = {0.001, 0.1};
  const Eigen::MatrixXd F = InformationMatrix(pairs, PaperX(), PaperZ(), noise);
  const double L = CharacteristicLength(pairs);
  const Observability o = AssessObservability(F, L);
  ASSERT_TRUE(o.singular);
  ASSERT_FALSE(o.undetermined.empty());
  bool translation = false;
  for (const UndeterminedDirection& d : o.undetermined) {
    EXPECT_TRUE(std::isinf(d.sigma));
    EXPECT_NEAR(d.axis.norm(), 1.0, 1e-9);
    translation = translation || d.part == PosePart::kTranslationX || d.part == PosePart::kTranslationZ;
  }
  EXPECT_TRUE(translation);
  const std::string text = DescribeUndetermined(o.undetermined[0], L, {}, "because");
  EXPECT_NE(text.find("is not determined (the information matrix is singular there): because"),
            std::string::npos)
      << text;
}

// Beyond the limit: an information matrix that is regular but weak.
TEST(Observability, LargeDeviationsBeyondTheLimitAreUndetermined) {
  Eigen::MatrixXd F = Eigen::MatrixXd::Identity(14, 14) * 1e6;  // two nuisance parameters
  F(5, 5) = 1.0 / (3000.0 * 3000.0);                           // sigma 3000 along v_X z
  const Observability o = AssessObservability(F, 1000.0);
  EXPECT_FALSE(o.singular);
  ASSERT_EQ(o.undetermined.size(), 1u);
  EXPECT_EQ(o.undetermined[0].part, PosePart::kTranslationX);
  EXPECT_NEAR(o.undetermined[0].sigma, 3000.0, 1e-6);
  EXPECT_NEAR(std::abs(o.undetermined[0].axis.z()), 1.0, 1e-12);
  const std::string text = DescribeUndetermined(o.undetermined[0], 1000.0);
  EXPECT_EQ(text, "the translation of X along the optical axis is not determined "
                  "(standard deviation 3e+03, 3x the scene's size 1e+03)");
  ObservabilityLimits generous;
  generous.max_translation_sigma = 5.0;
  EXPECT_TRUE(AssessObservability(F, 1000.0, generous).determined());
}

}  // namespace
}  // namespace axzb
