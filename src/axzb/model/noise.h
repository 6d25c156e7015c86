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
// Estimates attribute all the noise to A, isotropic per part (rotation,
// translation): the model `ml` then maximizes the likelihood of.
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

// Isotropic noise on A from the residuals e_i (residual.h) of the used
// pairs (`use` empty: all) at (X, Z): per part, sqrt(sum |e|^2 / (3 k - 6)),
// k used pairs (12 parameters fitted; at least 1 degree of freedom).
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
