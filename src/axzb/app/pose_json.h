// The pose JSON: the input of `axzb calibrate` (pairs of 4x4 poses and an
// optional noise model), its output (the calibration report), and the
// output of `axzb simulate` (an input plus the truth). docs/formats.md
// describes the format in full. No OpenCV.
//
// Input: {"pairs": [{"A": 4x4, "B": 4x4}, ...], "noise": {...}}, each 4x4 a
// row-major nested array meaning the A_i and B_i of A_i X = Z B_i
// (core/problem.h); translations in any one length unit, which the output
// keeps. "noise" is optional: the standard deviation per axis of the
// measurement noise of A and of B, {"A": {"rotation_deg": s, "translation":
// s}, "B": {...}}, a rotation R Exp(w) with each component of w of that
// deviation in degrees, a translation t + v in the data's unit; a side left
// out is exact. Unknown top-level keys ("truth", "units", ...) are ignored.
// Every error names where it is, JSON-style and 0-based ("pairs[2].B[1][3]").
//
// Labelled unknowns (several cameras and targets, core/labelled_problem.h):
// a pair may carry "x" and "z", the labels of its X and its Z (non-empty
// strings; a pair without them uses "X" and "Z"), and "noise" may hold
// "per_label": {"cam_1": {"A": level, "B": level}, ...} (a side left out
// keeps the default's). When any pair carries a label the input is
// labelled, and so is the output: X and Z keyed by label. The reader of
// tag_T_cam_C_{A,B}.csv folders is app/pose_csv_folder.h.
#ifndef AXZB_APP_POSE_JSON_H_
#define AXZB_APP_POSE_JSON_H_

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "axzb/calibration/calibrate.h"
#include "axzb/calibration/labelled.h"
#include "axzb/core/labelled_problem.h"
#include "axzb/core/problem.h"
#include "axzb/core/status.h"
#include "axzb/simulation/cell.h"
#include "axzb/simulation/simulator.h"

namespace axzb {

// Parses and validates the input: shapes, finiteness, bottom rows, rotation
// blocks (core/validate.h), the noise model. Does not check the number of
// pairs (that depends on the method). Messages do not name the file (the
// caller puts it in front).
StatusOr<Problem> ParseProblemJson(const std::string& text);

// The "noise" object alone ({"A": {"rotation_deg", "translation"}, "B":
// {...}}, a side left out is exact), with the messages of ParseProblemJson.
StatusOr<NoiseModel> ParseNoiseJson(const std::string& text);

// The output: {"method", "X", "Z" (4x4, proper rigid transforms),
// "status", "residuals": {"rms_rotation_deg", "rms_translation", "pairs"},
// "info" (the solver's summary fields), "warnings", "diagnostics",
// "solve_seconds", "inliers" (robust), "uncertainty" when the method gives
// one: {"X": {"rotation_deg", "translation"}, "Z": {...}, "covariance":
// 12x12 over (w_X, v_X, w_Z, v_Z), rotations in radians}, and "certificate"
// when one was asked for: {"certified", "objective", "lower_bound", "X",
// "Z", "seconds", then "gap", "source", "fast_path_certified",
// "relaxation_solved", "candidate_objective", the weights and
// "noise_estimated"}. Must only be called for an ok() result.
std::string ReportToJson(const CalibrationReport& report, Method method);

// The input of calibrate: one X and one Z (no pair carries a label), or
// labelled unknowns.
using PoseInput = std::variant<Problem, LabelledProblem>;

// Parses either. Without labels: exactly ParseProblemJson (and
// "noise.per_label" is an error: per-label noise needs labelled pairs).
// With labels, beyond ParseProblemJson's checks: "pairs[3].x: must be a
// non-empty string (the label of the pair's X)", a label used as an X and as
// a Z naming both pairs, "noise.per_label.cam_9: not the label of any pair",
// "noise.per_label.cam_1: unknown key 'a' (known: A, B)". Labels are indexed
// in order of first use. Observability is judged by CalibrateLabelled.
StatusOr<PoseInput> ParsePoseInputJson(const std::string& text);

// A labelled problem from poses and one label pair per pose (the JSON
// reader's step, and the bindings'): x[m], z[m] the labels of pair m, indexed
// in order of first use; x or z empty: every pair "X" / "Z". Errors as
// ParsePoseInputJson's ("pairs[m].x"); "x has 3 labels for 4 pairs".
StatusOr<LabelledProblem> LabelPairs(const std::vector<PosePair>& pairs,
                                     const std::vector<std::string>& x,
                                     const std::vector<std::string>& z);

// The "noise" object with "per_label" (the default levels and the
// per-label ones), messages as ParsePoseInputJson's; a label is not
// checked against pairs here.
struct LabelledNoise {
  std::optional<NoiseModel> noise;
  std::map<std::string, LabelNoise> per_label;
};
StatusOr<LabelledNoise> ParseLabelledNoiseJson(const std::string& text);

// The output for labelled input (`problem` is what was calibrated, for the
// labels): "method", "status", "X": {label: 4x4}, "Z": {label: 4x4},
// "uncertainty": {"X": {label: {"rotation_deg", "translation"}}, "Z":
// {...}, "covariance": the joint matrix, "covariance_blocks": [["X",
// label], ..., ["Z", label], ...] its order, 6 parameters (w, v) per block,
// rotations in radians}, "graph": {"edges": [{"x", "z", "measurements"}],
// "components": [{"X": [labels], "Z": [labels]}]}, "residuals":
// {"rms_rotation_deg", "rms_translation", "pairs": [{"rotation_deg",
// "translation"}] per measurement, input order}, "pooling": {"rigid_cell",
// "rotation_deg", "translation" (the spreads, calibration/labelled.h), and
// without rigid_cell "rounds" and "pairs": [{"x", "z", "X": 4x4, "Z": 4x4,
// "uncertainty": {"X": {"rotation_deg", "translation"}, "Z": {...}}}] each
// camera-target pair's own unknowns, graph.edges order}, "warnings",
// "solve_seconds", "inliers" (robust). Must only be called for an ok()
// report.
std::string LabelledReportToJson(const LabelledCalibrationReport& report,
                                 const LabelledProblem& problem);

// The simulate output: the input format plus "truth": {"X", "Z"}, "units"
// and "simulation" (robot, case, seed, noise distribution, joint angles).
// `unit_scale` multiplies every translation (1 for mm, 0.001 for m) and
// `unit_name` is written under "units". A non-empty `outliers` (one flag
// per pair: replaced by a gross outlier, simulation/outliers.h) is written as
// "truth": {"outliers": [...]}.
std::string SimulationToJson(const Simulation& simulation,
                             const SimulationOptions& options,
                             double unit_scale = 1.0,
                             const std::string& unit_name = "mm",
                             const std::vector<bool>& outliers = {});

// The simulate output of a cell (simulation/cell.h): labelled pairs (each
// with its "station", which calibrate ignores), "noise" (with per_label
// when the cameras differ), "truth": {"X": {label: 4x4}, "Z": {...}},
// "units", "simulation" (setup, counts, seed, the linked camera-target
// pairs and which are weak). `unit_scale` multiplies every translation of
// the simulation's metres (1000 for mm, 1 for m).
std::string CellSimulationToJson(const CellSimulation& simulation, const CellOptions& options,
                                 double unit_scale, const std::string& unit_name);

}  // namespace axzb

#endif  // AXZB_APP_POSE_JSON_H_
