#include "axzb/solvers/kronecker_paper.h"

#include <algorithm>
#include <cmath>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/solvers/internal/kronecker_system.h"

namespace axzb {

CalibrationResult SolveKroneckerPaper(const std::vector<PosePair>& pairs) {
  Check check = CheckPairs(pairs, 3);
  if (check.ok()) check = CheckObservable(pairs);
  if (!check.ok()) return Failure(check.status, check.message);

  // Equations (10) and (11), through D = Q R (header): the triangular factor
  // of the pairs so far is stacked on the next block of pairs' rows and
  // factored again, so the working matrix stays in cache.
  constexpr size_t kBlockPairs = 32;
  using Kron = Eigen::Matrix<double, kKronCols, kKronCols>;
  Kron R = Kron::Zero();
  for (size_t first = 0; first < pairs.size(); first += kBlockPairs) {
    const size_t count = std::min(kBlockPairs, pairs.size() - first);
    const Eigen::Index top = first == 0 ? 0 : kKronCols;
    Eigen::MatrixXd M(top + 12 * count, kKronCols);
    if (top > 0) M.topRows<kKronCols>() = R;
    for (size_t i = 0; i < count; ++i) {
      M.middleRows<12>(top + 12 * i) = KroneckerRows(pairs[first + i]);
    }
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);  // >= 36 rows: n >= 3
    R = qr.matrixQR().topRows<kKronCols>().triangularView<Eigen::Upper>();
  }
  const Eigen::JacobiSVD<Kron> svd(R, Eigen::ComputeFullV);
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
