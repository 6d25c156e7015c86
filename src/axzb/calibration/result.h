// What the calibration path returns (Solve, SolveRobust, Calibrate): the
// solution of one method with its typed summary, and what the path adds
// (the residual of every pair, the robust summary and inlier flags).
#ifndef AXZB_CALIBRATION_RESULT_H_
#define AXZB_CALIBRATION_RESULT_H_

#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/model/metrics.h"
#include "axzb/model/uncertainty.h"
#include "axzb/solvers/dornaika.h"
#include "axzb/solvers/dornaika_lm.h"
#include "axzb/solvers/kronecker.h"
#include "axzb/solvers/kronecker_paper.h"
#include "axzb/solvers/li.h"
#include "axzb/solvers/ml.h"
#include "axzb/solvers/mpso.h"
#include "axzb/solvers/shah.h"
#include "axzb/solvers/solution.h"
#include "axzb/solvers/zhuang.h"

namespace axzb {

// The summary of whichever method ran (std::monostate when none did: a
// failure before any solve).
using SolverSummary =
    std::variant<std::monostate, KroneckerSummary, KroneckerPaperSummary, ZhuangSummary,
                 DornaikaSummary, DornaikaLmSummary, MlSummary, MpsoSummary, ShahSummary,
                 LiSummary>;

// Its fields by name (none for std::monostate), the JSON `info`.
std::vector<SummaryField> SummaryFields(const SolverSummary& summary);

// What the robust path did (robust.h); written out with the prefix
// "robust_".
struct RobustSummary {
  int inliers = 0;
  int outliers = 0;
  int samples = 0;         // RANSAC samples drawn
  int rounds = 0;          // fit-and-classify rounds
  double threshold = 0.0;  // on d_i^2: the chi-square-6 quantile times scale
  double scale = 1.0;      // of the residuals under the consensus (robust.h)
  bool noise_estimated = false;
  // The estimated isotropic noise on A, when noise_estimated.
  double rotation_sigma_deg = 0.0;
  double translation_sigma = 0.0;
  std::vector<SummaryField> Fields() const;
};

// A method's solution (solution.h: status, X, Z, summary, warnings,
// uncertainty) with what the calibration path adds.
struct CalibrationResult : Solution<SolverSummary> {
  // Filled by Calibrate(): residual of every pair, in input order.
  std::vector<PairResidual> residuals;
  // Filled by the robust path: its summary, and one flag per input pair
  // (input order), true for the pairs judged inliers (the ones the result
  // is computed from).
  std::optional<RobustSummary> robust;
  std::optional<std::vector<bool>> inliers;

  CalibrationResult() = default;
  CalibrationResult(const Check& failure)  // NOLINT: a failure converts
      : Solution<SolverSummary>(failure) {}
  template <typename Summary>
  CalibrationResult(Solution<Summary> solution) {  // NOLINT: a solution converts
    status = solution.status;
    message = std::move(solution.message);
    X = solution.X;
    Z = solution.Z;
    summary = std::move(solution.summary);
    warnings = std::move(solution.warnings);
    uncertainty = std::move(solution.uncertainty);
  }
};

}  // namespace axzb

#endif  // AXZB_CALIBRATION_RESULT_H_
