#include "axzb/solvers/shah.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "axzb/core/so3.h"
#include "axzb/core/validate.h"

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

namespace {

using Matrix9 = Eigen::Matrix<double, 9, 9>;
using Vector9 = Eigen::Matrix<double, 9, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Inverse of the row-major vec of kronecker_system.h.
Eigen::Matrix3d Unvec(const Vector9& v) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M(r, c) = v(3 * r + c);
  }
  return M;
}

// Step 2: Shah's unit-determinant scaling keeps the sign of det M; the
// projection removes the scale.
StatusOr<Eigen::Matrix3d> Orthonormalize(const Eigen::Matrix3d& M) {
  const double det = M.determinant();
  if (!(std::abs(det) >= FLT_EPSILON)) {
    return {Check::Fail(Status::kDegenerate,
                        "degenerate data: a rotation block of the Kronecker solution has "
                        "determinant ~ 0; X and Z are not determined"),
            {}};
  }
  return {Check::Ok(), ProjectToSO3(std::copysign(1.0, det) * M)};
}

}  // namespace

CalibrationResult SolveShah(const Problem& problem, const ShahOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Failure(Status::kInvalidOptions, error);
  const std::vector<PosePair>& pairs = problem.pairs;
  Check check = CheckPairs(pairs, 3);
  if (check.ok()) check = CheckObservable(pairs, options.observability_tolerance_rad);
  if (!check.ok()) return Failure(check.status, check.message);

  // One pass: K of step 1 and the sums of the normal equations of step 3.
  Matrix9 K = Matrix9::Zero();                              // sum R_A (x) R_B
  Eigen::Matrix3d sum_R_A = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d sum_RtR_A = Eigen::Matrix3d::Zero();      // sum R_A^T R_A
  Eigen::Vector3d sum_t_A = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_Rt_t_A = Eigen::Vector3d::Zero();     // sum R_A^T t_A
  Eigen::Vector3d sum_t_B = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, 9> sum_Rt_A_t_B =
      Eigen::Matrix<double, 3, 9>::Zero();                  // sum R_A^T (x) t_B^T
  for (const PosePair& pair : pairs) {
    const Eigen::Matrix3d& R_A = pair.A.rotation;
    const Eigen::Matrix3d& R_B = pair.B.rotation;
    const Eigen::Vector3d& t_A = pair.A.translation;
    const Eigen::Vector3d& t_B = pair.B.translation;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        K.block<3, 3>(3 * i, 3 * j).noalias() += R_A(i, j) * R_B;
        sum_Rt_A_t_B.block<1, 3>(i, 3 * j).noalias() += R_A(j, i) * t_B.transpose();
      }
    }
    sum_R_A += R_A;
    sum_RtR_A.noalias() += R_A.transpose() * R_A;
    sum_t_A += t_A;
    sum_Rt_t_A.noalias() += R_A.transpose() * t_A;
    sum_t_B += t_B;
  }
  const double n = static_cast<double>(pairs.size());

  // Step 1: the top singular pair of K, from the eigenvectors of the 9 x 9
  // K^T K (4x cheaper than an SVD of K): v_1 = vec(R_X) and
  // u_1 = K v_1 / sigma_1 = vec(R_Z), up to scale and sign.
  const Eigen::SelfAdjointEigenSolver<Matrix9> eig(K.transpose() * K);
  const Vector9& lambda = eig.eigenvalues();  // ascending
  const double sigma1 = std::sqrt(std::max(0.0, lambda(8)));
  const double sigma2 = std::sqrt(std::max(0.0, lambda(7)));
  CalibrationResult result;
  result.info["top_singular_value"] = sigma1 / n;
  result.info["second_singular_value"] = sigma2 / n;
  if (!(sigma1 - sigma2 > options.min_relative_gap * sigma1)) {
    return Failure(Status::kDegenerate,
                   "degenerate motion: the largest singular value of Shah's Kronecker "
                   "matrix is not simple, so the rotations are not determined (the "
                   "relative rotations are too alike, e.g. half turns about three "
                   "perpendicular axes)");
  }
  const Vector9 v1 = eig.eigenvectors().col(8);
  const Vector9 u1 = (K * v1).normalized();

  // Step 2.
  const StatusOr<Eigen::Matrix3d> R_X = Orthonormalize(Unvec(v1));
  if (!R_X.ok()) return Failure(R_X.check.status, R_X.check.message);
  const StatusOr<Eigen::Matrix3d> R_Z = Orthonormalize(Unvec(u1));
  if (!R_Z.ok()) return Failure(R_Z.check.status, R_Z.check.message);

  // Step 3: rows [-R_A, I] (t_X; t_Z) = t_A - R_Z t_B, normal equations.
  Vector9 vec_R_Z;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) vec_R_Z(3 * r + c) = R_Z.value(r, c);
  }
  Matrix6 N;
  N << sum_RtR_A, -sum_R_A.transpose(), -sum_R_A, n * Eigen::Matrix3d::Identity();
  Vector6 rhs;
  rhs.head<3>() = sum_Rt_A_t_B * vec_R_Z - sum_Rt_t_A;  // -sum R_A^T (t_A - R_Z t_B)
  rhs.tail<3>() = sum_t_A - R_Z.value * sum_t_B;         //  sum (t_A - R_Z t_B)
  const Eigen::LDLT<Matrix6> ldlt(N);
  const Vector6 d = ldlt.vectorD().cwiseAbs();
  if (ldlt.info() != Eigen::Success || !(d.minCoeff() > 1e-12 * d.maxCoeff())) {
    return Failure(Status::kDegenerate,
                   "degenerate motion: all rotations of A are equal; the translations "
                   "are not determined");
  }
  const Vector6 t = ldlt.solve(rhs);

  result.X = Rigid3(R_X.value, t.head<3>());
  result.Z = Rigid3(R_Z.value, t.tail<3>());
  result.status = Status::kOk;
  return result;
}

}  // namespace axzb
