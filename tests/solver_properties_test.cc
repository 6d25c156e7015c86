// The property suite every solver runs (STYLE.md item 7): exact recovery on
// noise-free data, invariance to the order of the pairs and (for
// unit-invariant methods) to the length unit, proper rotations out, and the
// right error on degenerate and bad data. Methods come from AllMethods(), so
// a new solver is tested by being registered.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "axzb/calibration/method.h"
#include "axzb/model/metrics.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::IsProperRotation;
using testing::PaperData;
using testing::RotationErrorDeg;
using testing::TranslationError;

class SolverProperties : public ::testing::TestWithParam<MethodInfo> {
 protected:
  Method method() const { return GetParam().method; }
  // Exact methods must reach rounding; searches their documented tolerance.
  double rot_tol_deg() const { return GetParam().exact_on_noise_free_data ? 1e-9 : 1e-4; }
  double rel_trans_tol() const { return GetParam().exact_on_noise_free_data ? 1e-9 : 1e-3; }
  // Tolerance for two solves of the same problem (reordered, rescaled).
  double same_rot_tol_deg() const { return GetParam().exact_on_noise_free_data ? 1e-9 : 1e-4; }

  void ExpectExact(const Simulation& sim, double length_scale) {
    const CalibrationResult r = Solve(method(), sim.problem);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), rot_tol_deg());
    EXPECT_LT(RotationErrorDeg(r.Z, sim.Z_true), rot_tol_deg());
    EXPECT_LT(TranslationError(r.X, sim.X_true), rel_trans_tol() * length_scale);
    EXPECT_LT(TranslationError(r.Z, sim.Z_true), rel_trans_tol() * length_scale);
  }
};

Simulation Scaled(Simulation sim, double factor) {
  sim.problem.pairs = ScaleTranslations(sim.problem.pairs, factor);
  sim.X_true.translation *= factor;
  sim.Z_true.translation *= factor;
  if (sim.problem.noise) {
    sim.problem.noise->A.translation *= factor;
    sim.problem.noise->B.translation *= factor;
  }
  return sim;
}

TEST_P(SolverProperties, ExactOnNoiseFreeDataPuma) {
  for (int n : {3, 50}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const Simulation sim = PaperData(n, NoiseCase::kNone);
    ExpectExact(sim, CharacteristicLength(sim.problem.pairs));
  }
}

TEST_P(SolverProperties, ExactOnNoiseFreeDataInMetres) {
  for (int n : {3, 50}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const Simulation sim = Scaled(PaperData(n, NoiseCase::kNone), 1e-3);
    ExpectExact(sim, CharacteristicLength(sim.problem.pairs));
  }
}

TEST_P(SolverProperties, ExactOnNoiseFreeDataUr5) {
  for (int n : {3, 50}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const Simulation sim =
        PaperData(n, NoiseCase::kNone, 11, NoiseDistribution::kUniform, Ur5());
    ExpectExact(sim, CharacteristicLength(sim.problem.pairs));
  }
}

TEST_P(SolverProperties, ProperRotationsAndSaneAccuracyOnNoisyData) {
  for (NoiseCase c : {NoiseCase::kOnA, NoiseCase::kOnB, NoiseCase::kOnBoth}) {
    const Simulation sim = PaperData(20, c, 3);
    const CalibrationResult r = Solve(method(), sim.problem);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_TRUE(IsProperRotation(r.X.rotation));
    EXPECT_TRUE(IsProperRotation(r.Z.rotation));
    // 0.29 deg / 0.58 mm noise, 20 stations: any sound method is within
    // a degree and a few mm.
    EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), 1.0);
    EXPECT_LT(RotationErrorDeg(r.Z, sim.Z_true), 1.0);
    EXPECT_LT(TranslationError(r.X, sim.X_true), 5.0);
    EXPECT_LT(TranslationError(r.Z, sim.Z_true), 5.0);
  }
}

TEST_P(SolverProperties, InvariantToPairOrder) {
  const Simulation sim = PaperData(15, NoiseCase::kOnBoth, 5);
  Problem reordered = sim.problem;
  std::reverse(reordered.pairs.begin(), reordered.pairs.end());
  std::rotate(reordered.pairs.begin(), reordered.pairs.begin() + 4, reordered.pairs.end());
  const CalibrationResult a = Solve(method(), sim.problem);
  const CalibrationResult b = Solve(method(), reordered);
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_TRUE(b.ok()) << b.message;
  const double scale = CharacteristicLength(sim.problem.pairs);
  EXPECT_LT(RotationErrorDeg(a.X, b.X), same_rot_tol_deg());
  EXPECT_LT(RotationErrorDeg(a.Z, b.Z), same_rot_tol_deg());
  EXPECT_LT(TranslationError(a.X, b.X), rel_trans_tol() * scale);
  EXPECT_LT(TranslationError(a.Z, b.Z), rel_trans_tol() * scale);
}

TEST_P(SolverProperties, LengthUnitBehaviourIsAsDocumented) {
  const Simulation mm = PaperData(15, NoiseCase::kOnBoth, 9);
  const Simulation m = Scaled(mm, 1e-3);
  const CalibrationResult a = Solve(method(), mm.problem);
  const CalibrationResult b = Solve(method(), m.problem);
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_TRUE(b.ok()) << b.message;
  const double rot_diff = std::max(RotationErrorDeg(a.X, b.X), RotationErrorDeg(a.Z, b.Z));
  const double scale = CharacteristicLength(mm.problem.pairs);
  Rigid3 bx = b.X, bz = b.Z;
  bx.translation *= 1e3;
  bz.translation *= 1e3;
  const double trans_diff = std::max(TranslationError(a.X, bx), TranslationError(a.Z, bz));
  if (GetParam().unit_invariant) {
    EXPECT_LT(rot_diff, same_rot_tol_deg());
    EXPECT_LT(trans_diff, rel_trans_tol() * scale);
  } else {
    // Faithful reproductions keep their published unit dependence: on noisy
    // data, mm and m give visibly different answers.
    EXPECT_GT(rot_diff, 1e-6);
  }
}

TEST_P(SolverProperties, RejectsTooFewPairs) {
  const Simulation sim = PaperData(GetParam().min_pairs - 1, NoiseCase::kNone);
  const CalibrationResult r = Solve(method(), sim.problem);
  EXPECT_EQ(r.status, Status::kTooFewPairs) << r.message;
  EXPECT_NE(r.message.find("at least"), std::string::npos) << r.message;
}

TEST_P(SolverProperties, RejectsEmptyInput) {
  const CalibrationResult r = Solve(method(), Problem{});
  EXPECT_EQ(r.status, Status::kTooFewPairs) << r.message;
}

TEST_P(SolverProperties, RejectsSingleRotationAxis) {
  Problem p;
  p.pairs = testing::SingleAxisPairs(8);
  const CalibrationResult r = Solve(method(), p);
  EXPECT_EQ(r.status, Status::kDegenerate) << r.message;
  EXPECT_NE(r.message.find("one axis"), std::string::npos) << r.message;
}

TEST_P(SolverProperties, RejectsPureTranslations) {
  Problem p;
  p.pairs = testing::PureTranslationPairs(8);
  const CalibrationResult r = Solve(method(), p);
  EXPECT_EQ(r.status, Status::kDegenerate) << r.message;
  EXPECT_NE(r.message.find("same rotation"), std::string::npos) << r.message;
}

TEST_P(SolverProperties, RejectsNonFiniteInputNamingThePair) {
  Simulation sim = PaperData(10, NoiseCase::kNone);
  sim.problem.pairs[6].B.translation.y() = std::numeric_limits<double>::quiet_NaN();
  const CalibrationResult r = Solve(method(), sim.problem);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("pairs[6].B"), std::string::npos) << r.message;
}

TEST_P(SolverProperties, RejectsNonRotationNamingThePair) {
  Simulation sim = PaperData(10, NoiseCase::kNone);
  sim.problem.pairs[2].A.rotation *= 1.5;
  const CalibrationResult r = Solve(method(), sim.problem);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("pairs[2].A"), std::string::npos) << r.message;
}

TEST_P(SolverProperties, RejectsReflectionNamingThePair) {
  Simulation sim = PaperData(10, NoiseCase::kNone);
  sim.problem.pairs[4].B.rotation.col(0) *= -1.0;
  const CalibrationResult r = Solve(method(), sim.problem);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("pairs[4].B"), std::string::npos) << r.message;
}

INSTANTIATE_TEST_SUITE_P(AllMethods, SolverProperties, ::testing::ValuesIn(AllMethods()),
                         [](const ::testing::TestParamInfo<MethodInfo>& info) {
                           std::string name = info.param.name;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace axzb
