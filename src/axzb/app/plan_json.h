// The JSON formats of `axzb plan` and `axzb check` (CONTRACT.md), and the
// steps around the planner that the command line needs (candidates from a
// robot, the view constraint).
//
// Plan input:
//   {"X": 4x4, "Z": 4x4,                 the current estimate or a guess
//    "noise": {...},                     as calibrate's, required
//    "pairs": [...],                     as calibrate's, optional
//    "candidates": [4x4, ...],           base_from_flange; or, instead:
//    "robot": "puma560" | "ur5"          joint-space samples of a built-in
//           | {"name": "...", "dh": [{"alpha_deg", "a", "d",
//              "theta_offset_deg", "min_deg", "max_deg"}, ...]},
//    "samples": 10000, "seed": 1,        how many, and their seed
//    "setup", "camera", "target",        as in the calibrate-images manifest:
//                                        keep only candidates whose view is
//                                        usable (candidates.h)
//    "view": {"max_angle_deg", "min_distance", "max_distance",
//             "margin_px", "min_image_fraction"},   optional limits
//    "count": K}                         optional (the CLI's --count wins)
// Other keys are ignored. Errors name the key ("candidates[3][1][2]").
//
// Check: CALIBRATION is calibrate's output ({"X", "Z", "uncertainty":
// {"covariance"}, "diagnostics": {"noise": {"A", "B"}}}); DATA calibrate's
// input. The noise model is DATA's when it has one, else the calibration's.
#ifndef AXZB_APP_PLAN_IO_H_
#define AXZB_APP_PLAN_IO_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"
#include "axzb/core/status.h"
#include "axzb/planning/candidates.h"
#include "axzb/planning/drift.h"
#include "axzb/planning/incremental.h"
#include "axzb/planning/plan.h"
#include "axzb/simulation/kinematics.h"

namespace axzb {

struct PlanRequest {
  Rigid3 X;
  Rigid3 Z;
  NoiseModel noise;
  std::vector<PosePair> pairs;
  std::vector<Rigid3> candidates;   // given, or empty with `robot`
  std::optional<Robot> robot;
  int samples = 10000;
  uint64_t seed = 1;
  std::optional<ViewConstraint> view;
  std::optional<int> count;
};

// Parses and validates the plan input (header); `name` (the file) starts
// every message.
StatusOr<PlanRequest> ParsePlanJson(const std::string& text, const std::string& name);

// "puma560", "ur5".
std::optional<Robot> BuiltInRobot(const std::string& name);

struct PlanOutcome {
  Plan plan;
  // Every candidate before the view constraint (given or generated), the
  // joints of generated ones, and how many had a usable view.
  std::vector<Rigid3> candidates;
  std::vector<Eigen::VectorXd> joints;
  int usable = 0;
};
// Generates the candidates (robot), applies the view constraint, plans;
// station indices are into PlanOutcome::candidates.
StatusOr<PlanOutcome> RunPlan(const PlanRequest& request, const PlanOptions& options);

// {"criterion", "stations": [{"index", "robot", "joints_deg"?, "expected":
// {"X": {"rotation_deg", "translation"}, "Z": {...}} or null while X and Z
// are not determined}], "candidates": {"total", "usable"},
// "normalized_trace", "greedy_normalized_trace", "exchanges", "guard_rounds",
// "random_median": the median expected errors of random sets of the same
// size, as "expected", when the guard ran}.
std::string PlanToJson(const PlanOutcome& outcome, const PlanOptions& options);

// The calibration file of `check` (header). The noise is absent when the
// file has none.
struct CalibrationFile {
  Rigid3 X;
  Rigid3 Z;
  std::optional<NoiseModel> noise;
  std::optional<Eigen::Matrix<double, 12, 12>> covariance;
  std::string units;  // its "units", if any
};
StatusOr<CalibrationFile> ParseCalibrationJson(const std::string& text, const std::string& name);

// The top-level "units" string of a JSON document (simulate writes one);
// empty when there is none or the text is not JSON.
std::string UnitsOfJson(const std::string& text);

// The state of `update` from a calibration file: its X, Z, noise model and
// the information F = C^-1 of its covariance (which it must have, and which
// must be invertible). kInvalidInput otherwise, naming the file.
StatusOr<IncrementalCalibration> CalibrationStateFromFile(const CalibrationFile& file,
                                                          const std::string& name);

// The output of `update`: {"method": "incremental", "X", "Z", "noise",
// "uncertainty": {"X", "Z", "covariance"}, "stations_added",
// "gauss_newton_steps"}; `check` and `update` read it back.
std::string IncrementalToJson(const IncrementalCalibration& state, int stations_added);

// {"consistent", "verdict", "X": {"changed", "rotation_deg", "translation",
// "change": [w, v], "statistic", "threshold", "p_value"}, "Z": {...},
// "joint": {"statistic", "dof", "p_value"}, "stations": [{"index",
// "consistent", "mahalanobis_squared", "p_value", "rotation_deg",
// "translation"}]}.
std::string DriftReportToJson(const DriftReport& report);

// `check` from its two documents: CALIBRATION (calibrate's or update's
// output) and DATA (calibrate's input), each named by `*_name` in messages.
// The noise model is DATA's, else CALIBRATION's (an error when neither has
// one); the length unit of the verdict CALIBRATION's "units", else DATA's.
// A calibration without a covariance is taken as exact, with a warning.
// `update` from its two documents (as RunCheck): the calibration's state
// (CalibrationStateFromFile) with DATA's pairs added.
struct UpdateOutcome {
  IncrementalCalibration state;
  int stations_added = 0;
};
StatusOr<UpdateOutcome> RunUpdate(const std::string& calibration_text,
                                  const std::string& calibration_name,
                                  const std::string& data_text, const std::string& data_name);
struct CheckOutcome {
  DriftReport report;
  std::vector<std::string> warnings;
};
StatusOr<CheckOutcome> RunCheck(const std::string& calibration_text, const std::string& calibration_name,
                                const std::string& data_text, const std::string& data_name,
                                DriftOptions options);

}  // namespace axzb

#endif  // AXZB_APP_PLAN_IO_H_
