// The robust path's core (robust.h) for callers that validated already
// (Calibrate), and the one check of its own it adds to the problem's.
#ifndef AXZB_CALIBRATION_INTERNAL_ROBUST_CORE_H_
#define AXZB_CALIBRATION_INTERNAL_ROBUST_CORE_H_

#include "axzb/calibration/robust.h"

namespace axzb::internal {

// At least max(kRobustMinPairs, the method's minimum) pairs, each valid.
Check CheckRobustInput(Method method, const Problem& problem);

// Trusts the options and a problem that passed CheckRobustInput,
// CheckNoise and CheckObservable.
CalibrationResult RobustCore(Method method, const Problem& problem, const SolverOptions& solver,
                             const RobustOptions& options);

}  // namespace axzb::internal

#endif  // AXZB_CALIBRATION_INTERNAL_ROBUST_CORE_H_
