// The output of `axzb calibrate-images` (docs/formats.md), written here:
// the JSON of an ImageCalibrationResult (images/pipeline.h).
#ifndef AXZB_APP_IMAGE_CALIBRATION_JSON_H_
#define AXZB_APP_IMAGE_CALIBRATION_JSON_H_

#include <string>

#include "axzb/images/pipeline.h"

namespace axzb {

// {"setup", "X", "Z" (4x4; their frames per setup, images/setup.h),
// "camera": {"K", "dist", "image_size"} (the model the result was computed
// with), "camera_calibrated", "camera_refined", "reprojection_rms_px",
// "pixel_sigma", "used_stations", "used_points", "stations": one per
// manifest station, in order: {"image", "detected", "used", "num_points",
// "reprojection_rms_px", "reason" (when not used), "homography_rms_px",
// "homography_max_px", "pnp_rms_px", "holdout_rms_px" (with a
// cross-validation)}, "uncertainty" (as calibrate's, plus
// "camera_covariance" when the camera was refined), "start" (the pose-level
// start whose refinement is the result: "method", "X", "Z",
// "rms_rotation_deg", "rms_translation"), "starts" (every pose-level start:
// {"method", "ok", "message" (failed) or "rms_rotation_deg",
// "rms_translation", "image_cost", "image_rms_px", "refined",
// "refined_cost" and "refine_message" (refined), "chosen"}), "intrinsics"
// (what was refined of the camera: {"refinement", "chosen_by" (option,
// cross-validation, fallback) and with kAuto "reason", "folds",
// "candidates": {"refinement", "ok", "holdout_rms_px", "num_points",
// "message"}}), "pnp_median_rms_px" (the PnP floor), "refinement"
// ({"iterations", "rounds", "scene_length", "worst_sigma": the largest
// standard deviations of X's rotation (deg) and translation, Z's rotation
// (deg) and translation}), "holdout" (the cross-validation), "warnings",
// "timings"}. NaN (not computed) is written as null.
std::string ImageCalibrationToJson(const ImageCalibrationResult& result);

}  // namespace axzb

#endif  // AXZB_APP_IMAGE_CALIBRATION_JSON_H_
