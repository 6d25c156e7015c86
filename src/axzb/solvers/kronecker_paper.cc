#include "axzb/solvers/kronecker_paper.h"

#include <cmath>
#include <utility>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "axzb/so3.h"
#include "axzb/solvers/kronecker_system.h"
#include "axzb/validate.h"

namespace axzb {

CalibrationResult SolveKroneckerPaper(const std::vector<PosePair>& pairs) {
  Check check = CheckPairs(pairs, 3);
  if (check.ok()) check = CheckObservable(pairs);
  if (!check.ok()) return Failure(check.status, check.message);

  // Equation (10), stacked.
  Eigen::MatrixXd D(12 * pairs.size(), kKronCols);
  for (size_t i = 0; i < pairs.size(); ++i) {
    D.middleRows<12>(12 * i) = KroneckerRows(pairs[i]);
  }
  // Equation (11), through D = Q R (header).
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(std::move(D));
  const Eigen::Matrix<double, kKronCols, kKronCols> R =
      qr.matrixQR().topRows<kKronCols>().triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Eigen::Matrix<double, kKronCols, kKronCols>> svd(R, Eigen::ComputeFullV);
  const Eigen::VectorXd& sigma = svd.singularValues();  // descending
  const Eigen::VectorXd v = svd.matrixV().col(kKronCols - 1);
  CalibrationResult result;
  result.info["smallest_singular_value"] = sigma(kKronCols - 1);
  result.info["second_singular_value"] = sigma(kKronCols - 2);
  result.info["homogeneous_weight"] = std::abs(v(kKronColB));
  if (std::abs(v(kKronColB)) < 1e-9) {
    return Failure(Status::kDegenerate,
                   "degenerate data: total least squares gives v[0] ~ 0, so the "
                   "translations are not determined");
  }
  const Eigen::VectorXd y = v / v(kKronColB);
  Eigen::Matrix3d rx, rz;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      rx(r, c) = y(kKronColRx + 3 * r + c);
      rz(r, c) = y(kKronColRz + 3 * r + c);
    }
  }
  result.X = Rigid3(ProjectToSO3(rx), y.segment<3>(kKronColTx));
  result.Z = Rigid3(ProjectToSO3(rz), y.segment<3>(kKronColTz));
  result.status = Status::kOk;
  return result;
}

}  // namespace axzb
