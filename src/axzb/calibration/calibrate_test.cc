#include "axzb/calibration/calibrate.h"

#include <gtest/gtest.h>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/model/metrics.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;
using testing::RotationErrorDeg;
using testing::TranslationError;

TEST(Calibrate, SolvesAndAttachesResiduals) {
  const Simulation sim = PaperData(10, NoiseCase::kNone);
  const CalibrationReport report = Calibrate(sim.problem);
  ASSERT_TRUE(report.result.ok()) << report.result.message;
  ASSERT_EQ(report.result.residuals.size(), 10u);
  EXPECT_LT(RmsResidual(report.result.residuals).translation, 1e-9);
  EXPECT_GT(report.solve_seconds, 0.0);
}

TEST(Calibrate, InvertedConventionsGiveTheSameAnswer) {
  const Simulation sim = PaperData(10, NoiseCase::kOnBoth);
  Problem inverted = sim.problem;
  for (PosePair& p : inverted.pairs) {
    p.A = p.A.Inverse();  // camera_from_world, as OpenCV and PnP give it
    p.B = p.B.Inverse();  // flange_from_base
  }
  CalibrateOptions o;
  o.invert_A = true;
  o.invert_B = true;
  const CalibrationReport a = Calibrate(sim.problem);
  const CalibrationReport b = Calibrate(inverted, o);
  ASSERT_TRUE(a.result.ok() && b.result.ok());
  EXPECT_LT(RotationErrorDeg(a.result.X, b.result.X), 1e-9);
  EXPECT_LT(TranslationError(a.result.Z, b.result.Z), 1e-9);
}

TEST(Calibrate, RoundedInputIsSnappedOntoSO3) {
  Simulation sim = PaperData(10, NoiseCase::kNone);
  for (PosePair& p : sim.problem.pairs) {
    p.A.rotation = (p.A.rotation * 1e5).array().round() / 1e5;  // 5 digits, as printed
    p.B.rotation = (p.B.rotation * 1e5).array().round() / 1e5;
  }
  const CalibrationReport r = Calibrate(sim.problem);
  ASSERT_TRUE(r.result.ok()) << r.result.message;
  EXPECT_LT(RotationErrorDeg(r.result.X, sim.X_true), 0.01);
}

TEST(Calibrate, ValidatesBeforeSolving) {
  Simulation sim = PaperData(10, NoiseCase::kNone);
  sim.problem.noise = NoiseModel{};
  sim.problem.noise->A.rotation_rad = -1.0;
  EXPECT_EQ(Calibrate(sim.problem).result.status, Status::kInvalidInput);
  CalibrateOptions o;
  o.repeat = 0;
  EXPECT_EQ(Calibrate(PaperData(5, NoiseCase::kNone).problem, o).result.status,
            Status::kInvalidOptions);
}

// Rotations about one axis only leave the translation of X along it (and
// Z's with it) undetermined: an error naming the direction, never an ok
// result with a small residual, whatever the method.
TEST(Calibrate, UndeterminedXOrZIsAnErrorNamingTheDirection) {
  Rng rng(12);
  const Rigid3 start(ExpSO3(Eigen::Vector3d(0.4, -1.1, 0.7)), Eigen::Vector3d(500, 100, 300));
  Problem one_axis;
  const NoiseLevel sigma{0.05 * kRadPerDeg, 0.05};
  for (int i = 0; i < 12; ++i) {
    const Rigid3 turn(ExpSO3(Eigen::Vector3d(0, 0, rng.Uniform(-1.5, 1.5))),
                      Eigen::Vector3d(rng.Uniform(-200, 200), rng.Uniform(-200, 200), 0));
    const Rigid3 base_from_flange = turn * start;
    const Rigid3 world_from_camera = PaperZ() * base_from_flange * PaperX().Inverse();
    one_axis.pairs.push_back({Perturb(world_from_camera, sigma, NoiseDistribution::kGaussian, rng),
                              Perturb(base_from_flange, sigma, NoiseDistribution::kGaussian, rng)});
  }
  one_axis.noise = NoiseModel{sigma, sigma};
  for (Method m : {Method::kMl, Method::kKronecker, Method::kShah, Method::kDornaikaLm}) {
    CalibrateOptions o;
    o.method = m;
    const CalibrationReport r = Calibrate(one_axis, o);
    EXPECT_EQ(r.result.status, Status::kDegenerate) << MethodToString(m) << ": " << r.result.message;
    EXPECT_NE(r.result.message.find("not determined"), std::string::npos) << r.result.message;
    EXPECT_NE(r.result.message.find("one axis"), std::string::npos) << r.result.message;
  }
  // The same robot with a second axis of rotation is determined.
  Problem two_axes = one_axis;
  for (int i = 0; i < 4; ++i) {
    const Rigid3 tilt(ExpSO3(Eigen::Vector3d(rng.Uniform(-0.6, 0.6), rng.Uniform(-0.6, 0.6), 0)),
                      Eigen::Vector3d::Zero());
    const Rigid3 base_from_flange = tilt * start;
    two_axes.pairs.push_back({PaperZ() * base_from_flange * PaperX().Inverse(), base_from_flange});
  }
  const CalibrationReport ok = Calibrate(two_axes);
  EXPECT_TRUE(ok.result.ok()) << ok.result.message;
}

// A method that ignores the noise model and lands far from the maximum-
// likelihood estimate says so and names ml; ml and noise-free data do not.
TEST(Calibrate, AMethodFarFromMlWarnsAndNamesMl) {
  const Simulation sim = PaperData(10, NoiseCase::kOnBoth, 3);
  const auto warns = [](const CalibrationReport& r) {
    for (const std::string& w : r.result.warnings) {
      if (w.find("from the maximum-likelihood estimate") != std::string::npos) return true;
    }
    return false;
  };
  int far = 0;
  for (Method m : {Method::kKronecker, Method::kShah, Method::kZhuang, Method::kLi, Method::kDornaika}) {
    CalibrateOptions o;
    o.method = m;
    const CalibrationReport r = Calibrate(sim.problem, o);
    ASSERT_TRUE(r.result.ok()) << r.result.message;
    far += warns(r);
    for (const std::string& w : r.result.warnings) {
      if (w.find("from the maximum-likelihood estimate") != std::string::npos) {
        EXPECT_NE(w.find("ml"), std::string::npos) << w;
      }
    }
    o.method = m;
    EXPECT_FALSE(warns(Calibrate(PaperData(10, NoiseCase::kNone, 3).problem, o))) << MethodToString(m);
  }
  EXPECT_GE(far, 1);
  EXPECT_FALSE(warns(Calibrate(sim.problem)));
}

// Three stations without a noise model: solved, with a warning that the
// noise (and so the uncertainty) cannot be judged from the residuals.
TEST(Calibrate, ThreeStationsWithoutANoiseModelAreSolvedWithAWarning) {
  Simulation sim = PaperData(3, NoiseCase::kOnBoth, 2);
  sim.problem.noise.reset();
  for (Method m : {Method::kMl, Method::kKronecker}) {
    CalibrateOptions o;
    o.method = m;
    const CalibrationReport r = Calibrate(sim.problem, o);
    ASSERT_TRUE(r.result.ok()) << MethodToString(m) << ": " << r.result.message;
    EXPECT_LT(RotationErrorDeg(r.result.X, sim.X_true), 5.0) << MethodToString(m);
    bool warned = false;
    for (const std::string& w : r.result.warnings) warned |= w.find("3 pairs without a noise model") != std::string::npos;
    EXPECT_TRUE(warned) << MethodToString(m);
  }
}

// Repeating the solve (for timing) changes nothing in the result.
TEST(Calibrate, RepeatGivesTheSameResult) {
  const Problem problem = PaperData(10, NoiseCase::kOnA).problem;
  CalibrateOptions o;
  const CalibrationReport once = Calibrate(problem, o);
  o.repeat = 5;
  const CalibrationReport repeated = Calibrate(problem, o);
  ASSERT_TRUE(once.result.ok() && repeated.result.ok());
  EXPECT_EQ(once.result.X.ToMatrix(), repeated.result.X.ToMatrix());
  EXPECT_EQ(once.result.Z.ToMatrix(), repeated.result.Z.ToMatrix());
  EXPECT_GT(repeated.solve_seconds, 0.0);  // measured
}

}  // namespace
}  // namespace axzb
