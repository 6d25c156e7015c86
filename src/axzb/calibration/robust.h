// Outlier-robust calibration: RANSAC over minimal sets of pairs, then the
// chosen method on the pairs judged inliers (docs/formats.md, `--robust`).
//
// An outlier is a pair that does not satisfy A_i X = Z B_i within the
// noise: a mis-detected target, a pose recorded at the wrong moment, a frame
// passed inverted for that station only. One such pair moves every
// least-squares method (the closed forms and `ml` alike) by far more than the
// noise. This layer sits over the solvers (STYLE.md item 5) and uses only the
// dispatcher (solve.h), `kronecker` and RefineMl (ml.h).
//
// Inlier test. The residual of pair i is e_i = A_i (-) Z B_i X^-1 with its
// first-order covariance S_i (uncertainty.h); under the model
// d_i^2 = e_i^T S_i^-1 e_i is chi-square with 6 degrees of freedom, and the
// pair is an inlier when d_i^2 <= q, q the chi-square-6 quantile of
// `inlier_probability` (0.999: q = 22.46; a clean pair is rejected with
// probability ~1e-3 when the model is right).
//  - With a noise model (GivenNoise, model/noise.h) S_i comes from it.
//  - Without one the noise is taken as isotropic on A, as `ml` does, with
//    deviations estimated from the residuals: while searching, robustly
//    (MedianNoiseEstimate; breakdown point 50%); for the final
//    classification, from the inliers' residuals (EstimateNoise).
//
// Algorithm.
//  1. Hypotheses: `kronecker` (the closed form, microseconds) on 3 pairs
//     drawn without repetition from a seeded Rng (random.h). A sample must
//     determine X and Z (the degeneracy test of DEGENSAC, Chum, Werner,
//     Matas 2005, for this problem): the rotations r_i = Log(R_B0^T R_Bi) of
//     its stations relative to the first must include one of at least
//     theta = min_sample_rotation_deg and another of at least theta whose
//     axis lies at least phi = min_sample_axis_deg from the first's. X and
//     Z need two relative rotations about non-parallel axes (Shiu and
//     Ahmad 1989; Zhuang et al. 1994); a smaller angle leaves the axis to
//     the noise, and the hypothesis from such a sample agrees with every
//     station that shares its orientations whatever its X and Z. theta and
//     phi are at most half of what the whole data offer (the same measure
//     on every station), so that data with little motion still get
//     samples. Samples that fail are skipped (they count as samples).
//  2. Score: with a noise model, MSAC, sum_i min(d_i^2, q); without one, the
//     least-median-of-squares criterion extended to two units: the product
//     of the median rotation residual and the median translation residual
//     (the volume of the robust residual ellipsoid; unchanged in ranking by
//     the length unit). A hypothesis whose inliers fail the test of step 1
//     cannot become the best (a degenerate consensus, e.g. the stations of
//     one orientation, never wins).
//  3. Local optimization (LO-RANSAC): a new best hypothesis is refined by
//     `kronecker` on its inliers, up to `local_steps` times while the score
//     improves (a 3-pair fit is far noisier than the inliers' fit).
//     After sampling, the plain maximum-likelihood fit on every pair is
//     scored the same way and replaces the best when it explains at least
//     as many pairs: the robust path never drops pairs that a non-robust
//     fit explains within the noise.
//  4. Adaptive stop: after N samples with N >= min_samples and
//     (1 - P)^N <= 1 - confidence, P = C(k,3) / C(n,3) the probability that a
//     sample is all inliers for the k inliers of the best hypothesis;
//     never more than max_samples.
//  5. Fit: `kronecker` on the inliers, then RefineMl (ml.h) from it with
//     the robust `loss` on the whitened residuals (a Huber loss down-weights
//     the few borderline pairs that pass the test).
//  6. Classification of every pair with that fit (noise model given, or
//     re-estimated from the inliers), against q times the scale c of the
//     residuals under the consensus's fit: c = max(1, median of d_i^2 over
//     every pair / the median of a chi-square-6), 1 when the noise model
//     holds, larger when real residuals are wider than the model says (the
//     given model is a floor: the judgement is never stricter than it; the
//     median breaks down, as without a model, when more than half the
//     pairs are outliers); when it differs from the set that was
//     fitted, steps 5-6 run again, at most `refit_rounds` times. The
//     classification is thus the same whatever the method: it judges the
//     data with the most accurate estimate, not the method's accuracy.
//  7. The method on the final inliers (for `ml`, the fit of step 5 on them):
//     the result is computed from exactly the pairs flagged as inliers.
//
// Determinism: the same data and options give the same samples, inliers
// and result, bit for bit (one thread, fixed seed, no wall-clock input).
//
// What it cannot do: it needs a consensus of at least 3 pairs that agree
// within the noise (fails with kDegenerate otherwise: "no consensus"); it
// cannot tell a wrong convention applied to every pair (that is no outlier:
// see the convention rule of diagnostics.h), nor a systematic error shared
// by all pairs (a time offset, a bad intrinsic calibration). Without a noise
// model more than half the pairs being outliers breaks the median estimate.
#ifndef AXZB_CALIBRATION_ROBUST_H_
#define AXZB_CALIBRATION_ROBUST_H_

#include <cstdint>
#include <string>
#include <vector>

#include "axzb/calibration/result.h"
#include "axzb/calibration/solve.h"
#include "axzb/core/problem.h"

namespace axzb {

// The robust path needs the 3 pairs of a minimal set and at least one more
// to check them against.
constexpr int kRobustMinPairs = 4;

struct RobustOptions {
  // Seed of the sampling; the same seed gives the same result.
  uint64_t seed = 1;
  // P(a clean pair passes the inlier test) under the noise model; sets the
  // chi-square-6 threshold q (header).
  double inlier_probability = 0.999;
  // Stop sampling once an all-inlier sample was drawn with this probability
  // (step 4).
  double confidence = 0.9999;
  int min_samples = 50;
  int max_samples = 1000;
  // The motion a minimal sample must have (step 1), at most half the data's.
  double min_sample_rotation_deg = 2.0;
  double min_sample_axis_deg = 5.0;
  // Refinements of a new best hypothesis on its inliers (step 3).
  int local_steps = 3;
  // Fit-and-classify rounds at most (step 6).
  int refit_rounds = 3;
  // The loss of the final `ml` fit and its scale a, in whitened units
  // (ml.h): 4.1 = sqrt of the chi-square-6 quantile 0.99, so that only the
  // 1% most extreme clean pairs are down-weighted.
  MlLoss loss = MlLoss::kHuber;
  double loss_scale = 4.1;

  bool IsValid(std::string* error) const;
};

// The result of `method` on the inliers, with `robust` (RobustSummary) and
// `inliers` (one flag per pair, input order) filled; a warning lists the
// pairs left out.
CalibrationResult SolveRobust(Method method, const Problem& problem,
                              const SolverOptions& solver = {},
                              const RobustOptions& options = {});

}  // namespace axzb

#endif  // AXZB_CALIBRATION_ROBUST_H_
