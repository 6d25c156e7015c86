#include "axzb/model/uncertainty.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/internal/information.h"

namespace axzb {

namespace {
double BlockRms(const Eigen::Matrix<double, 12, 12>& c, int start) {
  return std::sqrt(std::max(0.0, c.block<3, 3>(start, start).trace()));
}
}  // namespace

double Uncertainty::x_rotation_deg() const { return kDegPerRad * BlockRms(covariance, 0); }
double Uncertainty::x_translation() const { return BlockRms(covariance, 3); }
double Uncertainty::z_rotation_deg() const { return kDegPerRad * BlockRms(covariance, 6); }
double Uncertainty::z_translation() const { return BlockRms(covariance, 9); }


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

// Zero levels floored (header): rotation at 1e-9 of the largest rotation
// level, or 1e-9 rad; translation at 1e-9 of the largest translation level,
// or 1e-9 of the largest rotation level times a length of the data.
NoiseModel Floored(const NoiseModel& noise, double length) {
  NoiseModel out = noise;
  const double r_max = std::max(noise.A.rotation_rad, noise.B.rotation_rad);
  const double t_max = std::max(noise.A.translation, noise.B.translation);
  const double r_floor = r_max > 0 ? 1e-9 * r_max : 1e-9;
  const double t_floor = t_max > 0 ? 1e-9 * t_max : 1e-9 * std::max(r_max, 1e-9) * std::max(length, 1.0);
  for (NoiseLevel* level : {&out.A, &out.B}) {
    level->rotation_rad = std::max(level->rotation_rad, r_floor);
    level->translation = std::max(level->translation, t_floor);
  }
  return out;
}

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
  return CovarianceOf(noise_b_jacobian, Floored(noise, length));
}

Eigen::Matrix<double, 12, 12> InformationMatrix(const std::vector<PosePair>& pairs,
                                                const Rigid3& X, const Rigid3& Z,
                                                const NoiseModel& noise) {
  const NoiseModel floored = Floored(noise, std::max(X.translation.norm(), CharacteristicLength(pairs)));
  Eigen::Matrix<double, 12, 12> F = Eigen::Matrix<double, 12, 12>::Zero();
  for (const PosePair& pair : pairs) {
    const PairLinearization lin = LinearizePair(pair, X, Z);
    const Eigen::LLT<Matrix6d> S(CovarianceOf(lin.noise_b_jacobian, floored));
    F.noalias() += lin.jacobian.transpose().lazyProduct(S.solve(lin.jacobian));
  }
  return F;
}

StatusOr<Uncertainty> FirstOrderCovariance(const std::vector<PosePair>& pairs,
                                           const Rigid3& X, const Rigid3& Z,
                                           const NoiseModel& noise) {
  StatusOr<Uncertainty> out;
  Check check = CheckPairs(pairs, 1);
  if (check.ok()) check = CheckNoise(noise);
  if (check.ok()) check = CheckRigid(X, "X");
  if (check.ok()) check = CheckRigid(Z, "Z");
  if (!check.ok()) {
    out.check = check;
    return out;
  }
  const StatusOr<Eigen::Matrix<double, 12, 12>> C =
      InvertInformation(InformationMatrix(pairs, X, Z, noise));
  if (!C.ok()) {
    out.check = Check::Fail(Status::kDegenerate,
                            "the data do not determine X and Z (singular information matrix)");
    return out;
  }
  out.value.covariance = C.value;
  return out;
}

double ExpectedPaperError(const Uncertainty& u) {
  const auto& c = u.covariance;
  return 2.0 * c.block<3, 3>(0, 0).trace() + c.block<3, 3>(3, 3).trace() +
         2.0 * c.block<3, 3>(6, 6).trace() + c.block<3, 3>(9, 9).trace();
}

}  // namespace axzb
