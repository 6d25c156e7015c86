#include "axzb/images/synthetic.h"

#include <gtest/gtest.h>

#include "axzb/core/so3.h"
#include "axzb/model/observability.h"

namespace axzb {
namespace {

std::vector<Eigen::Matrix3d> SyntheticFlangeRotations(const SyntheticImages& s, int first, int last) {
  std::vector<Eigen::Matrix3d> r;
  for (int i = first; i < last; ++i) r.push_back(s.stations[i].base_from_flange.rotation);
  return r;
}

// Each view's observations are its true pixels (up to the noise) and its
// robot pose is the one the truth implies.
void ExpectConsistent(const SyntheticImages& s) {
  for (size_t i = 0; i < s.stations.size(); ++i) {
    EXPECT_LT((CameraFromTarget(s.setup, s.X, s.Z, s.true_base_from_flange[i]).ToMatrix() -
               s.camera_from_target[i].ToMatrix())
                  .norm(),
              1e-6);
    const std::vector<Eigen::Vector2d> u = ProjectPoints(s.camera, s.camera_from_target[i], s.target.Points());
    for (size_t k = 0; k < u.size(); ++k) {
      EXPECT_GE(u[k].x(), 0.0);
      EXPECT_LE(u[k].x(), s.camera.width - 1.0);
    }
  }
}

TEST(SyntheticImages, SharedOrientationsAndPureTranslations) {
  for (CameraSetup setup : {CameraSetup::kEyeInHand, CameraSetup::kEyeToHand}) {
    SyntheticImagesOptions o;
    o.setup = setup;
    o.stations = 12;
    o.motion.shared_stations = 8;
    o.motion.shared_orientations = 2;
    const SyntheticImages s = MakeSyntheticImages(o);
    ASSERT_EQ(s.stations.size(), 12u);
    ExpectConsistent(s);
    EXPECT_EQ(SummarizeMotion(SyntheticFlangeRotations(s, 0, 8)).distinct_orientations, 2);
    EXPECT_GE(SummarizeMotion(SyntheticFlangeRotations(s, 0, 12)).distinct_orientations, 6);
    // Stations of one orientation differ by a translation.
    EXPECT_GT((s.stations[0].base_from_flange.translation - s.stations[2].base_from_flange.translation).norm(), 1.0);
    o.motion.shared_stations = 12;
    o.motion.shared_orientations = 1;
    EXPECT_EQ(SummarizeMotion(SyntheticFlangeRotations(MakeSyntheticImages(o), 0, 12)).distinct_orientations, 1);
  }
}

TEST(SyntheticImages, ParallelAxes) {
  for (CameraSetup setup : {CameraSetup::kEyeInHand, CameraSetup::kEyeToHand}) {
    SyntheticImagesOptions o;
    o.setup = setup;
    o.stations = 10;
    o.motion.parallel_axes = true;
    const SyntheticImages s = MakeSyntheticImages(o);
    ASSERT_EQ(s.stations.size(), 10u);
    ExpectConsistent(s);
    const MotionSummary m = SummarizeMotion(SyntheticFlangeRotations(s, 0, 10));
    EXPECT_LT(m.axis_spread_deg, 1e-6);
    EXPECT_GT(m.max_relative_rotation_deg, 10.0);
  }
}

// With a robot with kinematic errors, the reported poses are near the true
// ones (millimetres, hundredths of a degree), not equal, and the views are
// still those of the truth.
TEST(SyntheticImages, RobotWithKinematicErrors) {
  for (CameraSetup setup : {CameraSetup::kEyeInHand, CameraSetup::kEyeToHand}) {
    SyntheticImagesOptions o;
    o.setup = setup;
    o.stations = 12;
    o.robot = SyntheticRobot();
    const SyntheticImages s = MakeSyntheticImages(o);
    ASSERT_EQ(s.stations.size(), 12u) << SetupToString(setup);
    ASSERT_EQ(s.joints.size(), 12u);
    ExpectConsistent(s);
    double sum_t = 0.0, sum_r = 0.0;
    for (size_t i = 0; i < s.stations.size(); ++i) {
      const Rigid3& reported = s.stations[i].base_from_flange;
      const Rigid3& truth = s.true_base_from_flange[i];
      sum_t += (reported.translation - truth.translation).squaredNorm();
      sum_r += LogSO3(truth.rotation.transpose() * reported.rotation).squaredNorm();
    }
    const double rms_t = std::sqrt(sum_t / s.stations.size());
    const double rms_r = std::sqrt(sum_r / s.stations.size()) * kDegPerRad;
    EXPECT_GT(rms_t, 0.05);
    EXPECT_LT(rms_t, 5.0);
    EXPECT_GT(rms_r, 0.001);
    EXPECT_LT(rms_r, 0.5);
  }
}

}  // namespace
}  // namespace axzb
