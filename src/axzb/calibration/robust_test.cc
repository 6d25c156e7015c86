#include "axzb/calibration/robust.h"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "axzb/calibration/calibrate.h"
#include "axzb/model/metrics.h"
#include "axzb/simulation/outliers.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;
using testing::RotationErrorDeg;
using testing::TranslationError;

ContaminatedProblem Contaminated(int n, double fraction, uint64_t seed) {
  OutlierOptions o;
  o.fraction = fraction;
  o.seed = seed;
  return AddGrossOutliers(PaperData(n, NoiseCase::kOnBoth, seed).problem, o);
}

// |x - y| in units of the covariance C: sqrt(e^T C^-1 e).
double Mahalanobis(const CalibrationResult& a, const CalibrationResult& b) {
  const Eigen::Matrix<double, 12, 1> e = ErrorVector(a.X, a.Z, b.X, b.Z);
  return std::sqrt(e.dot(b.uncertainty->covariance.ldlt().solve(e)));
}

TEST(GrossOutliers, AreWhereTheySayAndFarOutsideTheNoise) {
  const Problem clean = PaperData(20, NoiseCase::kOnBoth, 3).problem;
  OutlierOptions o;
  o.fraction = 0.3;
  o.seed = 3;
  const ContaminatedProblem c = AddGrossOutliers(clean, o);
  int outliers = 0;
  for (int i = 0; i < 20; ++i) {
    const PosePair &p = c.problem.pairs[i], &q = clean.pairs[i];
    const double moved = std::max(RotationErrorDeg(p.A, q.A), RotationErrorDeg(p.B, q.B)) +
                         std::max(TranslationError(p.A, q.A), TranslationError(p.B, q.B));
    if (c.is_outlier[i]) {
      ++outliers;
      EXPECT_GE(moved, 10.0);
    } else {
      EXPECT_EQ(moved, 0.0);
    }
  }
  EXPECT_EQ(outliers, 6);
}

TEST(Robust, FindsTheInliersWith30PercentOutliers) {
  const Simulation sim = PaperData(20, NoiseCase::kOnBoth, 5);
  OutlierOptions o;
  o.fraction = 0.3;
  o.seed = 5;
  const ContaminatedProblem c = AddGrossOutliers(sim.problem, o);
  for (bool with_model : {true, false}) {
    SCOPED_TRACE(with_model ? "noise model given" : "noise model estimated");
    Problem p = c.problem;
    if (!with_model) p.noise.reset();
    const CalibrationResult r = SolveRobust(Method::kMl, p);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_TRUE(r.inliers.has_value());
    std::vector<bool> expected = c.is_outlier;
    expected.flip();
    EXPECT_EQ(*r.inliers, expected);
    EXPECT_EQ(r.robust->inliers, 14);
    EXPECT_EQ(r.robust->outliers, 6);
    EXPECT_EQ(r.robust->noise_estimated, !with_model);
    // As accurate as clean data of 14 stations: within a degree and a few mm.
    EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), 0.5);
    EXPECT_LT(RotationErrorDeg(r.Z, sim.Z_true), 0.5);
    EXPECT_LT(TranslationError(r.X, sim.X_true), 5.0);
    EXPECT_LT(TranslationError(r.Z, sim.Z_true), 5.0);
    ASSERT_FALSE(r.warnings.empty());
    bool listed = false;
    for (const std::string& w : r.warnings) listed |= w.find("6 of 20 pairs judged outliers") != std::string::npos;
    EXPECT_TRUE(listed);
  }
}

TEST(Robust, EqualsThePlainSolveOnCleanData) {
  for (uint64_t seed : {1, 2, 3}) {
    const Problem p = PaperData(20, NoiseCase::kOnBoth, seed).problem;
    const CalibrationResult plain = Solve(Method::kMl, p);
    const CalibrationResult robust = SolveRobust(Method::kMl, p);
    ASSERT_TRUE(plain.ok() && robust.ok()) << robust.message;
    EXPECT_EQ(*robust.inliers, std::vector<bool>(20, true));
    EXPECT_LT(Mahalanobis(robust, plain), 0.05);
    EXPECT_TRUE(robust.warnings.empty());
  }
}

TEST(Robust, IsDeterministic) {
  const ContaminatedProblem c = Contaminated(25, 0.2, 8);
  const CalibrationResult a = SolveRobust(Method::kMl, c.problem);
  const CalibrationResult b = SolveRobust(Method::kMl, c.problem);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a.X.ToMatrix(), b.X.ToMatrix());
  EXPECT_EQ(a.Z.ToMatrix(), b.Z.ToMatrix());
  EXPECT_EQ(*a.inliers, *b.inliers);
  EXPECT_EQ(a.robust->samples, b.robust->samples);
  EXPECT_EQ(a.robust->rounds, b.robust->rounds);
  // Another seed samples differently and finds the same consensus.
  RobustOptions other;
  other.seed = 99;
  const CalibrationResult c2 = SolveRobust(Method::kMl, c.problem, {}, other);
  ASSERT_TRUE(c2.ok());
  EXPECT_EQ(*c2.inliers, *a.inliers);
}

TEST(Robust, WrapsEveryMethod) {
  const ContaminatedProblem c = Contaminated(20, 0.2, 4);
  std::vector<bool> expected = c.is_outlier;
  expected.flip();
  for (Method m : {Method::kKronecker, Method::kDornaika, Method::kShah, Method::kZhuang}) {
    SCOPED_TRACE(MethodToString(m));
    const CalibrationResult r = SolveRobust(m, c.problem);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(*r.inliers, expected);
  }
}

TEST(Robust, CalibrateRobustReportsInliersAndJudgesOnlyThem) {
  const ContaminatedProblem c = Contaminated(20, 0.2, 6);
  CalibrateOptions o;
  o.robust = true;
  const CalibrationReport r = Calibrate(c.problem, o);
  ASSERT_TRUE(r.result.ok()) << r.result.message;
  ASSERT_TRUE(r.result.inliers.has_value());
  EXPECT_EQ(r.diagnostics.num_used, 16);
  EXPECT_EQ(r.result.residuals.size(), 20u);
  for (const std::string& w : r.result.warnings) {
    EXPECT_EQ(w.find("likely outlier"), std::string::npos) << w;
  }
  // Without --robust the same data are flagged by the diagnostics.
  const CalibrationReport plain = Calibrate(c.problem);
  ASSERT_TRUE(plain.result.ok());
  EXPECT_FALSE(plain.result.inliers.has_value());
  bool flagged = false;
  for (const std::string& w : plain.result.warnings) flagged |= w.find("likely outlier") != std::string::npos;
  EXPECT_TRUE(flagged);
}

TEST(Robust, RejectsBadInputCleanly) {
  EXPECT_EQ(SolveRobust(Method::kMl, PaperData(3, NoiseCase::kOnA).problem).status, Status::kTooFewPairs);
  const CalibrationResult few = SolveRobust(Method::kMl, PaperData(3, NoiseCase::kOnA).problem);
  EXPECT_NE(few.message.find("at least 4"), std::string::npos) << few.message;
  Problem p = PaperData(10, NoiseCase::kOnA).problem;
  p.pairs[5].A.translation.z() = INFINITY;
  const CalibrationResult bad = SolveRobust(Method::kMl, p);
  EXPECT_EQ(bad.status, Status::kInvalidInput);
  EXPECT_NE(bad.message.find("pairs[5].A"), std::string::npos) << bad.message;
  Problem one_axis;
  one_axis.pairs = testing::SingleAxisPairs(8);
  EXPECT_EQ(SolveRobust(Method::kMl, one_axis).status, Status::kDegenerate);
  RobustOptions o;
  o.inlier_probability = 1.0;
  EXPECT_EQ(SolveRobust(Method::kMl, PaperData(10, NoiseCase::kOnA).problem, {}, o).status,
            Status::kInvalidOptions);
  o = RobustOptions();
  o.max_samples = 0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  CalibrateOptions c;
  c.robust = true;
  c.robust_options.loss_scale = -1;
  EXPECT_EQ(Calibrate(PaperData(10, NoiseCase::kOnA).problem, c).result.status, Status::kInvalidOptions);
}

TEST(Robust, NoConsensusIsAnError) {
  Problem p = PaperData(15, NoiseCase::kOnBoth, 2).problem;
  for (NoiseLevel* level : {&p.noise->A, &p.noise->B}) {
    level->rotation_rad *= 1e-4;  // far below the data's noise: nothing agrees
    level->translation *= 1e-4;
  }
  const CalibrationResult r = SolveRobust(Method::kMl, p);
  EXPECT_EQ(r.status, Status::kDegenerate);
  EXPECT_NE(r.message.find("no consensus"), std::string::npos) << r.message;
}

TEST(MlLoss, RobustLossResistsAnOutlierAndNoneChangesNothing) {
  const Simulation sim = PaperData(20, NoiseCase::kOnBoth, 10);
  Problem p = sim.problem;
  p.pairs[4].A.translation.x() += 40.0;
  const CalibrationResult plain = Solve(Method::kMl, p);
  MlOptions o;
  o.loss = MlLoss::kCauchy;
  const CalibrationResult robust = SolveMl(p, o);
  ASSERT_TRUE(plain.ok() && robust.ok());
  EXPECT_LT(TranslationError(robust.Z, sim.Z_true), 0.5 * TranslationError(plain.Z, sim.Z_true));
  MlOptions none;
  none.loss = MlLoss::kNone;
  const CalibrationResult same = SolveMl(p, none);
  EXPECT_EQ(same.X.ToMatrix(), plain.X.ToMatrix());
  EXPECT_EQ(same.Z.ToMatrix(), plain.Z.ToMatrix());
  EXPECT_EQ(StringToMlLoss(MlLossToString(MlLoss::kHuber)), MlLoss::kHuber);
  EXPECT_FALSE(StringToMlLoss("tukey").has_value());
  o.loss_scale = 0.0;
  EXPECT_EQ(SolveMl(p, o).status, Status::kInvalidOptions);
}

}  // namespace
}  // namespace axzb
