#include "axzb/numerics/information.h"

#include <gtest/gtest.h>

namespace axzb {
namespace {

TEST(InvertInformation, InvertsAndIgnoresUnits) {
  Eigen::Matrix3d F;
  F << 4, 1, 0, 1, 3, 0.5, 0, 0.5, 2;
  // The third parameter in units a million times smaller.
  const Eigen::Vector3d unit(1.0, 1.0, 1e-6);
  const Eigen::Matrix3d scaled = unit.asDiagonal() * F * unit.asDiagonal();
  const InformationInverse<3> a = InvertInformation<3>(F);
  const InformationInverse<3> b = InvertInformation<3>(scaled);
  ASSERT_FALSE(a.singular || b.singular);
  EXPECT_LT((a.covariance * F - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(a.condition, b.condition, 1e-9 * a.condition);
  EXPECT_LT((b.covariance * scaled - Eigen::Matrix3d::Identity()).norm(), 1e-9);
}

TEST(InvertInformation, SingularIsReported) {
  Eigen::Matrix3d F;
  F << 1, 1, 0, 1, 1, 0, 0, 0, 1;  // rank 2
  const InformationInverse<3> r = InvertInformation<3>(F);
  EXPECT_TRUE(r.singular);
  EXPECT_TRUE(std::isinf(r.condition));
  // Two parameters nearly the same: eigenvalues 2 and ~delta of the
  // normalized matrix, against kSingularInformation = 1e-12.
  Eigen::MatrixXd dynamic = Eigen::MatrixXd::Identity(4, 4);
  dynamic(2, 3) = dynamic(3, 2) = 1.0 - 1e-13;
  EXPECT_TRUE(InvertInformation<Eigen::Dynamic>(dynamic).singular);
  dynamic(2, 3) = dynamic(3, 2) = 1.0 - 1e-10;
  EXPECT_FALSE(InvertInformation<Eigen::Dynamic>(dynamic).singular);
  // A diagonal matrix is never singular, whatever its units.
  EXPECT_FALSE(InvertInformation<3>(Eigen::Vector3d(1.0, 1e-20, 1e20).asDiagonal().toDenseMatrix()).singular);
}

}  // namespace
}  // namespace axzb
