// `ml`: maximum-likelihood estimate of X and Z under the noise model of
// docs/formats.md, with its first-order uncertainty. The default method.
//
// Model (problem.h, uncertainty.h): the measured A_i and B_i are the true
// poses perturbed as (R Exp(w), t + v) with independent zero-mean Gaussian
// w, v of the given per-axis deviations. With the residual of pair i
//     e_i = A_i (-) Z B_i X^-1 = (Log(R^_A^T R_A), t_A - t^_A)
// and its first-order covariance S_i = Sigma_A + J_Bi Sigma_B J_Bi^T
// (uncertainty.h), the estimate minimizes
//     sum_i e_i^T S_i^-1 e_i                                          (ML)
// over X and Z on SE(3). Noise on A only: S_i is constant and this is the
// exact likelihood. Noise on B (alone or with A): S_i depends on X and Z; it
// is re-evaluated at each estimate, giving the first-order
// errors-in-variables estimator (the true B_i eliminated as nuisance
// parameters), which reaches the Cramer-Rao bound of the model to first
// order.
//
// Solver: Ceres Levenberg-Marquardt over (q_X, t_X, q_Z, t_Z), quaternions
// on ceres::EigenQuaternionManifold, the residuals of every pair whitened
// by L_i^-1 (S_i = L_i L_i^T, at the start), with exact analytic Jacobians
// (LinearizePair); started from `kronecker` (the best closed form here,
// balanced by the same noise model). Then Gauss-Newton steps re-evaluating
// S_i: LM accepts steps by the cost, which rounding makes flat within ~1e-10
// of the minimum, while the gradient stays exact, so these steps reach the
// stationary point to rounding (pair order and length unit then change
// nothing beyond it). The returned cost is never above the start's: if the
// search ends worse, the start is returned with a warning.
//
// Without a noise model (absent or all zero: GivenNoise, model/noise.h) the
// noise is taken as isotropic on A with its rotation and translation
// deviations estimated from the residuals (EstimateNoise), re-estimated
// after each round; the result says so in `warnings` and its summary.
//
// Uncertainty: the first-order covariance (FirstOrderCovariance) at the
// estimate, under the given or estimated model, in the docs/formats.md
// convention (w_X, v_X, w_Z, v_Z).
//
// Units: the model carries the length unit (translation deviations), so the
// estimate does not depend on it. Needs n >= 3 pairs with rotations about two
// axes or more.
#ifndef AXZB_SOLVERS_ML_H_
#define AXZB_SOLVERS_ML_H_

#include <optional>
#include <string>
#include <vector>

#include "axzb/core/problem.h"
#include "axzb/solvers/kronecker.h"
#include "axzb/solvers/solution.h"

namespace axzb {

// A robust loss on each pair's whitened squared residual s_i = |L_i^-1 e_i|^2
// (chi-square with 6 degrees of freedom under the model), for fits that may
// hold a few outliers (robust.h). The objective becomes sum_i rho(s_i):
//   kNone    rho(s) = s, the (ML) objective; the default, and with it the
//            results are those of the plain objective bit for bit;
//   kHuber   rho(s) = s for s <= a^2, 2 a sqrt(s) - a^2 beyond (Ceres HuberLoss);
//   kCauchy  rho(s) = a^2 log(1 + s / a^2) (Ceres CauchyLoss),
// a = loss_scale. With a loss, LM runs with one residual block per pair
// under the Ceres loss, and the Gauss-Newton polish weights each pair by
// rho'(s_i) (iteratively reweighted least squares) and accepts a step only if
// it lowers sum_i rho(s_i). The uncertainty is still the first-order
// covariance of the plain objective (every pair weighted 1).
enum class MlLoss { kNone, kHuber, kCauchy };
const char* MlLossToString(MlLoss loss);  // "none", "huber", "cauchy"
std::optional<MlLoss> StringToMlLoss(const std::string& name);

struct MlOptions {
  // The closed-form start.
  KroneckerOptions start;
  // Ceres iterations per round.
  int max_iterations = 50;
  // Gauss-Newton steps after LM, each re-evaluating S_i (and the estimated
  // noise) when they depend on X and Z; stops early when a step moves the
  // estimate by less than 1e-14 (relative) or would raise the cost.
  int polish_steps = 6;
  // Attach the first-order covariance (result.uncertainty).
  bool compute_uncertainty = true;
  // The loss (MlLoss) and its scale a, in whitened units: pairs with
  // s_i > a^2 are down-weighted. 4.1 = sqrt of the chi-square-6 quantile 0.99.
  MlLoss loss = MlLoss::kNone;
  double loss_scale = 4.1;

  bool IsValid(std::string* error) const;
};

struct MlSummary {
  // Half the (ML) objective, or half sum_i rho(s_i) with a loss, at the final
  // weights: at the start and at the result.
  double start_cost = 0.0;
  double final_cost = 0.0;
  int iterations = 0;    // Ceres Levenberg-Marquardt iterations
  int polish_steps = 0;  // Gauss-Newton steps taken
  // Without a noise model: the estimated isotropic noise on A.
  bool noise_estimated = false;
  double estimated_rotation_sigma_deg = 0.0;
  double estimated_translation_sigma = 0.0;
  std::vector<SummaryField> Fields() const;
};

Solution<MlSummary> SolveMl(const Problem& problem, const MlOptions& options = {});

// The same refinement from a given start (X0, Z0) instead of `kronecker`
// (for robust estimation, or a user's prior calibration). The start's
// rotations are projected onto SO(3) first.
Solution<MlSummary> RefineMl(const Problem& problem, const Rigid3& X0, const Rigid3& Z0,
                             const MlOptions& options = {});

}  // namespace axzb

#endif  // AXZB_SOLVERS_ML_H_
