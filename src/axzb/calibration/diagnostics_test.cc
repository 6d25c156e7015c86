#include "axzb/calibration/diagnostics.h"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "axzb/calibration/calibrate.h"
#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;

// Stations at the given flange poses (base_from_flange), A_i = Z B_i X^-1,
// the paper's noise on A and B.
Problem FromFlangePoses(const std::vector<Rigid3>& base_from_flange, uint64_t seed) {
  Rng rng(seed);
  const NoiseLevel sigma{SimulationOptions().rotation_sigma_deg * kRadPerDeg,
                         SimulationOptions().translation_sigma};
  Problem p;
  for (const Rigid3& B : base_from_flange) {
    const Rigid3 world_from_camera = PaperZ() * B * PaperX().Inverse();
    p.pairs.push_back({Perturb(world_from_camera, sigma, NoiseDistribution::kGaussian, rng),
                       Perturb(B, sigma, NoiseDistribution::kGaussian, rng)});
  }
  p.noise = NoiseModel{sigma, sigma};
  return p;
}

Eigen::Vector3d UniformVector(Rng& rng, double half_width) {
  return half_width * Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
}

Diagnostics Diagnose(const Problem& p, const DiagnosticsOptions& o = {}) {
  const CalibrationResult fit = Solve(Method::kMl, p);
  EXPECT_TRUE(fit.ok()) << fit.message;
  const StatusOr<Diagnostics> d = ComputeDiagnostics(p, fit.X, fit.Z, o);
  EXPECT_TRUE(d.ok()) << d.check.message;
  return d.value;
}

std::string Joined(const std::vector<std::string>& warnings) {
  std::string all;
  for (const std::string& w : warnings) all += w + "\n";
  return all;
}

bool Has(const Diagnostics& d, const std::string& words) {
  return Joined(d.warnings).find(words) != std::string::npos;
}

TEST(Diagnostics, CleanDataMeasureWellAndWarnNothing) {
  for (NoiseCase c : {NoiseCase::kNone, NoiseCase::kOnA, NoiseCase::kOnB, NoiseCase::kOnBoth}) {
    for (int n : {5, 20, 60}) {
      SCOPED_TRACE("case " + std::to_string(int(c)) + ", n = " + std::to_string(n));
      const Diagnostics d = Diagnose(PaperData(n, c, 21).problem);
      EXPECT_TRUE(d.warnings.empty()) << Joined(d.warnings);
      EXPECT_EQ(d.num_pairs, n);
      EXPECT_EQ(d.num_used, n);
      EXPECT_EQ(d.residuals.size(), size_t(n));
      EXPECT_EQ(d.whitened.size(), size_t(n));
      EXPECT_GT(d.max_relative_rotation_deg, 30.0);
      EXPECT_GT(d.axis_spread_deg, 30.0);
      EXPECT_NEAR(d.dominant_axis.norm(), 1.0, 1e-12);
      EXPECT_TRUE(std::isfinite(d.information_condition));
      EXPECT_GT(d.information_condition, 1.0);
      EXPECT_LT(d.X.ratio, 10.0);
      EXPECT_LT(d.Z.ratio, 10.0);
      EXPECT_EQ(d.noise_estimated, c == NoiseCase::kNone);  // an all-zero model gives no scale
      if (c != NoiseCase::kNone) {
        EXPECT_GT(d.noise_model_ratio, 0.5);
        EXPECT_LT(d.noise_model_ratio, 2.0);
      }
    }
  }
}

TEST(Diagnostics, WithoutNoiseModelUsesTheResiduals) {
  Problem p = PaperData(20, NoiseCase::kOnBoth, 4).problem;
  p.noise.reset();
  const Diagnostics d = Diagnose(p);
  EXPECT_TRUE(d.warnings.empty()) << Joined(d.warnings);
  EXPECT_TRUE(d.noise_estimated);
  EXPECT_EQ(d.noise_model_ratio, 0.0);
  // The median whitened residual of a robust scale is near the chi-6 median.
  EXPECT_GT(d.median_whitened, 1.0);
  EXPECT_LT(d.median_whitened, 4.0);
}

TEST(Diagnostics, FewPairs) {
  const Diagnostics d = Diagnose(PaperData(4, NoiseCase::kOnBoth, 2).problem);
  EXPECT_TRUE(Has(d, "only 4 pairs")) << Joined(d.warnings);
  EXPECT_EQ(d.warnings.size(), 1u) << Joined(d.warnings);
}

TEST(Diagnostics, SmallRotations) {
  Rng rng(5);
  std::vector<Rigid3> poses;
  const Eigen::Matrix3d base = ExpSO3(Eigen::Vector3d(0.4, -1.1, 0.7));
  for (int i = 0; i < 15; ++i) {
    poses.emplace_back(base * ExpSO3(kRadPerDeg * UniformVector(rng, 1.5)),
                       Eigen::Vector3d(400, 0, 300) + UniformVector(rng, 200));
  }
  const Diagnostics d = Diagnose(FromFlangePoses(poses, 6));
  EXPECT_LT(d.max_relative_rotation_deg, 5.0);
  EXPECT_TRUE(Has(d, "rotations are small")) << Joined(d.warnings);
}

TEST(Diagnostics, NearlyOneAxis) {
  // The robot turns about its base axis (joint 1) with the other joints
  // nearly still: the flange wobbles by 1 degree and 2 mm.
  Rng rng(8);
  std::vector<Rigid3> poses;
  const Rigid3 start(ExpSO3(Eigen::Vector3d(0.4, -1.1, 0.7)), Eigen::Vector3d(500, 100, 300));
  for (int i = 0; i < 15; ++i) {
    const Rigid3 turn(ExpSO3(Eigen::Vector3d(0, 0, rng.Uniform(-2.5, 2.5))), Eigen::Vector3d::Zero());
    const Rigid3 wobble(ExpSO3(kRadPerDeg * UniformVector(rng, 1.0)), UniformVector(rng, 2.0));
    poses.push_back(turn * start * wobble);
  }
  const Diagnostics d = Diagnose(FromFlangePoses(poses, 9));
  EXPECT_LT(d.axis_spread_deg, 5.0);
  const Eigen::Vector3d flange_axis = start.rotation.transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_GT(std::abs(d.dominant_axis.dot(flange_axis)), 0.99);
  EXPECT_GT(d.X.ratio, 10.0);
  EXPECT_GT(d.Z.ratio, 10.0);
  EXPECT_TRUE(Has(d, "rotations are about nearly one axis")) << Joined(d.warnings);
  EXPECT_TRUE(Has(d, "the rotation of X about")) << Joined(d.warnings);
  EXPECT_TRUE(Has(d, "the rotation of Z about")) << Joined(d.warnings);
  EXPECT_FALSE(Has(d, "rotations are small")) << Joined(d.warnings);
  // The weak directions: the turning axis, in the flange frame for X and
  // the base frame for Z.
  EXPECT_GT(std::abs(d.X.worst_axis.dot(flange_axis)), 0.95);
  EXPECT_GT(std::abs(d.Z.worst_axis.z()), 0.95);
}

TEST(Diagnostics, MotionAboutOneAxisWithFreeTranslationsIsStillDetermined) {
  // Rotations about one flange axis but translations all over the working
  // volume: the translations then fix the rotation about that axis (the
  // axis spread alone would be a false alarm), so rule 3 stays silent.
  Rng rng(8);
  std::vector<Rigid3> poses;
  const Eigen::Matrix3d base = ExpSO3(Eigen::Vector3d(0.4, -1.1, 0.7));
  for (int i = 0; i < 15; ++i) {
    poses.emplace_back(base * ExpSO3(Eigen::Vector3d(0, 0, rng.Uniform(-2.5, 2.5))) *
                           ExpSO3(kRadPerDeg * UniformVector(rng, 1.0)),
                       Eigen::Vector3d(400, 0, 300) + UniformVector(rng, 200));
  }
  const Diagnostics d = Diagnose(FromFlangePoses(poses, 9));
  EXPECT_LT(d.axis_spread_deg, 5.0);
  EXPECT_LT(std::max(d.X.ratio, d.Z.ratio), 10.0);
  EXPECT_FALSE(Has(d, "about nearly one axis")) << Joined(d.warnings);
}

TEST(Diagnostics, OutlierPairIsNamed) {
  Simulation sim = PaperData(20, NoiseCase::kOnBoth, 3);
  sim.problem.pairs[7].A.rotation = sim.problem.pairs[7].A.rotation * ExpSO3(Eigen::Vector3d(0, 0.3, 0));
  const Diagnostics d = Diagnose(sim.problem);
  EXPECT_TRUE(Has(d, "pairs[7] (")) << Joined(d.warnings);
  EXPECT_TRUE(Has(d, "likely outlier")) << Joined(d.warnings);
  EXPECT_EQ(Joined(d.warnings).find("pairs[7]"), Joined(d.warnings).rfind("pairs["))
      << "only pair 7: " << Joined(d.warnings);
  // Judged without it (a robust solve's inliers), nothing is left to flag.
  DiagnosticsOptions o;
  o.use.assign(20, true);
  o.use[7] = false;
  const Diagnostics without = Diagnose(sim.problem, o);
  EXPECT_EQ(without.num_used, 19);
  EXPECT_FALSE(Has(without, "likely outlier")) << Joined(without.warnings);
}

TEST(Diagnostics, NoiseModelTooOptimisticOrTooPessimistic) {
  Problem p = PaperData(20, NoiseCase::kOnBoth, 12).problem;
  for (NoiseLevel* level : {&p.noise->A, &p.noise->B}) {
    level->rotation_rad /= 10;
    level->translation /= 10;
  }
  const Diagnostics optimistic = Diagnose(p);
  EXPECT_GT(optimistic.noise_model_ratio, 3.0);
  EXPECT_TRUE(Has(optimistic, "x what the noise model predicts")) << Joined(optimistic.warnings);
  for (NoiseLevel* level : {&p.noise->A, &p.noise->B}) {
    level->rotation_rad *= 100;
    level->translation *= 100;
  }
  const Diagnostics pessimistic = Diagnose(p);
  EXPECT_LT(pessimistic.noise_model_ratio, 1.0 / 3.0);
  EXPECT_TRUE(Has(pessimistic, "smaller than the noise model predicts")) << Joined(pessimistic.warnings);
}

TEST(Diagnostics, InvertedConventionIsDetected) {
  const Simulation sim = PaperData(15, NoiseCase::kOnBoth, 14);
  Problem inverted_A = sim.problem, inverted_B = sim.problem, inverted_both = sim.problem;
  for (PosePair& p : inverted_A.pairs) p.A = p.A.Inverse();
  for (PosePair& p : inverted_B.pairs) p.B = p.B.Inverse();
  for (PosePair& p : inverted_both.pairs) {
    p.A = p.A.Inverse();
    p.B = p.B.Inverse();
  }
  DiagnosticsOptions cli;
  cli.caller = Caller::kCli;
  for (const Problem* p : {&inverted_A, &inverted_B}) {
    const Diagnostics d = Diagnose(*p, cli);
    EXPECT_TRUE(Has(d, "the A_i or the B_i look inverted")) << Joined(d.warnings);
    EXPECT_TRUE(Has(d, "try --invert-A")) << Joined(d.warnings);
    EXPECT_TRUE(Has(d, "try --invert-B")) << Joined(d.warnings);
    // The advice in the words of the interface the user called.
    EXPECT_TRUE(Has(Diagnose(*p), "try invert_A = true")) << Joined(Diagnose(*p).warnings);
    DiagnosticsOptions python;
    python.caller = Caller::kPython;
    EXPECT_TRUE(Has(Diagnose(*p, python), "try invert_B=True"));
    EXPECT_LT(std::min(d.convention.invert_A, d.convention.invert_B), 0.1 * d.convention.as_given);
  }
  // Either inversion fixes the data: one gives X and Z, the other swaps them.
  const CalibrationResult fixed_by_B = Solve(Method::kMl, [&] {
    Problem p = inverted_A;
    for (PosePair& pair : p.pairs) pair.B = pair.B.Inverse();
    return p;
  }());
  ASSERT_TRUE(fixed_by_B.ok());
  EXPECT_LT(testing::RotationErrorDeg(fixed_by_B.X, sim.Z_true), 1.0);
  EXPECT_LT(testing::RotationErrorDeg(fixed_by_B.Z, sim.X_true), 1.0);
  DiagnosticsOptions already = cli;
  already.inverted_A = true;
  EXPECT_TRUE(Has(Diagnose(inverted_A, already), "drop --invert-A"));
  // Both inverted is a valid problem (X and Z swapped): undetectable.
  const Diagnostics both = Diagnose(inverted_both);
  EXPECT_FALSE(Has(both, "look inverted")) << Joined(both.warnings);
  EXPECT_TRUE(both.warnings.empty()) << Joined(both.warnings);
}

// Rule 7: the input read wrongly on one side is named, with the fix, and
// data read rightly are not accused.
TEST(Diagnostics, MisreadInputIsNamedWithTheFix) {
  const Simulation sim = PaperData(15, NoiseCase::kOnBoth, 21);
  const auto diagnose = [](const Problem& p) {
    const CalibrationResult fit = Solve(Method::kKronecker, p);
    const StatusOr<Diagnostics> d = ComputeDiagnostics(p, fit.X, fit.Z);
    EXPECT_TRUE(d.ok()) << d.check.message;
    return d.value;
  };
  Problem transposed = sim.problem, w_last = sim.problem, units = sim.problem;
  for (PosePair& p : transposed.pairs) p.B.rotation.transposeInPlace();
  for (PosePair& p : w_last.pairs) {
    // A file of (x, y, z, w) read as (w, x, y, z).
    const Eigen::Quaterniond q(p.A.rotation);
    p.A.rotation = Eigen::Quaterniond(q.x(), q.y(), q.z(), q.w()).normalized().toRotationMatrix();
  }
  for (PosePair& p : units.pairs) p.A.translation *= 0.001;  // A in metres, B in millimetres
  const Diagnostics t = diagnose(transposed), q = diagnose(w_last), u = diagnose(units);
  EXPECT_TRUE(Has(t, "rotation blocks of the B_i look transposed")) << Joined(t.warnings);
  EXPECT_TRUE(Has(q, "rotations of the A_i look like quaternions read in the wrong order"))
      << Joined(q.warnings);
  EXPECT_TRUE(Has(u, "different length units")) << Joined(u.warnings);
  EXPECT_FALSE(Has(t, "quaternions") || Has(t, "length units")) << Joined(t.warnings);
  EXPECT_FALSE(Has(u, "transposed") || Has(u, "quaternions")) << Joined(u.warnings);
  const Diagnostics clean = diagnose(sim.problem);
  EXPECT_FALSE(Has(clean, "transposed") || Has(clean, "quaternions") || Has(clean, "length units"))
      << Joined(clean.warnings);
  // The repair named is the one that fits: applying it restores the data.
  Problem repaired = units;
  for (PosePair& p : repaired.pairs) p.A.translation *= 1000.0;
  EXPECT_FALSE(Has(diagnose(repaired), "length units"));
}

TEST(Diagnostics, RejectsBadInputAndOptions) {
  const Simulation sim = PaperData(10, NoiseCase::kOnA);
  Rigid3 bad = sim.X_true;
  bad.translation.x() = std::nan("");
  EXPECT_EQ(ComputeDiagnostics(sim.problem, bad, sim.Z_true).check.status, Status::kInvalidInput);
  Problem broken = sim.problem;
  broken.pairs[3].B.rotation *= 2.0;
  const StatusOr<Diagnostics> r = ComputeDiagnostics(broken, sim.X_true, sim.Z_true);
  EXPECT_EQ(r.check.status, Status::kInvalidInput);
  EXPECT_NE(r.check.message.find("pairs[3].B"), std::string::npos) << r.check.message;
  EXPECT_EQ(ComputeDiagnostics(PaperData(2, NoiseCase::kOnA).problem, sim.X_true, sim.Z_true).check.status,
            Status::kTooFewPairs);
  DiagnosticsOptions o;
  o.use = {true, false};
  EXPECT_EQ(ComputeDiagnostics(sim.problem, sim.X_true, sim.Z_true, o).check.status, Status::kInvalidInput);
  o.use.assign(10, false);
  EXPECT_EQ(ComputeDiagnostics(sim.problem, sim.X_true, sim.Z_true, o).check.status, Status::kTooFewPairs);
  o = DiagnosticsOptions();
  o.outlier_ratio = -1.0;
  EXPECT_EQ(ComputeDiagnostics(sim.problem, sim.X_true, sim.Z_true, o).check.status, Status::kInvalidOptions);
}

TEST(Diagnostics, CalibrateAttachesThemToEveryResult) {
  Problem p = PaperData(12, NoiseCase::kOnBoth, 6).problem;
  for (PosePair& pair : p.pairs) pair.A = pair.A.Inverse();
  for (Method m : {Method::kKronecker, Method::kMl, Method::kShah}) {
    CalibrateOptions o;
    o.method = m;
    const CalibrationReport r = Calibrate(p, o);
    ASSERT_TRUE(r.result.ok()) << r.result.message;
    EXPECT_EQ(r.diagnostics.num_pairs, 12);
    EXPECT_NE(Joined(r.result.warnings).find("look inverted"), std::string::npos)
        << Joined(r.result.warnings);
  }
  CalibrateOptions fixed;
  fixed.invert_A = true;
  const CalibrationReport r = Calibrate(p, fixed);
  ASSERT_TRUE(r.result.ok());
  EXPECT_TRUE(r.result.warnings.empty()) << Joined(r.result.warnings);
}

}  // namespace
}  // namespace axzb
