// The calibration file that `axzb check` and `axzb update` read (what
// `calibrate` or `update` wrote), and the output of `update`, which is one
// again (docs/formats.md). No OpenCV.
//
// Read: {"X": 4x4, "Z": 4x4, "uncertainty": {"covariance": 12x12}, the
// noise model as a top-level "noise" (an input file, update's output) or
// under "diagnostics": {"noise": {"A", "B"}} (calibrate's output), "units"};
// the covariance and the noise may be absent. Other keys are ignored.
// Errors name the file and the key ("cal.json: uncertainty.covariance[3]:
// must have 12 numbers").
#ifndef AXZB_APP_CALIBRATION_FILE_H_
#define AXZB_APP_CALIBRATION_FILE_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/planning/incremental.h"

namespace axzb {

struct CalibrationFile {
  Rigid3 X;  // snapped onto SO(3)
  Rigid3 Z;
  std::optional<NoiseModel> noise;
  std::optional<Eigen::Matrix<double, 12, 12>> covariance;
  std::string units;  // its "units", if any
};

// The calibration file in `text`; `name` (the file) starts every message.
StatusOr<CalibrationFile> ParseCalibrationJson(const std::string& text, const std::string& name);

// What `update` works on: the calibration's state, which needs the file's
// noise model and covariance (IncrementalCalibration::FromCovariance), and
// the new pairs of DATA (calibrate's input, pose_json.h). Messages name the
// file they are about.
struct UpdateInput {
  IncrementalCalibration state;
  std::vector<PosePair> pairs;
};
StatusOr<UpdateInput> ParseUpdateInput(const std::string& calibration_text,
                                       const std::string& calibration_name,
                                       const std::string& data_text, const std::string& data_name);

// The output of `update`: {"method": "incremental", "X", "Z", "noise",
// "uncertainty": {"X", "Z", "covariance"} (when the information is
// invertible), "stations_added", "gauss_newton_steps"}.
std::string IncrementalToJson(const IncrementalCalibration& state, int stations_added);

}  // namespace axzb

#endif  // AXZB_APP_CALIBRATION_FILE_H_
