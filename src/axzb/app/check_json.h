// The JSON of `axzb check` (docs/formats.md): its two input documents,
// read into what CheckDrift (planning/drift.h) takes, and its output, the
// DriftReport. No OpenCV.
//
// Input: CALIBRATION, the calibration file (calibration_file.h), and DATA,
// new pairs in calibrate's input format (pose_json.h). The noise model is
// DATA's when it has one, else CALIBRATION's (an error when neither has
// one); the length unit of the verdict is CALIBRATION's "units", else
// DATA's. A calibration without a covariance is taken as exact, with a
// warning.
#ifndef AXZB_APP_CHECK_JSON_H_
#define AXZB_APP_CHECK_JSON_H_

#include <string>
#include <vector>

#include "axzb/core/problem.h"
#include "axzb/core/status.h"
#include "axzb/planning/drift.h"

namespace axzb {

struct CheckInput {
  CalibrationEstimate calibration;
  std::vector<PosePair> pairs;  // DATA's
  DriftOptions options;         // the caller's, with the length unit filled in
  std::vector<std::string> warnings;
};

// The two documents, each named by its `*_name` in messages; `options` are
// the caller's (alpha, ...).
StatusOr<CheckInput> ParseCheckInput(const std::string& calibration_text,
                                     const std::string& calibration_name,
                                     const std::string& data_text, const std::string& data_name,
                                     const DriftOptions& options = {});

// {"consistent", "verdict", "change_estimated", "X": {"changed",
// "rotation_deg", "translation", "change": [w, v], "statistic",
// "threshold", "p_value"}, "Z": {...} (when the change is estimated),
// "joint": {"statistic", "dof", "p_value"}, "stations": [{"index",
// "consistent", "mahalanobis_squared", "p_value", "rotation_deg",
// "translation"}]}.
std::string DriftReportToJson(const DriftReport& report);

}  // namespace axzb

#endif  // AXZB_APP_CHECK_JSON_H_
