// The residual of one pair of A_i X = Z B_i in the perturbation convention
// of the noise model (docs/formats.md: R (+) w = R Exp(w), t (+) v = t + v),
// its derivatives and its first-order covariance: the building blocks of
// `ml`, the uncertainty, the robust path, the diagnostics, the planner and
// the drift check.
//
//     A^_i = Z B_i X^-1,   e_i = A_i (-) A^_i = (Log(R^_A^T R_A), t_A - t^_A).
// To first order in the noise, e_i = n_Ai - J_Bi n_Bi with
//     J_Bi = [ R_X               0   ]      p = R_X^T t_X,
//            [ R_Z R_B [p]x     R_Z  ]
// so Cov(e_i) = S_i = Sigma_A + J_Bi Sigma_B J_Bi^T (Sigma = diag(sr^2 I,
// st^2 I) per side). Zero noise levels are floored (FloorNoise, noise.h), so
// that an exact side acts as a (numerically) hard constraint instead of
// making S_i singular.
#ifndef AXZB_MODEL_RESIDUAL_H_
#define AXZB_MODEL_RESIDUAL_H_

#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"

namespace axzb {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix6x12d = Eigen::Matrix<double, 6, 12>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// The residual e_i of one pair alone (cheaper than LinearizePair).
Vector6d PairError(const PosePair& pair, const Rigid3& X, const Rigid3& Z);

// The residual e_i of one pair and its derivatives.
struct PairLinearization {
  Vector6d residual;       // e_i = (rotation, translation)
  Matrix6x12d jacobian;    // d e_i / d(w_X, v_X, w_Z, v_Z), exact
  Matrix6d noise_b_jacobian;  // J_Bi: d A^_i / d n_Bi, first order
  // d e_i / d(w_B, v_B) for B_i perturbed as (R_B Exp(w_B), t_B + v_B),
  // exact: -diag(Jl^-1(e_rot), I) J_Bi.
  Matrix6d b_jacobian;
};
PairLinearization LinearizePair(const PosePair& pair, const Rigid3& X, const Rigid3& Z);

// J_Bi alone (as in PairLinearization::noise_b_jacobian).
Matrix6d NoiseBJacobian(const PosePair& pair, const Rigid3& X, const Rigid3& Z);

// S_i = Sigma_A + J_Bi Sigma_B J_Bi^T (zero levels floored, see above).
Matrix6d ResidualCovariance(const Matrix6d& noise_b_jacobian, const NoiseModel& noise);

// d_i^2 = e_i^T S_i^-1 e_i of every pair at (X, Z) under `noise`: chi-square
// with 6 degrees of freedom under the model.
std::vector<double> SquaredWhitenedResiduals(const std::vector<PosePair>& pairs,
                                             const Rigid3& X, const Rigid3& Z,
                                             const NoiseModel& noise);

}  // namespace axzb

#endif  // AXZB_MODEL_RESIDUAL_H_
