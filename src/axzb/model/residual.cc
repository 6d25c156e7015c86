#include "axzb/model/residual.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "axzb/core/so3.h"
#include "axzb/model/noise.h"

namespace axzb {

Vector6d PairError(const PosePair& pair, const Rigid3& X, const Rigid3& Z) {
  const Eigen::Matrix3d R_hat = Z.rotation * pair.B.rotation * X.rotation.transpose();
  const Eigen::Vector3d t_hat =
      Z.rotation * (pair.B.translation - pair.B.rotation * (X.rotation.transpose() * X.translation)) +
      Z.translation;
  Vector6d e;
  e.head<3>() = LogSO3(R_hat.transpose() * pair.A.rotation);
  e.tail<3>() = pair.A.translation - t_hat;
  return e;
}

PairLinearization LinearizePair(const PosePair& pair, const Rigid3& X, const Rigid3& Z) {
  const Eigen::Matrix3d& R_X = X.rotation;
  const Eigen::Matrix3d& R_Z = Z.rotation;
  const Eigen::Matrix3d& R_B = pair.B.rotation;
  const Eigen::Vector3d p = R_X.transpose() * X.translation;
  const Eigen::Vector3d q = pair.B.translation - R_B * p;
  const Eigen::Matrix3d R_hat = R_Z * R_B * R_X.transpose();  // A^ = Z B X^-1
  const Eigen::Vector3d t_hat = R_Z * q + Z.translation;

  PairLinearization lin;
  lin.residual.head<3>() = LogSO3(R_hat.transpose() * pair.A.rotation);
  lin.residual.tail<3>() = pair.A.translation - t_hat;

  // d A^ per unit parameter, as (rotation on the right, translation added).
  Matrix6x12d dA = Matrix6x12d::Zero();
  const Eigen::Matrix3d RzRb = R_Z * R_B;
  dA.block<3, 3>(0, 0) = -R_X;                     // w_X
  dA.block<3, 3>(3, 0) = -RzRb * Hat(p);
  dA.block<3, 3>(3, 3) = -R_hat;                   // v_X
  dA.block<3, 3>(0, 6) = R_X * R_B.transpose();    // w_Z
  dA.block<3, 3>(3, 6) = -R_Z * Hat(q);
  dA.block<3, 3>(3, 9) = Eigen::Matrix3d::Identity();  // v_Z
  // e_rot = Log(Exp(-d) Exp(e)) ~ e - Jl^-1(e) d, Jl(e) = Jr(-e); e_t = t_A - t^_A.
  const Eigen::Matrix3d Jl_inv = InverseRightJacobianSO3(-lin.residual.head<3>());
  lin.jacobian.topRows<3>() = -Jl_inv * dA.topRows<3>();
  lin.jacobian.bottomRows<3>() = -dA.bottomRows<3>();

  lin.noise_b_jacobian = NoiseBJacobian(pair, X, Z);
  lin.b_jacobian.topRows<3>() = -Jl_inv * lin.noise_b_jacobian.topRows<3>();
  lin.b_jacobian.bottomRows<3>() = -lin.noise_b_jacobian.bottomRows<3>();
  return lin;
}

Matrix6d NoiseBJacobian(const PosePair& pair, const Rigid3& X, const Rigid3& Z) {
  const Eigen::Vector3d p = X.rotation.transpose() * X.translation;
  Matrix6d J = Matrix6d::Zero();
  J.block<3, 3>(0, 0) = X.rotation;
  J.block<3, 3>(3, 0) = Z.rotation * pair.B.rotation * Hat(p);
  J.block<3, 3>(3, 3) = Z.rotation;
  return J;
}

namespace {

// Sigma_A + J_B Sigma_B J_B^T with J_B = [R_X 0; M R_Z] (M = R_Z R_B [p]x)
// and isotropic blocks: R_X R_X^T = R_Z R_Z^T = I leave
// [sr_B^2 I, sr_B^2 R_X M^T; sr_B^2 M R_X^T, sr_B^2 M M^T + st_B^2 I].
Matrix6d CovarianceOf(const Matrix6d& J, const NoiseModel& floored) {
  const double ra2 = floored.A.rotation_rad * floored.A.rotation_rad;
  const double ta2 = floored.A.translation * floored.A.translation;
  const double rb2 = floored.B.rotation_rad * floored.B.rotation_rad;
  const double tb2 = floored.B.translation * floored.B.translation;
  const Eigen::Matrix3d M = J.block<3, 3>(3, 0);
  const Eigen::Matrix3d cross = rb2 * M.lazyProduct(J.block<3, 3>(0, 0).transpose());
  Matrix6d S;
  S.topLeftCorner<3, 3>() = (ra2 + rb2) * Eigen::Matrix3d::Identity();
  S.bottomLeftCorner<3, 3>() = cross;
  S.topRightCorner<3, 3>() = cross.transpose();
  S.bottomRightCorner<3, 3>() = rb2 * M.lazyProduct(M.transpose()) + (ta2 + tb2) * Eigen::Matrix3d::Identity();
  return S;
}

}  // namespace

Matrix6d ResidualCovariance(const Matrix6d& noise_b_jacobian, const NoiseModel& noise) {
  // The length for the floor: the translation part of J_B carries |p| = |t_X|.
  const double length = noise_b_jacobian.block<3, 3>(3, 0).norm();
  return CovarianceOf(noise_b_jacobian, FloorNoise(noise, length));
}

std::vector<double> SquaredWhitenedResiduals(const std::vector<PosePair>& pairs,
                                             const Rigid3& X, const Rigid3& Z,
                                             const NoiseModel& noise) {
  std::vector<double> d2(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    const Matrix6d S = ResidualCovariance(NoiseBJacobian(pairs[i], X, Z), noise);
    const Vector6d e = PairError(pairs[i], X, Z);
    d2[i] = e.dot(Eigen::LLT<Matrix6d>(S).solve(e));
  }
  return d2;
}

}  // namespace axzb
