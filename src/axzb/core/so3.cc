#include "axzb/core/so3.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace axzb {

Eigen::Matrix3d Hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0.0, -w.z(), w.y(),  //
      w.z(), 0.0, -w.x(),   //
      -w.y(), w.x(), 0.0;
  return W;
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Eigen::Matrix3d W = Hat(w);
  double a, b;  // R = I + a W + b W^2
  if (theta < 1e-8) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d axis_sin(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0),
                                 R(1, 0) - R(0, 1));  // 2 sin(theta) u
  const double cos_theta = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const double sin_theta = 0.5 * axis_sin.norm();
  const double theta = std::atan2(sin_theta, cos_theta);
  if (theta < 1e-8) {
    // theta / sin(theta) ~= 1 + theta^2 / 6.
    return 0.5 * (1.0 + theta * theta / 6.0) * axis_sin;
  }
  if (cos_theta > -0.99) {
    return (0.5 * theta / sin_theta) * axis_sin;
  }
  // Near pi: R + R^T = 2 cos I + 2 (1 - cos) u u^T; take the largest column
  // of u u^T for the axis, and the sign from the antisymmetric part.
  const Eigen::Matrix3d uuT =
      (0.5 * (R + R.transpose()) - cos_theta * Eigen::Matrix3d::Identity()) /
      (1.0 - cos_theta);
  int k = 0;
  uuT.diagonal().maxCoeff(&k);
  Eigen::Vector3d u = uuT.col(k) / std::sqrt(std::max(uuT(k, k), 1e-300));
  u.normalize();
  if (u.dot(axis_sin) < 0.0) u = -u;
  return theta * u;
}

Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Eigen::Matrix3d W = Hat(w);
  double a, b;  // Jr = I - a W + b W^2
  if (theta < 1e-5) {
    a = 0.5 - theta2 / 24.0;
    b = 1.0 / 6.0 - theta2 / 120.0;
  } else {
    a = (1.0 - std::cos(theta)) / theta2;
    b = (theta - std::sin(theta)) / (theta2 * theta);
  }
  return Eigen::Matrix3d::Identity() - a * W + b * W * W;
}

Eigen::Matrix3d InverseRightJacobianSO3(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Eigen::Matrix3d W = Hat(w);
  double b;  // Jr^-1 = I + W / 2 + b W^2
  if (theta < 1e-5) {
    b = 1.0 / 12.0 + theta2 / 720.0;
  } else {
    b = 1.0 / theta2 -
        (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  }
  return Eigen::Matrix3d::Identity() + 0.5 * W + b * W * W;
}

Eigen::Matrix3d ProjectToSO3(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  Eigen::Vector3d d(1.0, 1.0, (U * V.transpose()).determinant() < 0 ? -1.0 : 1.0);
  return U * d.asDiagonal() * V.transpose();
}

double RotationAngle(const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R2) {
  return LogSO3(R1.transpose() * R2).norm();
}

double OrthonormalityError(const Eigen::Matrix3d& R) {
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
}

}  // namespace axzb
