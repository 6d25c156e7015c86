// Observability diagnostics and plain-words warnings for a calibration
// result: how well the data determine X and Z, and whether they look wrong.
//
// Users of hand-eye tools most often get a wrong answer without a warning:
// too little rotation, a mis-detected target, a pose recorded at the wrong
// moment, a frame passed inverted. Degenerate data are an error before any
// solve (CheckObservable, validate.h); near-degenerate or suspicious data
// give the warnings below. Calibrate() (calibrate.h) attaches them to every
// result; ComputeDiagnostics works on any (X, Z).
//
// What is measured (pairs with use[i], see DiagnosticsOptions::use):
//  - Motion. The relative rotations of the flange between stations,
//    Log(R_Bi^T R_Bj) for all i < j (flange frame; those of A are the same
//    up to R_X and noise): their largest and smallest angles, and the
//    singular values s1 >= s2 >= s3 of the stacked rotation vectors (RMS
//    over the station pairs, degrees). The axis spread 2 atan(s2 / s1) is
//    the angle between the axes for two axes, about sqrt(2) delta for axes
//    within a cone of half-angle delta, 0 for a single axis. Above 200 used
//    pairs, over 200 of them evenly spaced in input order (O(n^2) otherwise).
//  - Information. F = sum_i J_i^T S_i^-1 J_i of the pair residuals e_i
//    (uncertainty.h) at (X, Z): the information matrix of the ML problem
//    (not of the Kronecker system: it is the same for every method and
//    carries the noise model). Its condition number after scaling to unit
//    diagonal (units drop out) is `information_condition`; C = F^-1 gives,
//    for the rotation of X (flange frame) and of Z (base frame), the worst
//    and best determined directions.
//  - Residuals, per pair and RMS (metrics.h), and the whitened size
//    d_i = sqrt(e_i^T S_i^-1 e_i) (chi with 6 degrees of freedom under the
//    model).
// Noise model: the given one; without one (GivenNoise, model/noise.h),
// isotropic noise on A estimated robustly from the residuals
// (MedianNoiseEstimate) and only residual-relative thresholds apply.
//
// Warning rules, each independent (the first words of each are fixed, tests
// and scripts may look for them):
//  1. "only N pairs": fewer than min_pairs (5) pairs. Below that a wrong
//     pair cannot be told from noise (3 pairs leave 6 redundant equations
//     for 12 unknowns), so rules 4 and 5 are skipped.
//  2. "rotations are small": the largest relative rotation below
//     min_rotation_deg (5 deg). The translations are determined through
//     I - R of the relative rotations, |I - R| = 2 sin(theta / 2): below
//     5 deg translation noise is amplified more than 10 times.
//  3. "rotations are about nearly one axis": the worst determined direction
//     of the rotation of X (or of Z) has a standard deviation more than
//     max_axis_ratio (10) times the best one, i.e. the data leave the
//     rotation about one axis poorly determined; for nearly parallel motion
//     axes this ratio is about 1 / (axis spread in radians), so 10 means a
//     spread of about 6 deg. Relative to the noise model through C; one
//     warning per unknown, with the axis and its deviation. A singular F
//     (the data barely determine X and Z) gives this rule too. Judged on C,
//     not on the axis spread: in A_i X = Z B_i the translations carry
//     rotation information too (flange positions spread over the working
//     volume fix the rotation about a common axis; positions on a circle
//     about it, as when one joint turns alone, do not).
//  4. "pairs[i] ... residual": d_i > outlier_ratio (3) times the median d
//     and d_i^2 above the chi-square-6 quantile of outlier_probability
//     (0.9999, 27.9): under the model such a pair has probability < 1e-7
//     (d^2 about 9 times the median), so clean data of any size do not
//     trigger it. Likely outliers; listed in one warning.
//  5. "the residuals are ... the noise model": with a given, non-zero model,
//     the median d_i^2 against the median of chi-square-6 (5.35, times
//     1 - 2 / n for the 12 fitted parameters); a ratio of deviations above
//     noise_ratio (3) says the model is too optimistic or a systematic error
//     is present, below 1 / noise_ratio that it is too pessimistic (the
//     uncertainty is then overstated). Skipped when rule 4 fires: an outlier
//     pulls a least-squares fit and inflates every residual.
//  6. "the A_i or the B_i look inverted": `kronecker` on the data as given,
//     with every A_i inverted, and with every B_i inverted; each scored by
//     sqrt(median_i(|e_rot,i|^2 + |e_t,i|^2 / L^2)), L the characteristic
//     length (problem.h), on all pairs (robust to a minority of outliers).
//     Fires when a single inversion scores below convention_ratio (0.1) of
//     the data as given, and names both options. Which side is inverted
//     cannot be told: with one side wrong, inverting A gives (X, Z) and
//     inverting B gives the same fit with X and Z swapped
//     (A_i X = Z B_i is A_i^-1 Z = X B_i^-1), so only the user's knowledge
//     of the frames decides. For the same reason both sides inverted is a
//     valid problem (X and Z swapped) and goes unnoticed, as does an
//     eye-to-hand setup read as eye-in-hand (problem.h). Needs at least 4
//     pairs (3 pairs fit nearly anything): not computed below.
//  7. Misreadings of the input, judged like rule 6 (kronecker's score with
//     a repair applied to every pose of one side, below convention_ratio of
//     the data as given; the best repair named, with the fix): rotation
//     blocks transposed (a 3x3 written column by column); quaternions read
//     in the wrong order ((x, y, z, w) taken as (w, x, y, z), or the other
//     way round); the translations of A and of B in different length units
//     (A's multiplied by 1000, 0.001, 100 or 0.01 fits better). Only when
//     rule 6 does not fire.
// Rule 3 needs a noise scale: without a given model it is skipped below
// min_pairs pairs (residuals of so few pairs give none). C is evaluated at
// DiagnosticsOptions::information_X/Z when set (Calibrate sets the
// maximum-likelihood estimate): a wrong estimate then cannot hide weak data.
#ifndef AXZB_CALIBRATION_DIAGNOSTICS_H_
#define AXZB_CALIBRATION_DIAGNOSTICS_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/core/option_names.h"
#include "axzb/model/metrics.h"
#include "axzb/model/observability.h"
#include "axzb/solvers/kronecker.h"

namespace axzb {

struct DiagnosticsOptions {
  // Pairs to judge (the inliers of a robust solve); empty: all. Per-pair
  // residuals are reported for every pair regardless.
  std::vector<bool> use;
  // The caller already inverted every A_i (B_i): rule 6 then advises
  // dropping the option instead of adding it.
  bool inverted_A = false;
  bool inverted_B = false;
  // Thresholds of the rules (header).
  int min_pairs = 5;
  double min_rotation_deg = 5.0;
  double max_axis_ratio = 10.0;
  double outlier_ratio = 3.0;
  double outlier_probability = 0.9999;
  double noise_ratio = 3.0;
  double convention_ratio = 0.1;
  // For rules 6 and 7.
  KroneckerOptions kronecker;
  // Options named in the advice in the caller's words (option_names.h).
  Caller caller = Caller::kCpp;
  // What counts as determined (model/observability.h): the result's
  // `observability`, which Calibrate() turns into an error.
  ObservabilityLimits limits;
  // Where the information (rule 3, `observability`) is measured: at the
  // estimate judged, under the diagnostics' noise model, unless these are
  // set. Calibrate() sets the maximum-likelihood estimate and its noise
  // model, so that a wrong estimate cannot hide weak data.
  std::optional<Rigid3> information_X, information_Z;
  std::optional<NoiseModel> information_noise;

  bool IsValid(std::string* error) const;
};

// How well one rotation (of X or of Z) is determined, from C = F^-1.
struct RotationDetermination {
  double worst_sigma_deg = 0.0;  // standard deviation about `worst_axis`
  double best_sigma_deg = 0.0;
  Eigen::Vector3d worst_axis = Eigen::Vector3d::Zero();  // unit; X: flange frame, Z: base frame
  double ratio = 0.0;  // worst / best
};

// Rule 6's scores: sqrt(median(|e_rot|^2 + |e_t|^2 / L^2)) of `kronecker`
// on the data as given and with one side inverted (infinity when that solve
// fails; NaN, not computed, below 4 pairs).
struct ConventionScores {
  double as_given = 0.0;
  double invert_A = 0.0;
  double invert_B = 0.0;
  // Rule 7's repairs by name ("transpose_A", "quaternion_B_w_last",
  // "units_A_x1000", ...) and their scores (computed when rule 6 does not
  // fire).
  std::vector<std::pair<std::string, double>> misreadings;
};

struct Diagnostics {
  int num_pairs = 0;  // all pairs
  int num_used = 0;   // the judged ones
  // Motion (header), degrees.
  double max_relative_rotation_deg = 0.0;
  double min_relative_rotation_deg = 0.0;
  Eigen::Vector3d rotation_spread_deg = Eigen::Vector3d::Zero();  // s1, s2, s3
  double axis_spread_deg = 0.0;
  Eigen::Vector3d dominant_axis = Eigen::Vector3d::Zero();  // flange frame, unit
  // Information (header); infinity when F is singular, and then X, Z below
  // are zero.
  double information_condition = 0.0;
  RotationDetermination X;
  RotationDetermination Z;
  // The directions of X and Z the used pairs leave undetermined under the
  // noise model (AssessObservability, options.limits, the characteristic
  // length as the scene's size), and why, from the motion (MotionReason).
  Observability observability;
  std::string undetermined_reason;
  // The noise model the whitening used, and where it came from.
  NoiseModel noise;
  bool noise_estimated = false;
  // Residuals: every pair, input order, and the RMS over the used ones.
  std::vector<PairResidual> residuals;
  PairResidual rms;
  std::vector<double> whitened;  // d_i, every pair
  double median_whitened = 0.0;  // over the used pairs
  // Rule 5's ratio of deviations (1 when the model is right); 0 without a
  // given non-zero model.
  double noise_model_ratio = 0.0;
  ConventionScores convention;
  std::vector<std::string> warnings;
};

// Fails with kInvalidOptions on bad options, kInvalidInput on bad pairs, X,
// Z or noise model, kTooFewPairs below 3 pairs (or used pairs).
StatusOr<Diagnostics> ComputeDiagnostics(const Problem& problem, const Rigid3& X,
                                         const Rigid3& Z,
                                         const DiagnosticsOptions& options = {});

}  // namespace axzb

#endif  // AXZB_CALIBRATION_DIAGNOSTICS_H_
