#include "axzb/model/uncertainty.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/numerics/information.h"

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


WhitenedPair WhitenPair(const PosePair& pair, const Rigid3& X, const Rigid3& Z,
                        const NoiseModel& noise) {
  const PairLinearization lin = LinearizePair(pair, X, Z);
  const Eigen::LLT<Matrix6d> S(ResidualCovariance(lin.noise_b_jacobian, noise));
  WhitenedPair out;
  out.residual = S.matrixL().solve(lin.residual);
  out.jacobian = S.matrixL().solve(lin.jacobian);
  return out;
}

Eigen::Matrix<double, 12, 12> InformationMatrix(const std::vector<PosePair>& pairs,
                                                const Rigid3& X, const Rigid3& Z,
                                                const NoiseModel& noise) {
  Eigen::Matrix<double, 12, 12> F = Eigen::Matrix<double, 12, 12>::Zero();
  for (const PosePair& pair : pairs) {
    const Matrix6x12d G = WhitenPair(pair, X, Z, noise).jacobian;
    F.noalias() += G.transpose() * G;
  }
  return F;
}

StatusOr<Uncertainty> UncertaintyFromInformation(const Eigen::Matrix<double, 12, 12>& F) {
  Uncertainty out;
  const InformationInverse<12> inverse = InvertInformation(F);
  if (inverse.singular) {
    return Check::Fail(Status::kDegenerate,
                            "the data do not determine X and Z (singular information matrix)");
  }
  out.covariance = inverse.covariance;
  return out;
}

StatusOr<Uncertainty> FirstOrderCovariance(const std::vector<PosePair>& pairs,
                                           const Rigid3& X, const Rigid3& Z,
                                           const NoiseModel& noise) {
  Check check = CheckPairs(pairs, 1);
  if (check.ok()) check = CheckNoise(noise);
  if (check.ok()) check = CheckRigid(X, "X");
  if (check.ok()) check = CheckRigid(Z, "Z");
  if (!check.ok()) return check;
  return UncertaintyFromInformation(InformationMatrix(pairs, X, Z, noise));
}

double ExpectedPaperError(const Uncertainty& u) {
  const auto& c = u.covariance;
  return 2.0 * c.block<3, 3>(0, 0).trace() + c.block<3, 3>(3, 3).trace() +
         2.0 * c.block<3, 3>(6, 6).trace() + c.block<3, 3>(9, 9).trace();
}

}  // namespace axzb
