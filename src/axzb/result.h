// What every solver returns: a status with a message, X and Z, diagnostics.
// When the status is not kOk, X and Z are meaningless (see status.h).
#ifndef AXZB_RESULT_H_
#define AXZB_RESULT_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/rigid3.h"
#include "axzb/status.h"

namespace axzb {


// Residual of one pair in equation (1), split as in (3) and (4):
// rotation: the angle between R_A R_X and R_Z R_B, in degrees;
// translation: ||R_A t_X + t_A - R_Z t_B - t_Z||, in the data's unit.
struct PairResidual {
  double rotation_deg = 0.0;
  double translation = 0.0;
};

// First-order covariance of (X, Z) in the perturbation convention of
// CONTRACT.md: X' = (R_X Exp(w_X), t_X + v_X), likewise Z; parameters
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

struct CalibrationResult {
  Status status = Status::kInvalidInput;
  std::string message;  // empty when kOk and nothing to say

  Rigid3 X;  // camera_from_flange (see problem.h)
  Rigid3 Z;  // world_from_base

  // Solver-specific scalar diagnostics (iterations, final cost, smallest
  // singular value, ...), keyed by a snake_case name. Sorted, so output is
  // deterministic.
  std::map<std::string, double> info;
  // Plain-words warnings about weak data or a doubtful result.
  std::vector<std::string> warnings;
  // Filled by Calibrate(): residual of every pair, in input order.
  std::vector<PairResidual> residuals;
  // Filled by methods that estimate it (ml).
  std::optional<Uncertainty> uncertainty;
  // Filled by the robust path (robust.h): one flag per input pair, input
  // order, true for the pairs judged inliers (the ones the result is
  // computed from).
  std::optional<std::vector<bool>> inliers;

  bool ok() const { return status == Status::kOk; }
};

// A failed result with the given status and message.
CalibrationResult Failure(Status status, std::string message);

}  // namespace axzb

#endif  // AXZB_RESULT_H_
