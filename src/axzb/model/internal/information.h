// The inversion of an information matrix into a covariance, shared by every
// first-order uncertainty of the library (uncertainty.cc, the image
// refinement): one rule for "singular".
#ifndef AXZB_MODEL_INTERNAL_INFORMATION_H_
#define AXZB_MODEL_INTERNAL_INFORMATION_H_

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "axzb/core/status.h"

namespace axzb {

// C = F^-1 for a symmetric positive semi-definite F (fixed or dynamic size).
// Singularity is judged scale-free: with D = diag(F)^-1/2, F is singular
// when the smallest eigenvalue of D F D is below 1e-12 times its largest
// (then kDegenerate, message "singular information matrix"; callers say
// what it means). The inverse is taken as D (D F D)^-1 D and symmetrized.
template <typename Matrix>
StatusOr<Matrix> InvertInformation(const Matrix& F) {
  StatusOr<Matrix> out;
  const Eigen::Matrix<double, Matrix::RowsAtCompileTime, 1> d =
      F.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Matrix Fn = d.asDiagonal() * F * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(Fn, Eigen::EigenvaluesOnly);
  const Eigen::Index n = F.rows();
  if (n == 0 || !(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(n - 1))) {
    out.check = Check::Fail(Status::kDegenerate, "singular information matrix");
    return out;
  }
  const Matrix Cn = Fn.ldlt().solve(Matrix::Identity(n, n));
  out.value = d.asDiagonal() * Cn * d.asDiagonal();
  out.value = (0.5 * (out.value + out.value.transpose())).eval();
  return out;
}

}  // namespace axzb

#endif  // AXZB_MODEL_INTERNAL_INFORMATION_H_
