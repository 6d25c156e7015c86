#include "axzb/core/so3.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "axzb/core/random.h"

namespace axzb {
namespace {

Eigen::Vector3d RandomVector(Rng& rng, double scale) {
  return scale * Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
}

TEST(So3, HatIsCrossProduct) {
  const Eigen::Vector3d w(0.3, -1.2, 2.0), v(-0.7, 0.1, 0.5);
  EXPECT_LT((Hat(w) * v - w.cross(v)).norm(), 1e-15);
}

TEST(So3, ExpLogRoundTripOverTheWholeRange) {
  Rng rng(3);
  for (double angle : {0.0, 1e-12, 1e-9, 1e-6, 1e-3, 0.5, 2.0, 3.0, 3.14, kPi - 1e-6, kPi - 1e-9}) {
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d w = angle * RandomVector(rng, 1.0).normalized();
      const Eigen::Matrix3d R = ExpSO3(w);
      EXPECT_LT(OrthonormalityError(R), 1e-14);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
      const Eigen::Vector3d back = LogSO3(R);
      // Near pi the axis is recovered from the symmetric part: accurate to
      // about sqrt(eps) in the worst case, far better elsewhere.
      const double tol = angle > 3.1 ? 1e-7 : 1e-13 * std::max(1.0, angle);
      EXPECT_LT((back - w).norm(), tol) << "angle " << angle;
    }
  }
}

TEST(So3, LogAtExactlyPi) {
  const Eigen::Matrix3d R = ExpSO3(Eigen::Vector3d(0, 0, kPi));
  const Eigen::Vector3d w = LogSO3(R);
  EXPECT_NEAR(w.norm(), kPi, 1e-12);
  EXPECT_NEAR(std::abs(w.z()), kPi, 1e-12);
}

TEST(So3, RightJacobianMatchesNumericDifferentiation) {
  Rng rng(5);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d w = RandomVector(rng, 2.0);
    const Eigen::Matrix3d Jr = RightJacobianSO3(w);
    Eigen::Matrix3d numeric;
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(j);
      numeric.col(j) = (LogSO3(ExpSO3(w).transpose() * ExpSO3(w + d)) -
                        LogSO3(ExpSO3(w).transpose() * ExpSO3(w - d))) / (2 * h);
    }
    EXPECT_LT((Jr - numeric).norm(), 1e-8);
    EXPECT_LT((InverseRightJacobianSO3(w) * Jr - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
}

TEST(So3, SmallAngleJacobiansAreContinuous) {
  const Eigen::Vector3d w(1e-6, -2e-6, 0.5e-6);
  EXPECT_LT((RightJacobianSO3(w) - RightJacobianSO3(w * (1 + 1e-9))).norm(), 1e-12);
  EXPECT_LT((InverseRightJacobianSO3(w) * RightJacobianSO3(w) - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(So3, ProjectToSO3FindsTheNearestRotation) {
  Rng rng(9);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Matrix3d R = ExpSO3(RandomVector(rng, 3.0));
    Eigen::Matrix3d noisy = 2.5 * R;
    noisy += 1e-3 * Eigen::Matrix3d::Random();
    const Eigen::Matrix3d P = ProjectToSO3(noisy);
    EXPECT_LT(OrthonormalityError(P), 1e-14);
    EXPECT_NEAR(P.determinant(), 1.0, 1e-14);
    EXPECT_LT(RotationAngle(P, R), 1e-3);
  }
  // A reflection projects to a proper rotation, never to det -1.
  const Eigen::Matrix3d reflection = Eigen::Vector3d(1, 1, -1).asDiagonal();
  EXPECT_NEAR(ProjectToSO3(reflection).determinant(), 1.0, 1e-14);
}

}  // namespace
}  // namespace axzb
