// First-order uncertainty of (X, Z) under the noise model of docs/formats.md,
// and the Cramer-Rao bound.
//
// With the residual e_i of pair i and its covariance S_i (residual.h) and
// J_i = de_i / d(w_X, v_X, w_Z, v_Z) (12 columns), the information of the
// data about (X, Z) is
//     F = sum_i J_i^T S_i^-1 J_i,
// and C = F^-1 is the first-order covariance of the maximum-likelihood
// estimate. For noise on both A and B this is also the bound of the
// errors-in-variables model with the true B_i as nuisance parameters
// (eliminating them by the Schur complement gives S_i, by Woodbury).
// Evaluated at the true X, Z and the noise-free pairs with the true noise
// model, C is the Cramer-Rao bound of every unbiased estimator.
#ifndef AXZB_MODEL_UNCERTAINTY_H_
#define AXZB_MODEL_UNCERTAINTY_H_

#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"
#include "axzb/core/status.h"
#include "axzb/model/residual.h"

namespace axzb {


// First-order covariance of (X, Z) in the perturbation convention of
// docs/formats.md: X' = (R_X Exp(w_X), t_X + v_X), likewise Z; parameters
// ordered (w_X, v_X, w_Z, v_Z), rotations in radians.
struct Uncertainty {
  Eigen::Matrix<double, 12, 12> covariance =
      Eigen::Matrix<double, 12, 12>::Zero();
  // sqrt(trace) of the 3x3 blocks: the expected RMS errors.
  double x_rotation_deg() const;
  double x_translation() const;
  double z_rotation_deg() const;
  double z_translation() const;
};

// One pair whitened: with S_i = L_i L_i^T (Cholesky), r_i = L_i^-1 e_i and
// G_i = L_i^-1 J_i, so that the pair's term of F is G_i^T G_i and its term
// of the (ML) objective |r_i|^2. The planner's and the incremental
// calibration's low-rank updates are built on it; InformationMatrix sums it.
struct WhitenedPair {
  Vector6d residual;
  Matrix6x12d jacobian;
};
WhitenedPair WhitenPair(const PosePair& pair, const Rigid3& X, const Rigid3& Z,
                        const NoiseModel& noise);

// F = sum_i J_i^T S_i^-1 J_i at (X, Z): the information matrix, in the order
// (w_X, v_X, w_Z, v_Z), zero levels floored. No checks: the inputs must be
// valid (FirstOrderCovariance checks them); F may be singular.
Eigen::Matrix<double, 12, 12> InformationMatrix(const std::vector<PosePair>& pairs,
                                                const Rigid3& X, const Rigid3& Z,
                                                const NoiseModel& noise);

// C = F^-1 (InvertInformation of numerics/information.h: the one inversion
// path, one threshold); kDegenerate when F is singular.
StatusOr<Uncertainty> UncertaintyFromInformation(const Eigen::Matrix<double, 12, 12>& information);

// C = F^-1 = (sum_i J_i^T S_i^-1 J_i)^-1 at (X, Z). Fails with kDegenerate when F is
// singular (the data do not determine X and Z), kInvalidInput on a bad noise
// model or pairs.
StatusOr<Uncertainty> FirstOrderCovariance(const std::vector<PosePair>& pairs,
                                           const Rigid3& X, const Rigid3& Z,
                                           const NoiseModel& noise);

// The Cramer-Rao bound: FirstOrderCovariance at the truth, on the
// noise-free pairs, with the true noise model.
inline StatusOr<Uncertainty> CramerRaoBound(const std::vector<PosePair>& true_pairs,
                                            const Rigid3& X_true, const Rigid3& Z_true,
                                            const NoiseModel& noise) {
  return FirstOrderCovariance(true_pairs, X_true, Z_true, noise);
}

// The expected value of the paper's error ||X^ - X||_F^2 + ||Z^ - Z||_F^2
// to first order for an estimate with covariance C:
// 2 tr C_wX + tr C_vX + 2 tr C_wZ + tr C_vZ (||R Exp(w) - R||_F^2 ~ 2 |w|^2).
double ExpectedPaperError(const Uncertainty& uncertainty);

}  // namespace axzb

#endif  // AXZB_MODEL_UNCERTAINTY_H_
