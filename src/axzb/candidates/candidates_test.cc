#include "axzb/candidates/candidates.h"

#include <cmath>

#include <gtest/gtest.h>

#include "axzb/core/so3.h"
#include "axzb/images/render.h"
#include "axzb/simulation/simulator.h"

namespace axzb {
namespace {

ViewConstraint Constraint(CameraSetup setup) {
  ViewConstraint c;
  c.setup = setup;
  c.camera.K << 1400, 0, 640, 0, 1400, 512, 0, 0, 1;
  c.camera.width = 1280;
  c.camera.height = 1024;
  c.target.type = TargetType::kChessboard;
  c.target.cols = 9;
  c.target.rows = 6;
  c.target.square = 25.0;
  return c;
}

TEST(ViewConstraint, TheGeometryOfOneView) {
  const ViewConstraint c = Constraint(CameraSetup::kEyeInHand);
  std::string error;
  ASSERT_TRUE(c.IsValid(&error)) << error;
  const Rigid3 face_on = ViewOfTarget(c.target, 500.0, 0.0, 0.0, 0.0);
  ViewCheck v = CheckView(c, face_on);
  EXPECT_TRUE(v.visible) << v.reason;
  EXPECT_NEAR(v.distance, 500.0, 1e-9);
  EXPECT_NEAR(v.view_angle_deg, 0.0, 1e-6);
  // Tilted 45 deg: visible, and the angle is measured.
  v = CheckView(c, ViewOfTarget(c.target, 500.0, 45.0 * kRadPerDeg, 1.0, 0.3));
  EXPECT_TRUE(v.visible) << v.reason;
  EXPECT_NEAR(v.view_angle_deg, 45.0, 1e-6);
  // Too oblique.
  v = CheckView(c, ViewOfTarget(c.target, 500.0, 70.0 * kRadPerDeg, 0.0, 0.0));
  EXPECT_FALSE(v.visible);
  EXPECT_NE(v.reason.find("oblique"), std::string::npos);
  // Behind the camera: the camera turned about its y axis by pi.
  const Rigid3 turn(ExpSO3(Eigen::Vector3d(0, kPi, 0)), Eigen::Vector3d::Zero());
  v = CheckView(c, turn * face_on);
  EXPECT_FALSE(v.visible);
  EXPECT_NE(v.reason.find("behind"), std::string::npos);
  // Too near: the board overflows the image.
  v = CheckView(c, ViewOfTarget(c.target, 150.0, 0.0, 0.0, 0.0));
  EXPECT_FALSE(v.visible);
  EXPECT_NE(v.reason.find("inside the image"), std::string::npos);
  // Shifted sideways out of the image.
  Rigid3 shifted = face_on;
  shifted.translation.x() += 300.0;
  EXPECT_FALSE(CheckView(c, shifted).visible);
  // Too far: too small.
  v = CheckView(c, ViewOfTarget(c.target, 5000.0, 0.0, 0.0, 0.0));
  EXPECT_FALSE(v.visible);
  EXPECT_NE(v.reason.find("small"), std::string::npos);
  // A distance limit.
  ViewConstraint near = c;
  near.max_distance = 450.0;
  EXPECT_FALSE(CheckView(near, face_on).visible);
}

TEST(ViewConstraint, FlangePosesForViewsRoundTripInBothSetups) {
  for (CameraSetup setup : {CameraSetup::kEyeInHand, CameraSetup::kEyeToHand}) {
    const ViewConstraint c = Constraint(setup);
    const Rigid3 X = PaperX(), Z = PaperZ();
    ViewPoseOptions o;
    o.max_tilt_deg = 40.0;
    const std::vector<Rigid3> flanges = FlangePosesForViews(setup, c.target, X, Z, 200, 3, o);
    ASSERT_EQ(flanges.size(), 200u);
    const StatusOr<std::vector<int>> visible = VisibleCandidates(flanges, X, Z, c);
    ASSERT_TRUE(visible.ok()) << visible.check.message;
    // Every view is centred on the target within 40 deg at 400-700: all fit.
    EXPECT_EQ(visible.value.size(), 200u);
    for (const Rigid3& B : flanges) {
      const ViewCheck v = CheckView(c, CameraFromTarget(setup, X, Z, B));
      EXPECT_LE(v.view_angle_deg, 40.0 + 1e-6);
      EXPECT_GE(v.distance, 400.0 - 1e-6);
      EXPECT_LE(v.distance, 700.0 + 1e-6);
    }
    // With a wrong X the same poses no longer see the target.
    Rigid3 wrong = X;
    wrong.rotation = wrong.rotation * ExpSO3(Eigen::Vector3d(0.0, 1.2, 0.0));
    EXPECT_LT(VisibleCandidates(flanges, wrong, Z, c).value.size(), 100u);
  }
}

TEST(ViewConstraint, InvalidConstraintIsRejected) {
  ViewConstraint c = Constraint(CameraSetup::kEyeInHand);
  c.max_view_angle_deg = 95.0;
  EXPECT_EQ(VisibleCandidates({}, PaperX(), PaperZ(), c).check.status, Status::kInvalidOptions);
  c = Constraint(CameraSetup::kEyeInHand);
  c.camera.width = 0;
  EXPECT_EQ(VisibleCandidates({}, PaperX(), PaperZ(), c).check.status, Status::kInvalidOptions);
}

TEST(JointSamples, DeterministicAndWithinTheLimits) {
  const Robot robot = Ur5();
  const JointSamples a = SampleJointSpace(robot, 50, 9), b = SampleJointSpace(robot, 50, 9);
  ASSERT_EQ(a.joints.size(), 50u);
  for (size_t i = 0; i < 50; ++i) {
    EXPECT_EQ(a.joints[i], b.joints[i]);
    for (size_t j = 0; j < robot.joints.size(); ++j) {
      EXPECT_GE(a.joints[i](j), robot.joints[j].min_rad);
      EXPECT_LE(a.joints[i](j), robot.joints[j].max_rad);
    }
    EXPECT_TRUE(a.base_from_flange[i].translation.isApprox(
        ForwardKinematics(robot, a.joints[i]).translation));
  }
}

}  // namespace
}  // namespace axzb
