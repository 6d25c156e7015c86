// The full calibration path that the CLI and the bindings call:
// validate -> adapt conventions -> solve -> check -> diagnose -> report.
//
//  1. Options and data are validated, once (validate.h): every pair finite,
//     its rotation blocks rotations within kRotationTolerance, at least the
//     method's minimum number of pairs, the noise model (if any) sane, the
//     motion observable (after step 2). What follows trusts them.
//  2. Inputs in another convention are inverted (invert_A, invert_B; see
//     problem.h for which conventions need which).
//  3. Rotation blocks that pass validation but are not orthonormal to 1e-12
//     (rounded input) are snapped to the nearest rotation (ProjectToSO3), so
//     every solver sees proper rotations.
//  4. The method runs (method.h), `repeat` times when timing is asked for.
//  5. The result is checked: X and Z finite, rotations orthonormal with
//     det +1 to 1e-9. A solver that returns anything else is reported as an
//     error, never passed on as a solution.
//  6. The residual of every pair is attached (metrics.h).
//  7. Diagnostics (diagnostics.h) are computed for every result, on the
//     pairs it was computed from (the inliers of a robust solve), and their
//     warnings appended to result.warnings.
//  8. The data must determine X and Z: the information matrix of the used
//     pairs at the maximum-likelihood estimate (the result itself for ml,
//     else ml run on the same pairs), under the given or estimated noise
//     model, judged by AssessObservability (model/observability.h,
//     diagnostics.limits: a singular direction, or a standard deviation
//     beyond 30 deg or half the scene's size). An undetermined direction is
//     an error (kDegenerate) that names it and the motion's reason; never a
//     result with a good-looking residual. When ml itself finds the data
//     undetermined (ml.h), every method's result is that error.
//  9. A method other than ml whose X and Z lie beyond the chi-square(12)
//     quantile kDisagreementProbability of the maximum-likelihood estimate
//     in its information metric gets a warning that names ml instead.
// 10. With `certify`, the certificate of global optimality of the chordal
//     cost (certify/certificate.h), started from the method's X and Z, on
//     the same pairs as the diagnostics, with the problem's noise model or
//     the noise estimated at the method's solution. A certificate that
//     cannot be computed fails the calibration with its message.
// With `robust`, step 4 is SolveRobust (robust.h): RANSAC over minimal sets,
// then the method on the inliers; result.inliers flags them. It needs at
// least kRobustMinPairs pairs.
#ifndef AXZB_CALIBRATION_CALIBRATE_H_
#define AXZB_CALIBRATION_CALIBRATE_H_

#include <optional>
#include <string>

#include "axzb/calibration/diagnostics.h"
#include "axzb/calibration/result.h"
#include "axzb/calibration/robust.h"
#include "axzb/calibration/solve.h"
#include "axzb/certify/certificate.h"
#include "axzb/core/option_names.h"
#include "axzb/core/problem.h"

namespace axzb {

// Step 9's threshold: P(chi-square(12) <= d^2) for an answer that agrees
// with the maximum-likelihood estimate.
constexpr double kDisagreementProbability = 0.9999;

struct CalibrateOptions {
  Method method = Method::kMl;
  SolverOptions solver;
  // The given A_i are camera_from_world (OpenCV's world2cam, PnP output)
  // rather than world_from_camera: invert them first.
  bool invert_A = false;
  // The given B_i are flange_from_base rather than base_from_flange.
  bool invert_B = false;
  // Run the solver this many times on the same data and report the median
  // wall time of one solve in `solve_seconds` (validation and reporting are
  // not timed).
  int repeat = 1;
  // Tolerate outlier pairs (robust.h); the options of that layer.
  bool robust = false;
  RobustOptions robust_options;
  // Thresholds of the warnings (diagnostics.h). Its `use` and `inverted_*`
  // are set by Calibrate().
  DiagnosticsOptions diagnostics;
  // Certify the global optimality of the chordal cost (step 8).
  bool certify = false;
  CertifyOptions certify_options;
  // Labelled problems (labelled.h): the strict model, one X per X label and
  // one Z per Z label binding every measurement exactly; false: partial
  // pooling, each camera-target pair's own X and Z deviating from the
  // shared ones by a spread the data estimate.
  bool rigid_cell = false;
  // Who called: messages name options in the caller's words (option_names.h).
  Caller caller = Caller::kCpp;

  bool IsValid(std::string* error) const;
};

struct CalibrationReport {
  CalibrationResult result;
  double solve_seconds = 0.0;  // median over `repeat` solves
  Diagnostics diagnostics;     // when result.ok()
  // With options.certify, when result.ok().
  std::optional<Certificate> certificate;
};

CalibrationReport Calibrate(const Problem& problem,
                            const CalibrateOptions& options = {});

}  // namespace axzb

#endif  // AXZB_CALIBRATION_CALIBRATE_H_
