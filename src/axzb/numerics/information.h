// Inversion of an information matrix F (symmetric positive semidefinite)
// into the covariance C = F^-1, the one path every caller shares (the
// first-order covariance and the Cramer-Rao bound, the diagnostics, the
// planner, the drift check, the refinement on images).
//
// Judged scale-free: with D = diag(F)^(-1/2), the unit-diagonal matrix
// Fn = D F D (its condition number does not depend on the units of the
// parameters) is decomposed as V diag(lambda) V^T; F is singular when
// lambda_min <= kSingularInformation lambda_max, else C = D V diag(1/lambda)
// V^T D, symmetrized.
#ifndef AXZB_NUMERICS_INFORMATION_H_
#define AXZB_NUMERICS_INFORMATION_H_

#include <limits>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace axzb {

constexpr double kSingularInformation = 1e-12;

template <int N = Eigen::Dynamic>
struct InformationInverse {
  bool singular = true;
  // lambda_max / lambda_min of Fn; infinity when singular.
  double condition = std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, N, N> covariance;  // meaningless when singular
  // When singular: the directions F does not determine, one per column, in
  // the parameters' own units (D v for the eigenvectors v of Fn at or below
  // the threshold), each of unit norm.
  Eigen::Matrix<double, N, Eigen::Dynamic> null_space;
};

template <int N>
InformationInverse<N> InvertInformation(const Eigen::Matrix<double, N, N>& F) {
  using Matrix = Eigen::Matrix<double, N, N>;
  using Vector = Eigen::Matrix<double, N, 1>;
  InformationInverse<N> out;
  out.covariance = Matrix::Zero(F.rows(), F.cols());
  if (F.rows() == 0 || F.rows() != F.cols() || !F.allFinite()) return out;
  const Vector d = F.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Matrix Fn = d.asDiagonal() * F * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(Fn);
  if (eig.info() != Eigen::Success) return out;
  const Vector& lambda = eig.eigenvalues();  // ascending
  const double lo = lambda(0), hi = lambda(lambda.size() - 1);
  if (!(lo > kSingularInformation * hi)) {
    int k = 0;
    while (k < lambda.size() && !(lambda(k) > kSingularInformation * hi)) ++k;
    out.null_space = d.asDiagonal() * eig.eigenvectors().leftCols(k);
    out.null_space.colwise().normalize();
    return out;
  }
  out.singular = false;
  out.condition = hi / lo;
  const Matrix Cn =
      eig.eigenvectors() * lambda.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  out.covariance = d.asDiagonal() * Cn * d.asDiagonal();
  out.covariance = (0.5 * (out.covariance + out.covariance.transpose())).eval();
  return out;
}

}  // namespace axzb

#endif  // AXZB_NUMERICS_INFORMATION_H_
