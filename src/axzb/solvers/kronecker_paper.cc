#include "axzb/solvers/kronecker_paper.h"

#include <algorithm>
#include <cmath>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "axzb/core/so3.h"
#include "axzb/numerics/vec.h"
#include "axzb/solvers/internal/cores.h"
#include "axzb/solvers/internal/input.h"
#include "axzb/solvers/internal/kronecker_system.h"

namespace axzb {

bool KroneckerPaperOptions::IsValid(std::string* error) const {
  if (!(min_homogeneous_weight >= 0.0 && min_homogeneous_weight < 1.0)) {
    *error = "kronecker-paper: min_homogeneous_weight must be in [0, 1)";
    return false;
  }
  if (!(observability_tolerance_rad >= 0.0)) {
    *error = "kronecker-paper: observability_tolerance_rad must be >= 0";
    return false;
  }
  return true;
}

std::vector<SummaryField> KroneckerPaperSummary::Fields() const {
  return {{"smallest_singular_value", smallest_singular_value},
          {"second_singular_value", second_singular_value},
          {"homogeneous_weight", homogeneous_weight}};
}

Solution<KroneckerPaperSummary> SolveKroneckerPaper(const Problem& problem,
                                                    const KroneckerPaperOptions& options) {
  const Check check = internal::CheckSolverInput(Method::kKroneckerPaper, problem, options,
                                                     options.observability_tolerance_rad);
  if (!check.ok()) return check;
  return internal::KroneckerPaperCore(problem, options);
}

Solution<KroneckerPaperSummary> internal::KroneckerPaperCore(const Problem& problem,
                                                             const KroneckerPaperOptions& options) {
  const std::vector<PosePair>& pairs = problem.pairs;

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
  Solution<KroneckerPaperSummary> result;
  result.summary.smallest_singular_value = sigma(kKronCols - 1);
  result.summary.second_singular_value = sigma(kKronCols - 2);
  result.summary.homogeneous_weight = std::abs(v(kKronColB));
  if (std::abs(v(kKronColB)) < options.min_homogeneous_weight) {
    return Failure(Status::kDegenerate,
                   "degenerate data: total least squares gives v[0] ~ 0, so the "
                   "translations are not determined");
  }
  const Eigen::VectorXd y = v / v(kKronColB);
  result.X = Rigid3(ProjectToSO3(RowMajorUnvec(y.segment<9>(kKronColRx))), y.segment<3>(kKronColTx));
  result.Z = Rigid3(ProjectToSO3(RowMajorUnvec(y.segment<9>(kKronColRz))), y.segment<3>(kKronColTz));
  result.status = Status::kOk;
  return result;
}

}  // namespace axzb
