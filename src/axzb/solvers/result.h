// What every solver returns: a status with a message, X and Z, diagnostics.
// When the status is not kOk, X and Z are meaningless (see status.h).
#ifndef AXZB_SOLVERS_RESULT_H_
#define AXZB_SOLVERS_RESULT_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/model/metrics.h"
#include "axzb/model/uncertainty.h"

namespace axzb {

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

#endif  // AXZB_SOLVERS_RESULT_H_
