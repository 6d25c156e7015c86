// The dispatcher's core: `method` on a problem and options already
// validated (Solve, Calibrate and the robust path validate once).
#ifndef AXZB_CALIBRATION_INTERNAL_DISPATCH_H_
#define AXZB_CALIBRATION_INTERNAL_DISPATCH_H_

#include "axzb/calibration/solve.h"

namespace axzb::internal {

CalibrationResult SolveCore(Method method, const Problem& problem, const SolverOptions& options);

// The observability tolerance `method` checks with.
double ObservabilityTolerance(Method method, const SolverOptions& options);

}  // namespace axzb::internal

#endif  // AXZB_CALIBRATION_INTERNAL_DISPATCH_H_
