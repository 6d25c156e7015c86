#include "axzb/solvers/shah.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "axzb/numerics/orthonormalize.h"
#include "axzb/numerics/translations.h"
#include "axzb/numerics/vec.h"
#include "axzb/solvers/internal/cores.h"
#include "axzb/solvers/internal/input.h"

namespace axzb {

bool ShahOptions::IsValid(std::string* error) const {
  if (!(min_relative_gap >= 0.0 && min_relative_gap < 1.0)) {
    *error = "shah: min_relative_gap must be in [0, 1)";
    return false;
  }
  if (!(observability_tolerance_rad >= 0.0)) {
    *error = "shah: observability_tolerance_rad must be >= 0";
    return false;
  }
  return true;
}

std::vector<SummaryField> ShahSummary::Fields() const {
  return {{"top_singular_value", top_singular_value},
          {"second_singular_value", second_singular_value}};
}

Solution<ShahSummary> SolveShah(const Problem& problem, const ShahOptions& options) {
  const Check check = internal::CheckSolverInput(Method::kShah, problem, options,
                                                     options.observability_tolerance_rad);
  if (!check.ok()) return check;
  return internal::ShahCore(problem, options);
}

Solution<ShahSummary> internal::ShahCore(const Problem& problem, const ShahOptions& options) {
  using Matrix9 = Eigen::Matrix<double, 9, 9>;
  // One pass: K of step 1 and the normal equations of step 3.
  Matrix9 K = Matrix9::Zero();  // sum R_A (x) R_B
  TranslationNormalEquations translations;
  for (const PosePair& pair : problem.pairs) {
    const Eigen::Matrix3d& R_A = pair.A.rotation;
    const Eigen::Matrix3d& R_B = pair.B.rotation;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) K.block<3, 3>(3 * i, 3 * j).noalias() += R_A(i, j) * R_B;
    }
    translations.Add(pair);
  }
  const double n = static_cast<double>(problem.pairs.size());

  // Step 1: the top singular pair of K, from the eigenvectors of the 9 x 9
  // K^T K (4x cheaper than an SVD of K): v_1 = vec(R_X) and
  // u_1 = K v_1 / sigma_1 = vec(R_Z), up to scale and sign.
  const Eigen::SelfAdjointEigenSolver<Matrix9> eig(K.transpose() * K);
  const Vector9d& lambda = eig.eigenvalues();  // ascending
  const double sigma1 = std::sqrt(std::max(0.0, lambda(8)));
  const double sigma2 = std::sqrt(std::max(0.0, lambda(7)));
  Solution<ShahSummary> result;
  result.summary.top_singular_value = sigma1 / n;
  result.summary.second_singular_value = sigma2 / n;
  if (!(sigma1 - sigma2 > options.min_relative_gap * sigma1)) {
    return Failure(Status::kDegenerate,
                   "degenerate motion: the largest singular value of Shah's Kronecker "
                   "matrix is not simple, so the rotations are not determined (the "
                   "relative rotations are too alike, e.g. half turns about three "
                   "perpendicular axes)");
  }
  const Vector9d v1 = eig.eigenvectors().col(8);
  const Vector9d u1 = (K * v1).normalized();

  // Step 2.
  const StatusOr<Eigen::Matrix3d> R_X = OrthonormalizeBlock(RowMajorUnvec(v1), "the Kronecker solution");
  if (!R_X.ok()) return R_X.check;
  const StatusOr<Eigen::Matrix3d> R_Z = OrthonormalizeBlock(RowMajorUnvec(u1), "the Kronecker solution");
  if (!R_Z.ok()) return R_Z.check;

  // Step 3.
  result.X.rotation = R_X.value;
  result.Z.rotation = R_Z.value;
  const Check t = translations.SolveInto(&result.X, &result.Z);
  if (!t.ok()) return t;
  result.status = Status::kOk;
  return result;
}

}  // namespace axzb
