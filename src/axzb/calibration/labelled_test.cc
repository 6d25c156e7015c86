#include "axzb/calibration/labelled.h"

#include <gtest/gtest.h>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/simulation/simulator.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::RotationErrorDeg;
using testing::TranslationError;

// A cell: num_x targets on the flange (X), num_z fixed cameras (Z), every
// camera seeing every target at each of n flange poses (eye-to-hand: A =
// camera_from_target = Z B X^-1), Gaussian noise on A.
struct Cell {
  LabelledProblem problem;
  std::vector<Rigid3> X, Z;
};

Cell MakeCell(int num_x, int num_z, int n, double rotation_sigma_deg, double translation_sigma,
              uint64_t seed) {
  Rng rng(seed);
  Cell cell;
  const auto random_pose = [&](double spread) {
    const Eigen::Vector3d w(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    const Eigen::Vector3d t(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    return Rigid3(ExpSO3(w), spread * t);
  };
  for (int x = 0; x < num_x; ++x) {
    cell.X.push_back(random_pose(0.2));
    cell.problem.x_labels.push_back("tag_" + std::to_string(x));
  }
  for (int z = 0; z < num_z; ++z) {
    cell.Z.push_back(random_pose(2.0));
    cell.problem.z_labels.push_back("cam_" + std::to_string(z));
  }
  const std::vector<Rigid3> flange =
      RandomFlangePoses(n, seed + 1, Eigen::Vector3d(-0.5, -0.5, 0.2), Eigen::Vector3d(0.5, 0.5, 0.8), 0.6);
  const NoiseLevel noise{rotation_sigma_deg * kRadPerDeg, translation_sigma};
  for (const Rigid3& B : flange) {
    for (int x = 0; x < num_x; ++x) {
      for (int z = 0; z < num_z; ++z) {
        const Rigid3 A = Perturb(cell.Z[z] * B * cell.X[x].Inverse(), noise, NoiseDistribution::kGaussian, rng);
        cell.problem.pairs.push_back({A, B, x, z});
      }
    }
  }
  cell.problem.noise = NoiseModel{noise, NoiseLevel{}};
  return cell;
}

TEST(Labelled, RecoversEveryUnknownOfACell) {
  const Cell cell = MakeCell(3, 2, 12, 0.1, 0.001, 5);
  const LabelledCalibrationReport r = CalibrateLabelled(cell.problem);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.X.size(), 3u);
  ASSERT_EQ(r.Z.size(), 2u);
  ASSERT_EQ(r.X_uncertainty.size(), 3u);
  for (int x = 0; x < 3; ++x) {
    EXPECT_LT(RotationErrorDeg(r.X[x], cell.X[x]), 5 * std::max(0.01, r.X_uncertainty[x].rotation_deg));
    EXPECT_LT(TranslationError(r.X[x], cell.X[x]), 5 * r.X_uncertainty[x].translation);
  }
  for (int z = 0; z < 2; ++z) {
    EXPECT_LT(RotationErrorDeg(r.Z[z], cell.Z[z]), 5 * std::max(0.01, r.Z_uncertainty[z].rotation_deg));
    EXPECT_LT(TranslationError(r.Z[z], cell.Z[z]), 5 * r.Z_uncertainty[z].translation);
  }
  EXPECT_EQ(r.graph.components, 1);
  EXPECT_EQ(r.graph.edges.size(), 6u);
  EXPECT_EQ(r.residuals.size(), cell.problem.pairs.size());
}

// The joint estimate of a shared unknown is better than any pair alone.
TEST(Labelled, AnUnknownSeenByMoreCamerasIsBetterDetermined) {
  const Cell cell = MakeCell(1, 4, 10, 0.2, 0.002, 9);
  const LabelledCalibrationReport joint = CalibrateLabelled(cell.problem);
  ASSERT_TRUE(joint.ok()) << joint.message;
  const CalibrationReport alone = Calibrate(PairProblem(cell.problem, 0, 0));
  ASSERT_TRUE(alone.result.ok());
  ASSERT_TRUE(alone.result.uncertainty.has_value());
  EXPECT_LT(joint.X_uncertainty[0].rotation_deg, 0.75 * alone.result.uncertainty->x_rotation_deg());
}

TEST(Labelled, ABadGraphIsAnErrorNamingTheUnknown) {
  Cell cell = MakeCell(2, 2, 6, 0.1, 0.001, 3);
  // A label used on both sides.
  LabelledProblem both = cell.problem;
  both.z_labels[1] = "tag_0";
  const LabelledCalibrationReport r1 = CalibrateLabelled(both);
  EXPECT_EQ(r1.status, Status::kInvalidInput);
  EXPECT_NE(r1.message.find("'tag_0' is used as an X"), std::string::npos) << r1.message;
  // An unknown with only two measurements.
  LabelledProblem few = cell.problem;
  few.x_labels.push_back("tag_9");
  few.pairs[0].x = 2;
  few.pairs[1].x = 2;
  const LabelledCalibrationReport r2 = CalibrateLabelled(few);
  EXPECT_EQ(r2.status, Status::kTooFewPairs);
  EXPECT_NE(r2.message.find("X 'tag_9' has only 2 measurements"), std::string::npos) << r2.message;
  // A method that solves one pair.
  CalibrateOptions shah;
  shah.method = Method::kShah;
  shah.caller = Caller::kCli;
  const LabelledCalibrationReport r3 = CalibrateLabelled(cell.problem, shah);
  EXPECT_EQ(r3.status, Status::kInvalidOptions);
  EXPECT_NE(r3.message.find("--method ml"), std::string::npos) << r3.message;
}

TEST(Labelled, OptionsItDoesNotImplementAreRefusedByName) {
  const Cell cell = MakeCell(2, 2, 6, 0.1, 0.001, 3);
  CalibrateOptions robust;
  robust.robust = true;
  robust.caller = Caller::kPython;
  const LabelledCalibrationReport r1 = CalibrateLabelled(cell.problem, robust);
  EXPECT_EQ(r1.status, Status::kInvalidOptions);
  EXPECT_EQ(r1.message, "robust=True is not available with labelled unknowns (x, z labels): solve without it");
  CalibrateOptions certify;
  certify.certify = true;
  certify.caller = Caller::kCli;
  EXPECT_EQ(CalibrateLabelled(cell.problem, certify).message,
            "--certify is not available with labelled unknowns (x, z labels): solve without it");
  CalibrateOptions repeat;
  repeat.repeat = 5;
  repeat.caller = Caller::kCli;
  EXPECT_EQ(CalibrateLabelled(cell.problem, repeat).message,
            "--repeat 5 is not available with labelled unknowns (x, z labels): solve once");
  EXPECT_TRUE(CalibrateLabelled(cell.problem).ok());
}

TEST(Labelled, ADisconnectedGraphIsSolvedPerComponentWithAWarning) {
  const Cell a = MakeCell(1, 1, 8, 0.1, 0.001, 4);
  const Cell b = MakeCell(1, 1, 8, 0.1, 0.001, 6);
  LabelledProblem both = a.problem;
  both.x_labels.push_back("tag_b");
  both.z_labels.push_back("cam_b");
  for (LabelledPair pair : b.problem.pairs) {
    pair.x = 1;
    pair.z = 1;
    both.pairs.push_back(pair);
  }
  const LabelledCalibrationReport r = CalibrateLabelled(both);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.graph.components, 2);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("2 components"), std::string::npos);
  EXPECT_LT(RotationErrorDeg(r.X[1], b.X[0]), 1.0);
  EXPECT_LT(RotationErrorDeg(r.Z[0], a.Z[0]), 1.0);
}

TEST(LabelledProblem, TyposAreWarnedAndNumberedLabelsAreNot) {
  LabelledProblem p;
  p.x_labels = {"tag_1", "tag_2"};
  p.z_labels = {"camera", "camrea"};
  for (int i = 0; i < 5; ++i) p.pairs.push_back({Rigid3(), Rigid3(), i % 2, 0});
  p.pairs.push_back({Rigid3(), Rigid3(), 0, 1});
  const std::vector<std::string> w = LabelTypoWarnings(p);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("'camrea' (1 measurements) differs by one character from 'camera' (5)"),
            std::string::npos)
      << w[0];
}

TEST(LabelledProblem, PerLabelNoiseOverridesTheDefault) {
  LabelledProblem p;
  p.x_labels = {"tag"};
  p.z_labels = {"cam_0", "cam_1"};
  p.pairs = {{Rigid3(), Rigid3(), 0, 0}, {Rigid3(), Rigid3(), 0, 1}};
  p.noise = NoiseModel{{0.01, 1.0}, {0.0, 0.0}};
  p.per_label["cam_1"].A = NoiseLevel{0.02, 2.0};
  p.per_label["tag"].B = NoiseLevel{0.03, 3.0};
  const NoiseModel n0 = *NoiseOfPair(p, 0), n1 = *NoiseOfPair(p, 1);
  EXPECT_EQ(n0.A.translation, 1.0);
  EXPECT_EQ(n0.B.translation, 3.0);
  EXPECT_EQ(n1.A.translation, 2.0);
  EXPECT_EQ(n1.B.translation, 3.0);
  p.per_label["nobody"].A = NoiseLevel{0.1, 0.1};
  EXPECT_NE(CheckLabelledProblem(p).message.find("'nobody' is not a label"), std::string::npos);
}

}  // namespace
}  // namespace axzb
