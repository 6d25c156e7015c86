#include "axzb/simulation/robot_errors.h"

#include <gtest/gtest.h>

#include "axzb/core/so3.h"

namespace axzb {
namespace {

// Inverse kinematics reaches poses of the robot's own workspace, within
// its joint limits, for both built-in robots.
TEST(RobotErrors, InverseKinematicsReachesPosesOfTheWorkspace) {
  for (const Robot& robot : {Ur5(), Puma560()}) {
    Rng rng(3);
    int reached = 0;
    for (int trial = 0; trial < 10; ++trial) {
      Eigen::VectorXd q(robot.joints.size());
      for (int i = 0; i < q.size(); ++i) {
        q(i) = rng.Uniform(0.8 * robot.joints[i].min_rad, 0.8 * robot.joints[i].max_rad);
      }
      const Rigid3 pose = ForwardKinematics(robot, q);
      const std::optional<Eigen::VectorXd> solution = InverseKinematics(robot, pose, std::nullopt, rng);
      if (!solution) continue;
      ++reached;
      const Rigid3 back = ForwardKinematics(robot, *solution);
      EXPECT_LT(LogSO3(pose.rotation.transpose() * back.rotation).norm(), 1e-9) << robot.name;
      EXPECT_LT((pose.translation - back.translation).norm(), 1e-7) << robot.name;
      for (int i = 0; i < q.size(); ++i) {
        EXPECT_GE((*solution)(i), robot.joints[i].min_rad);
        EXPECT_LE((*solution)(i), robot.joints[i].max_rad);
      }
    }
    EXPECT_GE(reached, 8) << robot.name;
  }
  // Out of reach: no solution.
  Rng rng(1);
  EXPECT_FALSE(InverseKinematics(Ur5(), Rigid3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(5000, 0, 0)),
                                 std::nullopt, rng, 3));
}

// The systematic part is a fixed perturbation of the DH table (the same for
// a seed), of the size asked; the random part has the asked deviation.
TEST(RobotErrors, PerturbationAndNoiseHaveTheirSizes) {
  RobotErrorOptions o;
  o.link_sigma = 0.5;
  o.joint_offset_sigma_deg = 0.05;
  const Robot nominal = Ur5();
  const Robot a = PerturbRobot(nominal, o), b = PerturbRobot(nominal, o);
  double sum_link = 0.0, sum_offset = 0.0;
  for (size_t i = 0; i < nominal.joints.size(); ++i) {
    EXPECT_EQ(a.joints[i].a, b.joints[i].a);
    sum_link += std::pow(a.joints[i].a - nominal.joints[i].a, 2) + std::pow(a.joints[i].d - nominal.joints[i].d, 2);
    sum_offset += std::pow(a.joints[i].theta_offset_rad - nominal.joints[i].theta_offset_rad, 2);
  }
  EXPECT_GT(std::sqrt(sum_link / 12), 0.1);
  EXPECT_LT(std::sqrt(sum_link / 12), 1.5);
  EXPECT_GT(std::sqrt(sum_offset / 6) * kDegPerRad, 0.005);
  EXPECT_LT(std::sqrt(sum_offset / 6) * kDegPerRad, 0.15);
  // A pose reached by the true robot is reported by the nominal one a
  // little off: by about the perturbation.
  Rng rng(2);
  Eigen::VectorXd q(6);
  q << 0.3, -1.2, 1.4, -0.5, 1.1, 0.2;
  const double off = (ForwardKinematics(a, q).translation - ForwardKinematics(nominal, q).translation).norm();
  EXPECT_GT(off, 0.05);
  EXPECT_LT(off, 10.0);
  RobotErrorOptions noise;
  noise.pose_translation_sigma = 0.1;
  double sum = 0.0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) sum += (AddPoseNoise(Rigid3(), noise, rng).translation).squaredNorm();
  EXPECT_NEAR(std::sqrt(sum / (3 * n)), 0.1, 0.01);
  std::string error;
  o.link_sigma = -1.0;
  EXPECT_FALSE(o.IsValid(&error));
}

}  // namespace
}  // namespace axzb
