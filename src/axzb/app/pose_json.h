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
// (Labelled unknowns, `"x"` / `"z"` per pair with X and Z keyed by label,
// and a reader of tag_T_cam_C_{A,B}.csv folders belong beside these: the
// first extends this reader and writer, the second is a file of its own.)
#ifndef AXZB_APP_POSE_JSON_H_
#define AXZB_APP_POSE_JSON_H_

#include <string>
#include <vector>

#include "axzb/calibration/calibrate.h"
#include "axzb/core/problem.h"
#include "axzb/core/status.h"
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

}  // namespace axzb

#endif  // AXZB_APP_POSE_JSON_H_
