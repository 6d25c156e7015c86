#include "axzb/core/matrices.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "axzb/core/so3.h"
#include "test_util.h"

namespace axzb {
namespace {

TEST(ProblemFromMatrices, TakesValidPairsAndTheNoise) {
  Matrix4dList A = {PaperZ().ToMatrix(), PaperX().ToMatrix()};
  Matrix4dList B = {PaperX().ToMatrix(), PaperZ().ToMatrix()};
  NoiseModel noise;
  noise.A.translation = 0.5;
  const StatusOr<Problem> p = ProblemFromMatrices(A, B, noise);
  ASSERT_TRUE(p.ok()) << p.check.message;
  ASSERT_EQ(p.value.pairs.size(), 2u);
  EXPECT_TRUE(p.value.pairs[1].A.rotation.isApprox(PaperX().rotation));
  ASSERT_TRUE(p.value.noise.has_value());
  EXPECT_EQ(p.value.noise->A.translation, 0.5);
}

TEST(ProblemFromMatrices, RejectsUnequalCountsAndBadNoise) {
  const Matrix4dList A(3, Eigen::Matrix4d::Identity()), B(2, Eigen::Matrix4d::Identity());
  EXPECT_EQ(ProblemFromMatrices(A, B).check.message, "A has 3 matrices, B has 2: one A and one B per pair");
  NoiseModel noise;
  noise.B.rotation_rad = -1.0;
  EXPECT_FALSE(ProblemFromMatrices(A, A, noise).ok());
}

TEST(Quaternions, RoundTripAndRejectNonUnit) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.3, -0.2, 0.6, 0.1).normalized();
  const StatusOr<Eigen::Matrix3d> R = QuaternionToRotation(q.w(), q.x(), q.y(), q.z(), "q");
  ASSERT_TRUE(R.ok());
  EXPECT_TRUE(R.value.isApprox(q.toRotationMatrix(), 1e-14));
  const StatusOr<Eigen::Vector4d> back = RotationToQuaternion(R.value, "R");
  ASSERT_TRUE(back.ok());
  EXPECT_NEAR(back.value(0), q.w(), 1e-14);
  EXPECT_NEAR(back.value(2), q.y(), 1e-14);
  EXPECT_FALSE(QuaternionToRotation(0, 0, 0, 2, "q").ok());
  // A quaternion off unit norm: the message gives the norm and the fix.
  const StatusOr<Eigen::Matrix3d> off = QuaternionToRotation(0.9, 0, 0, 0, "q");
  ASSERT_FALSE(off.ok());
  EXPECT_EQ(off.check.message, "q: not a unit quaternion (norm 0.9); normalise it (divide each component by the norm)");
  // Within the rotation tolerance it is normalised silently.
  EXPECT_TRUE(QuaternionToRotation(1.0 + 1e-5, 0, 0, 0, "q").ok());
  EXPECT_FALSE(QuaternionToRotation(std::nan(""), 0, 0, 0, "q").ok());
  EXPECT_FALSE(RotationToQuaternion(Eigen::Vector3d(1, 1, -1).asDiagonal().toDenseMatrix(), "R").ok());
  // w >= 0 whatever the sign given.
  const StatusOr<Eigen::Matrix3d> Rm = QuaternionToRotation(-q.w(), -q.x(), -q.y(), -q.z(), "q");
  EXPECT_GE(RotationToQuaternion(Rm.value, "R").value(0), 0.0);
}

}  // namespace
}  // namespace axzb
