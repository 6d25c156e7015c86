// `ml`: maximum-likelihood estimate of X and Z under the noise model of
// docs/formats.md, with its first-order uncertainty. The default method.
//
// Model (problem.h): the measured A_i and B_i are the true poses perturbed
// as (R Exp(w), t + v) with independent zero-mean Gaussian w, v of the given
// per-axis deviations, and the true poses satisfy A^_i X = Z B^_i. The
// estimate minimizes the negative log-likelihood
//     1/2 sum_i |A_i (-) Z B^_i X^-1|^2_A + |B^_i (-) B_i|^2_B          (ML)
// over X, Z on SE(3) and, when B is noisy, the true flange poses B^_i
// (errors in variables: nuisance parameters, eliminated per pair;
// internal/ml_objective.h). This is the exact likelihood of the model, not a
// first-order approximation of it: with noise on A only it is
// sum_i e_i^T Sigma_A^-1 e_i (residual.h); with noise on B it reaches the
// Cramer-Rao bound (uncertainty.h) where the first-order theory holds.
//
// Starts. The cost can have several local minima on weak data (few
// stations, a few degrees of rotation, metres of lever arm). ml refines from
// every closed form that succeeds (kronecker, shah, zhuang, dornaika, li;
// kronecker balanced by the same noise model) and keeps the lowest cost; a
// start from which one Gauss-Newton step lands within one standard
// deviation of an already found minimum is in that minimum's basin and is
// not refined again.
// RefineMl starts from a given (X0, Z0) alone.
//
// Convergence is verified: Levenberg-Marquardt accepts only steps that lower
// the cost, and at the end the Newton decrement (the decrease a full Newton
// step would still give) must be below 1e-10 (1 + cost). A result that is not
// at a minimum is an error, never an ok status: kDegenerate naming the
// direction when the data do not determine X and Z where it stopped
// (CheckDetermined, model/observability.h), else kNoConvergence.
//
// Without a noise model (absent or all zero: GivenNoise, model/noise.h) the
// noise is estimated from the residuals (EstimateNoise: the rotation noise of
// A and of B told apart through the lever arm where the data determine both,
// the translation noise attributed to A) and re-estimated at each estimate
// until it settles (at most max_noise_rounds); starts are then compared by
// the Gaussian likelihood with the estimated model, log-determinants
// included. The result says so in `warnings` and its summary.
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

// A robust loss on each pair's term s_i of (ML) (its whitened squared
// residual, chi-square with 6 degrees of freedom under the model), for fits
// that may hold a few outliers (robust.h). The objective becomes
// 1/2 sum_i rho(s_i):
//   kNone    rho(s) = s, the (ML) objective; the default;
//   kHuber   rho(s) = s for s <= a^2, 2 a sqrt(s) - a^2 beyond (as Ceres' HuberLoss);
//   kCauchy  rho(s) = a^2 log(1 + s / a^2) (as Ceres' CauchyLoss),
// a = loss_scale, minimized by iteratively reweighted Levenberg-Marquardt
// (each pair weighted by rho'(s_i); a step is accepted only if it lowers the
// objective). The uncertainty is still the first-order covariance of the
// plain objective (every pair weighted 1).
enum class MlLoss { kNone, kHuber, kCauchy };
const char* MlLossToString(MlLoss loss);  // "none", "huber", "cauchy"
std::optional<MlLoss> StringToMlLoss(const std::string& name);

struct MlOptions {
  // The kronecker start's options (the other closed forms use their
  // defaults).
  KroneckerOptions start;
  // Refine from every closed form (header); false: from kronecker alone.
  bool all_starts = true;
  // Levenberg-Marquardt iterations per refinement (per noise round).
  int max_iterations = 100;
  // Without a noise model: estimate-and-refine rounds until the estimated
  // noise changes by less than 1e-6 (relative).
  int max_noise_rounds = 20;
  // Attach the first-order covariance (result.uncertainty).
  bool compute_uncertainty = true;
  // The loss (MlLoss) and its scale a, in whitened units: pairs with
  // s_i > a^2 are down-weighted. 4.1 = sqrt of the chi-square-6 quantile 0.99.
  MlLoss loss = MlLoss::kNone;
  double loss_scale = 4.1;

  bool IsValid(std::string* error) const;
};

struct MlSummary {
  // The (ML) objective, or 1/2 sum_i rho(s_i) with a loss, under the final
  // noise model: at the chosen start and at the result.
  double start_cost = 0.0;
  double final_cost = 0.0;
  int iterations = 0;  // Levenberg-Marquardt iterations of the chosen refinement
  // Starts tried and refined, and distinct minima found among them (header).
  int starts = 0;
  int refined_starts = 0;
  int minima = 0;
  // The method of the start that gave the result ("kronecker", ...; "given"
  // for RefineMl).
  std::string start_method;
  // The Newton decrement at the result (header): below 1e-10 (1 + cost).
  double decrement = 0.0;
  // Without a noise model: the estimated model (EstimateNoise): rotation
  // noise of A and of B, translation noise (attributed to A).
  bool noise_estimated = false;
  double estimated_rotation_sigma_deg = 0.0;    // of A
  double estimated_rotation_sigma_b_deg = 0.0;  // of B
  double estimated_translation_sigma = 0.0;
  int noise_rounds = 0;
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
