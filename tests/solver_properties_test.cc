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

#include "axzb/calibration/solve.h"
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

// The problem's own symmetries (A_i X = Z B_i holds with X, Z replaced):
//   left:  A_i -> T A_i                   gives Z -> T Z, X unchanged;
//   right: B_i -> B_i S                   gives X -> X S, Z unchanged;
//   swap:  A_i -> inv(B_i), B_i -> inv(A_i) gives X -> inv(Z), Z -> inv(X).
// Which estimators honour them on noisy data (noise on A; with the noise
// model and without) follows from their objectives; the published ones
// that do not are named here and in the README ("Methods").
struct Symmetries {
  // Rotation and translation equivariance under each symmetry.
  bool left_rotation, left_translation, right_rotation, right_translation, swap_rotation,
      swap_translation;
  // Agreement counted as honouring: rounding for closed forms, the
  // convergence tolerance for iterative methods.
  double tolerance_deg, relative_tolerance;
};

Symmetries ExpectedSymmetries(Method method) {
  switch (method) {
    // Total least squares mixes t_Z with the homogeneous coordinate of (11),
    // so a change of frame changes its answer (slightly).
    case Method::kKronecker:
    case Method::kKroneckerPaper: return {false, false, false, false, false, false, 1e-9, 1e-9};
    // Divides by the scalar part of R_A's quaternion: frame-dependent.
    case Method::kZhuang: return {false, false, false, false, false, false, 1e-9, 1e-9};
    // Rotations from sum ||a x - z b||^2, invariant under all three;
    // translations by least squares over (4), invariant on the left only.
    case Method::kDornaika:
    case Method::kShah: return {true, true, true, false, true, false, 1e-9, 1e-9};
    // Frobenius and Euclidean residuals of (3), (4): left-invariant.
    case Method::kDornaikaLm: return {true, true, false, false, false, false, 1e-5, 1e-6};
    case Method::kLi: return {true, true, false, false, false, false, 1e-9, 1e-9};
    case Method::kMpso: return {true, true, false, false, false, false, 1e-5, 1e-6};
    // The likelihood of noise on A is invariant under left and right
    // changes of frame; not under the swap, which moves the noise to B in
    // another perturbation convention.
    case Method::kMl: return {true, true, true, true, false, false, 1e-9, 1e-9};
  }
  return {};
}

TEST_P(SolverProperties, HonoursTheProblemsSymmetriesAsDocumented) {
  const Simulation sim = PaperData(15, NoiseCase::kOnA, 21, NoiseDistribution::kGaussian);
  const Symmetries expected = ExpectedSymmetries(method());
  const Rigid3 T(ExpSO3(Eigen::Vector3d(0.4, -0.9, 0.3)), Eigen::Vector3d(250.0, -400.0, 120.0));
  const Rigid3 S(ExpSO3(Eigen::Vector3d(-0.7, 0.2, 1.1)), Eigen::Vector3d(-30.0, 80.0, 45.0));
  const double length = CharacteristicLength(sim.problem.pairs);
  for (bool with_model : {true, false}) {
    SCOPED_TRACE(with_model ? "with the noise model" : "without a noise model");
    Problem base = sim.problem;
    if (!with_model) base.noise.reset();
    Problem left = base, right = base, swap = base;
    for (size_t i = 0; i < base.pairs.size(); ++i) {
      left.pairs[i].A = T * base.pairs[i].A;
      right.pairs[i].B = base.pairs[i].B * S;
      swap.pairs[i].A = base.pairs[i].B.Inverse();
      swap.pairs[i].B = base.pairs[i].A.Inverse();
    }
    if (swap.noise) std::swap(swap.noise->A, swap.noise->B);
    const CalibrationResult r = Solve(method(), base);
    const CalibrationResult rl = Solve(method(), left);
    const CalibrationResult rr = Solve(method(), right);
    const CalibrationResult rs = Solve(method(), swap);
    ASSERT_TRUE(r.ok() && rl.ok() && rr.ok() && rs.ok());
    const struct {
      const char* name;
      bool rotation, translation;
      Rigid3 X, X_expected, Z, Z_expected;
    } cases[] = {
        {"left", expected.left_rotation, expected.left_translation, rl.X, r.X, rl.Z, T * r.Z},
        {"right", expected.right_rotation, expected.right_translation, rr.X, r.X * S, rr.Z, r.Z},
        {"swap", expected.swap_rotation, expected.swap_translation, rs.X, r.Z.Inverse(), rs.Z,
         r.X.Inverse()},
    };
    for (const auto& c : cases) {
      SCOPED_TRACE(c.name);
      const double rotation = std::max(RotationErrorDeg(c.X, c.X_expected), RotationErrorDeg(c.Z, c.Z_expected));
      const double translation =
          std::max(TranslationError(c.X, c.X_expected), TranslationError(c.Z, c.Z_expected)) / length;
      if (c.rotation) {
        EXPECT_LT(rotation, expected.tolerance_deg);
      } else {
        EXPECT_GT(rotation, expected.tolerance_deg);  // the table above is the truth
      }
      if (c.translation) {
        EXPECT_LT(translation, expected.relative_tolerance);
      } else {
        EXPECT_GT(translation, expected.relative_tolerance);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllMethods, SolverProperties, ::testing::ValuesIn(AllMethods()),
                         [](const ::testing::TestParamInfo<MethodInfo>& info) {
                           std::string name = info.param.name;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace axzb

