#include "axzb/calibration/calibrate.h"

#include <gtest/gtest.h>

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
