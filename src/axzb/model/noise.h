// The noise model of a problem, decided in one place, and the estimates of
// it that every weighted method shares.
//
// A Problem may carry a NoiseModel (problem.h): the per-axis deviations of
// the noise on A_i and on B_i. Every method that weights rotations against
// translations, or residuals against each other, reads it through
// GivenNoise:
//  - given, with at least one level above zero: the model, as given;
//  - absent, or every level zero: no usable model. An all-zero model claims
//    exact data, which gives neither a scale nor a balance between rotation
//    and translation, so it is treated as absent: the noise is estimated
//    from the residuals of a fit (EstimateNoise, or the robust
//    MedianNoiseEstimate while outliers may be present), and the result
//    says so.
// EstimateNoise separates the rotation noise of A from that of B where the
// data tell them apart (below); MedianNoiseEstimate attributes all the
// noise to A, isotropic per part (rotation, translation).
//
// Row balance. `kronecker` and `mpso` weight the 9 rotation rows of
// equation (10) against its 3 translation rows. With a model, to first
// order, the expected squared residual of one entry of each is (RowNoiseOf)
//     s_r^2 = 2/3 (sr_A^2 + sr_B^2),
//     s_t^2 = st_A^2 + st_B^2 + 2/3 sr_A^2 |t_X|^2
// (sr rotation deviations in radians, st translation deviations); without
// one, the mean squared row residuals of a fit (the rows' own estimate,
// kronecker_system.h). The balance length is L = s_t / s_r (BalanceLength).
#ifndef AXZB_MODEL_NOISE_H_
#define AXZB_MODEL_NOISE_H_

#include <optional>
#include <vector>

#include "axzb/core/problem.h"

namespace axzb {

// True when at least one level of `noise` is above zero.
bool HasNoiseScale(const NoiseModel& noise);

// The model the estimators use: problem.noise when it has a scale, else
// nullopt (estimate it). The only place that decides.
std::optional<NoiseModel> GivenNoise(const Problem& problem);

// The noise model from the residuals e_i (residual.h) of the used pairs
// (`use` empty: all) at (X, Z), by maximum likelihood of Gaussian e_i with
//     S_i = a P_rot + c P_trans + b G_i G_i^T,
// P_rot, P_trans the projections on the rotation and translation parts,
// G_i = [R_X; R_Z R_Bi [p]x] (p = R_X^T t_X) the map of B's rotation noise
// into e_i (residual.h): a = sr_A^2, b = sr_B^2, c = st_A^2 + st_B^2 (Fisher
// scoring, a, b, c >= 0), each scaled by 6k / (6k - 12) for the 12 fitted
// parameters (k used pairs). What the data can tell apart, and what they
// cannot:
//  - rotation noise on B moves the translation residuals through the lever
//    arm |p| and correlates them with the rotation residuals, which rotation
//    noise on A does not: so sr_A and sr_B are told apart through |p|; when
//    their basis matrices are nearly proportional (|correlation| >= 0.999 of
//    the scores), or when the standard error of sr_B^2 is above a quarter of
//    it, all rotation noise goes to A: S_i = diag(a I, c I), estimated by the
//    mean squared residual per axis;
//  - isotropic translation noise on A and on B give the same S_i (R_Z R_Z^T
//    = I): only their sum is determined, and it is attributed to A.
// Zero parts are floored as FloorNoise does (the model stays usable on exact
// data).
NoiseModel EstimateNoise(const std::vector<PosePair>& pairs, const Rigid3& X, const Rigid3& Z,
                         const std::vector<bool>& use = {});

// The same from medians, for data that may hold outliers (breakdown point
// 50%): per part sqrt(median |e|^2 / m3), m3 the median of chi-square with 3
// degrees of freedom.
NoiseModel MedianNoiseEstimate(const std::vector<PosePair>& pairs, const Rigid3& X,
                               const Rigid3& Z, const std::vector<bool>& use = {});

// Zero levels floored so that an exact side acts as a (numerically) hard
// constraint instead of making a covariance singular: rotation at 1e-9 of
// the largest rotation level (or 1e-9 rad), translation at 1e-9 of the
// largest translation level (or 1e-9 of the largest rotation level times
// `length`, a length of the data).
NoiseModel FloorNoise(const NoiseModel& noise, double length);

// Expected squared residual per entry of a rotation row and of a
// translation row of equation (10) (header).
struct RowNoise {
  double rotation = 0.0;     // rad^2
  double translation = 0.0;  // squared length unit
};
RowNoise RowNoiseOf(const NoiseModel& noise, double tx_norm);

// L = s_t / s_r, in the unit of `length_scale` (a characteristic length L0
// of the data), clamped to [1e-4, 1e4] L0. nullopt when either is zero (to
// 1e-24 rad^2, or 1e-24 L0^2): exact data, or residuals at rounding, say
// nothing about the balance, and callers keep the data's scale L0.
std::optional<double> BalanceLength(const RowNoise& row, double length_scale);

}  // namespace axzb

#endif  // AXZB_MODEL_NOISE_H_
