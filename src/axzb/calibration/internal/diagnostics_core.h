// The diagnostics' core (diagnostics.h) for callers that validated already.
#ifndef AXZB_CALIBRATION_INTERNAL_DIAGNOSTICS_CORE_H_
#define AXZB_CALIBRATION_INTERNAL_DIAGNOSTICS_CORE_H_

#include "axzb/calibration/diagnostics.h"

namespace axzb::internal {

// Trusts valid options, pairs, noise model, X and Z, and a `use` of the
// right size (or empty) flagging at least 3 pairs.
Diagnostics DiagnosticsCore(const Problem& problem, const Rigid3& X, const Rigid3& Z,
                            const DiagnosticsOptions& options);

}  // namespace axzb::internal

#endif  // AXZB_CALIBRATION_INTERNAL_DIAGNOSTICS_CORE_H_
