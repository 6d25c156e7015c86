// Reading and writing the JSON formats of CONTRACT.md.
//
// Input: {"pairs": [{"A": 4x4, "B": 4x4}, ...], "noise": {...}} where each
// 4x4 is a row-major nested array; "noise" is optional and gives standard
// deviations per axis, rotation in degrees, translation in the data's unit.
// Unknown top-level keys ("truth", "units", ...) are ignored. Every error
// names where it is, JSON-style and 0-based ("pairs[2].B[1][3]").
#ifndef AXZB_APP_JSON_IO_H_
#define AXZB_APP_JSON_IO_H_

#include <string>
#include <vector>

#include "axzb/calibration/calibrate.h"
#include "axzb/images/pipeline.h"
#include "axzb/images/synthetic.h"
#include "axzb/core/problem.h"
#include "axzb/core/status.h"
#include "axzb/simulation/simulator.h"

namespace axzb {

// Parses and validates the input format: shapes, finiteness, bottom rows,
// rotation blocks (validate.h), the noise model. Does not check the number
// of pairs (that depends on the method).
StatusOr<Problem> ParseProblemJson(const std::string& text);

// The "noise" object alone ({"A": {"rotation_deg", "translation"}, "B":
// {...}}, a side left out is exact), with the messages of ParseProblemJson.
StatusOr<NoiseModel> ParseNoiseJson(const std::string& text);

// Reads a whole file, or standard input for "-".
StatusOr<std::string> ReadTextFile(const std::string& path);
// Writes `text` to a file, or standard output for "-".
Check WriteTextFile(const std::string& path, const std::string& text);

// The output format: {"method", "X", "Z", "status", "residuals", "info",
// "warnings", "solve_seconds", "uncertainty" when the method gives one, and
// "certificate" when one was asked for (CONTRACT.md's keys, then "gap",
// "source", "fast_path_certified", "relaxation_solved",
// "candidate_objective", the weights and "noise_estimated")}.
// Must only be called for an ok() result.
std::string ReportToJson(const CalibrationReport& report, Method method);

// The output of calibrate-images (CONTRACT.md): setup, X, Z, camera,
// reprojection_rms_px, stations (image, detected, used, reprojection_rms_px,
// and reason, num_points, the homography check, the PnP RMS, the held-out
// RMS), and beyond the contract: uncertainty (as calibrate's, plus the
// camera's covariance when refined), the pose-level start, the
// cross-validation, warnings and timings. NaN (not computed) is null.
std::string ImageCalibrationToJson(const ImageCalibrationResult& result);

// A data set as the JSON manifest of CONTRACT.md (setup, target, camera if
// any, stations with image paths as given and robot = base_from_flange);
// with `truth`, its true X, Z and camera under the key "truth", which
// readers ignore.
std::string ImageDatasetToManifestJson(const ImageDataset& dataset,
                                       const SyntheticImages* truth = nullptr);

// The simulate output: the input format plus "truth": {"X", "Z"}, "units"
// and "simulation" (robot, case, seed, noise distribution, joint angles).
// `unit_scale` multiplies every translation (1 for mm, 0.001 for m) and
// `unit_name` is written under "units". A non-empty `outliers` (one flag
// per pair: replaced by a gross outlier, robust.h) is written as
// "truth": {"outliers": [...]}.
std::string SimulationToJson(const Simulation& simulation,
                             const SimulationOptions& options,
                             double unit_scale = 1.0,
                             const std::string& unit_name = "mm",
                             const std::vector<bool>& outliers = {});

}  // namespace axzb

#endif  // AXZB_APP_JSON_IO_H_
