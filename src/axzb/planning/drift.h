// The drift check: do new stations still agree with a calibration?
//
// Given the calibration's estimate (X^, Z^), its noise model and its
// covariance C (12 x 12, docs/formats.md order), and m new pairs, the residual of
// new pair i (residual.h) is to first order
//     e_i = J_i (delta - eps) + n_i,    n_i ~ N(0, S_i),   eps ~ N(0, C),
// delta the change of (X, Z) since the calibration and eps the calibration's
// own error (shared by every station).
//
// Per station: d_i^2 = e_i^T (S_i + J_i C J_i^T)^-1 e_i, chi-square with 6
// degrees of freedom when nothing changed; a station is inconsistent when
// its p-value is below station_alpha / m (Bonferroni over the stations).
// These flags say which station disagrees (a bad pose, a wrong image); they
// do not decide the overall verdict.
//
// Overall, the question asked is "has X or Z changed", a few parameters, so
// the test is on them rather than on the sum of every residual: the GLS
// estimate of the change
//     delta^ = F^-1 sum_i G_i^T r_i,   F = sum_i G_i^T G_i   (WhitenPair),
// has covariance V = F^-1 + C when nothing changed; the Wald statistics of
// its X block and of its Z block, T = delta^_b^T V_bb^-1 delta^_b, are each
// chi-square with 6 degrees of freedom (the other block free), and each is
// tested at alpha / 2 (Bonferroni over the two), so that an unchanged
// calibration is flagged with probability at most alpha. The estimated
// change is reported as rotation |w| (degrees) and translation |v|, in the
// docs/formats.md perturbation (X' = R_X Exp(w), t_X + v). When the new
// stations do not determine all 12 parameters (F singular: too few or
// too similar stations) the overall test falls back to the joint
// chi-square of every residual under the full covariance (6 m degrees of
// freedom), and no change is estimated.
#ifndef AXZB_PLANNING_DRIFT_H_
#define AXZB_PLANNING_DRIFT_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/model/residual.h"

namespace axzb {

// A calibration as `calibrate` reports it.
struct CalibrationEstimate {
  Rigid3 X;
  Rigid3 Z;
  NoiseModel noise;
  // The first-order covariance of (X, Z); absent: the calibration is taken
  // as exact (the test is then too sensitive by the calibration's error).
  std::optional<Eigen::Matrix<double, 12, 12>> covariance;
};

struct DriftOptions {
  // The probability of flagging an unchanged calibration (overall verdict).
  double alpha = 0.01;
  // The family-wise level of the per-station flags.
  double station_alpha = 0.01;
  // A unit name for the verdict's translations ("mm"); empty: none.
  std::string length_unit;

  // 0 < alpha < 1, 0 < station_alpha < 1.
  bool IsValid(std::string* error) const;
};

struct StationDrift {
  double mahalanobis_squared = 0.0;  // d_i^2
  double p_value = 1.0;
  bool consistent = true;
  double rotation_deg = 0.0;         // |rotation part of e_i|, degrees
  double translation = 0.0;          // |translation part of e_i|
};

// The estimated change of X or of Z and its test.
struct ChangeTest {
  Vector6d change = Vector6d::Zero();        // (w, v): rotation radians, translation
  Matrix6d covariance = Matrix6d::Zero();    // V_bb
  double rotation_deg = 0.0;                 // |w| in degrees
  double translation = 0.0;                  // |v|
  double statistic = 0.0;                    // T, chi-square 6 under no change
  double threshold = 0.0;                    // its critical value at alpha / 2
  double p_value = 1.0;
  bool changed = false;
};

struct DriftReport {
  std::vector<StationDrift> stations;
  // False when the new stations do not determine the change (header); the
  // tests below are then empty and the verdict comes from the joint test.
  bool change_estimated = false;
  ChangeTest X;
  ChangeTest Z;
  // The joint chi-square of every residual (6 m degrees of freedom).
  double joint_statistic = 0.0;
  double joint_p_value = 1.0;
  bool consistent = true;
  // "consistent: ..." or "the calibration no longer holds: X ... has moved
  // by about 0.80 deg / 2.00 mm since the calibration".
  std::string verdict;
};

// Fails with kInvalidOptions on bad options, kInvalidInput on bad pairs (as
// calibrate checks them, with the pair named), a non-rigid X or Z, a noise
// model without a scale or a covariance that is not symmetric positive
// semidefinite.
StatusOr<DriftReport> CheckDrift(const CalibrationEstimate& calibration,
                                 const std::vector<PosePair>& new_pairs,
                                 const DriftOptions& options = {});

}  // namespace axzb

#endif  // AXZB_PLANNING_DRIFT_H_
