#include "axzb/simulation/kinematics.h"

#include <gtest/gtest.h>

#include "axzb/core/so3.h"

namespace axzb {
namespace {

Eigen::VectorXd Deg(std::initializer_list<double> q) {
  Eigen::VectorXd v(q.size());
  int i = 0;
  for (double x : q) v(i++) = x * kRadPerDeg;
  return v;
}

void ExpectPose(const Rigid3& T, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  EXPECT_LT((T.rotation - R).norm(), 1e-12) << T.rotation;
  EXPECT_LT((T.translation - t).norm(), 1e-9) << T.translation.transpose();
}

// Poses computed by hand from Table 1: T_i = Rz(theta) Tz(d) Tx(a) Rx(alpha).
TEST(Kinematics, Puma560AtZero) {
  ExpectPose(ForwardKinematics(Puma560(), Deg({0, 0, 0, 0, 0, 0})),
             Eigen::Matrix3d::Identity(), Eigen::Vector3d(452.1, -150.05, 431.8));
}

TEST(Kinematics, Puma560WaistAt90) {
  Eigen::Matrix3d Rz90;
  Rz90 << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  ExpectPose(ForwardKinematics(Puma560(), Deg({90, 0, 0, 0, 0, 0})), Rz90,
             Eigen::Vector3d(150.05, 452.1, 431.8));
}

TEST(Kinematics, Puma560ShoulderAt90) {
  Eigen::Matrix3d Ry_minus90;
  Ry_minus90 << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  ExpectPose(ForwardKinematics(Puma560(), Deg({0, 90, 0, 0, 0, 0})), Ry_minus90,
             Eigen::Vector3d(-431.8, -150.05, 452.1));
}

TEST(Kinematics, LastJointSpinsTheFlangeAboutItsZ) {
  const Robot puma = Puma560();
  const Eigen::VectorXd q = Deg({10, 20, -30, 40, 50, 60});
  Eigen::VectorXd q2 = q;
  q2(5) += 0.7;
  const Rigid3 a = ForwardKinematics(puma, q), b = ForwardKinematics(puma, q2);
  const Rigid3 rel = a.Inverse() * b;
  EXPECT_LT((rel.rotation - ExpSO3(Eigen::Vector3d(0, 0, 0.7))).norm(), 1e-12);
  EXPECT_LT(rel.translation.norm(), 1e-9);
}

TEST(Kinematics, JointLimitsOfTable) {
  const Robot puma = Puma560();
  ASSERT_EQ(puma.joints.size(), 6u);
  const double limits[6][2] = {{-160, 160}, {-45, 225}, {-225, 45}, {-110, 170}, {-100, 100}, {-266, 266}};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(puma.joints[i].min_rad * kDegPerRad, limits[i][0], 1e-12);
    EXPECT_NEAR(puma.joints[i].max_rad * kDegPerRad, limits[i][1], 1e-12);
  }
}

}  // namespace
}  // namespace axzb
