// Images in, calibration out: the image pipeline behind `axzb
// calibrate-images` (docs/formats.md) and the Python `calibrate_images`.
//
// Given a data set (dataset.h: the setup, the target, optionally the
// camera, and per station an image and the robot pose B_i =
// base_from_flange) and its images, it validates them once (here: what
// it calls trusts them) and wires the separate pieces:
//  1. Detection of the target in every image, on all cores (detect.h).
//     An image where the target is not found is reported (with the
//     reason) and skipped.
//  2. The homography check on undistorted pixels: with the given camera, or
//     with a first cv::calibrateCamera on every detection; a detection that
//     fails it is reported and skipped.
//  3. The camera: the given one, or calibrated from the detections of the
//     stations of the fit (intrinsics.h, cv::calibrateCamera).
//  4. Per detection, camera_from_target by PnP (pnp.h), hence A_i
//     (setup.h: A_i = target_from_camera eye-in-hand, camera_from_target
//     eye-to-hand).
//  5. Pose-level starts: each method of `start_methods` on the pairs
//     (A_i, B_i) (calibration/calibrate.h; no noise model: estimated), and
//     `ml` robust (RANSAC) from kRobustMinPairs + 2 stations on. Each start
//     is ranked by its robust image cost (the detections reprojected
//     through the robot poses, Cauchy loss); the `refined_starts` best
//     distinct ones are refined (step 6) and the refinement of lowest image
//     cost is kept. A start that is wrong where the pose level is weak
//     (repeated orientations, little rotation) costs more on the images
//     than a right one; so does a refinement stuck in a wrong minimum.
//  6. The refinement on the images (refine.h): every detected point's
//     reprojection through the chain robot pose -> X, Z -> camera model,
//     the camera refined or held per `calibrated_camera` / `given_camera`
//     (below), a robust loss, outlier stations left out with a reason; it
//     must converge, and the information matrix of X, Z and the free
//     intrinsics must determine X and Z (refine.h, Observability), else the
//     result is an error naming the undetermined part of X or Z and why
//     (the flange rotations of the stations).
//  7. Optionally, K-fold cross-validation of steps 3-6 (refine.h
//     CrossValidate): each fold calibrated without its stations (the
//     camera too, when it is calibrated from the images, and the choice of
//     what to refine) predicts where the target appears in them from their
//     robot poses alone.
// X and Z keep the meaning of A_i X = Z B_i (setup.h, docs/formats.md).
//
// What to refine of the camera (CameraRefinement): its intrinsics and
// distortion with X and Z, the intrinsics (fx, fy, cx, cy) only, or
// nothing. Which predicts best depends on how accurate the robot is
// relative to the images (refining absorbs robot errors into the lens
// model; holding trusts calibrateCamera, which uses no robot poses), so
// kAuto lets the data choose: on the stations of the fit, `selection_folds`-
// fold cross-validation (the folds dealt as CrossValidate deals them, seed
// holdout_seed) of the three, each fold's camera calibrated from its own
// training stations and the three refinements started from the hold fit on
// all of them; the lowest held-out RMS wins, but one that refines less wins
// when within `selection_margin` (2 %) of it: the difference is then within
// the noise of a cross-validation on a few stations, and fewer free
// parameters extrapolate more safely. With fewer than 4 stations to fold, or when no fold
// fits all three, the choice falls back to refining the intrinsics and
// distortion, and says so.
#ifndef AXZB_IMAGES_PIPELINE_H_
#define AXZB_IMAGES_PIPELINE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "axzb/core/option_names.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/images/camera.h"
#include "axzb/images/dataset.h"
#include "axzb/images/detect.h"
#include "axzb/images/intrinsics.h"
#include "axzb/images/observation.h"
#include "axzb/images/refine.h"
#include "axzb/model/observability.h"
#include "axzb/model/uncertainty.h"
#include "axzb/solvers/method.h"

namespace axzb {

// What the refinement on the images does with the camera (header).
enum class CameraRefinement {
  kAuto,              // chosen by cross-validation among the three below
  kRefine,            // intrinsics and distortion refined with X and Z
  kRefineIntrinsics,  // fx, fy, cx, cy refined with X and Z, the distortion held
  kHold,              // held: as given, or as cv::calibrateCamera found it
};

// "auto", "refine", "refine-intrinsics", "hold".
const char* CameraRefinementToString(CameraRefinement refinement);
std::optional<CameraRefinement> StringToCameraRefinement(const std::string& name);
std::string CameraRefinementNames();  // "auto, refine, refine-intrinsics, hold"

struct ImagePipelineOptions {
  // The detectors (their `camera` and `threads` are set by the pipeline).
  DetectionOptions detection;
  // The homography check's threshold on the largest residual, pixels (0
  // disables the check); absent: the data set's own threshold on the mean
  // residual (industrial_calibration's homography_threshold) if it has one,
  // else detection's threshold and statistic.
  std::optional<double> homography_threshold_px;
  // Calibrating the camera from the images (no camera in the data set).
  IntrinsicsOptions intrinsics;
  // cv::calibrateCamera's cost grows fast with the number of views; when
  // its camera is only the start of the refinement on every image, at most
  // this many views, evenly spread over the stations, enter it (0: all).
  int calibration_max_views = 30;
  // What the refinement does with a camera calibrated from the images
  // (default: the data choose) and with a given one (default: held, as
  // given). Coefficients the intrinsics options hold (k3, tangential) stay
  // held.
  CameraRefinement calibrated_camera = CameraRefinement::kAuto;
  CameraRefinement given_camera = CameraRefinement::kHold;
  // kAuto's cross-validation folds (>= 2), and the margin within which a
  // candidate that refines less wins over the lowest held-out RMS (a
  // fraction of it).
  int selection_folds = 5;
  double selection_margin = 0.02;
  // The refinement's loss, outlier rule, iterations and observability
  // limits (its intrinsics flags are set from the choice above).
  RefineOptions refine;
  // The pose-level starts (step 5): these methods, plus robust ml when
  // `robust_start` and there are kRobustMinPairs + 2 stations; the best
  // `refined_starts` (>= 1) distinct ones by image cost are refined.
  std::vector<Method> start_methods = {Method::kMl, Method::kKronecker, Method::kShah};
  bool robust_start = true;
  int refined_starts = 2;
  // K-fold cross-validation (K >= 2; 0: none) and its seed (also the seed
  // of kAuto's folds).
  int holdout_folds = 0;
  uint64_t holdout_seed = 1;
  // Worker threads for detection; 0: all cores.
  int threads = 0;
  // Who called: messages that advise an option name it as this caller
  // writes it (core/option_names.h).
  Caller caller = Caller::kCpp;

  bool IsValid(std::string* error) const;
};

// One station of the data set, in input order.
struct ImageStationReport {
  std::string image;  // as in the data set
  bool detected = false;
  bool used = false;
  // Why the station is not used (not detected, failed the homography check,
  // PnP failed, left out as an outlier); empty when used.
  std::string reason;
  int num_points = 0;
  // The detection's homography check (valid from 4 points).
  HomographyResiduals homography;
  // camera_from_target by PnP and its RMS, px (detected stations).
  Rigid3 camera_from_target;
  double pnp_rms_px = 0.0;
  // Under the final X, Z and camera, px: the reprojection RMS
  // (calibrateCamera's convention, refine.h); NaN without points.
  double reprojection_rms_px = 0.0;
  // Held out in the cross-validation: the RMS of its prediction from the
  // robot pose alone; NaN when not computed.
  double holdout_rms_px = 0.0;
};

// One pose-level start (step 5).
struct PoseStart {
  std::string method;  // "ml", "kronecker", "shah", "ml (robust)"
  bool ok = false;
  std::string message;  // why it failed
  Rigid3 X, Z;
  // RMS residuals of A_i X = Z B_i (degrees, the data's unit).
  double rms_rotation_deg = 0.0;
  double rms_translation = 0.0;
  // The robust image cost (px^2, step 5) and the reprojection RMS over
  // every detected point (NaN when a point is behind the camera).
  double image_cost = 0.0;
  double image_rms_px = 0.0;
  bool refined = false;
  double refined_cost = 0.0;  // the image cost after its refinement
  std::string refine_message;  // the refinement's failure
  bool chosen = false;         // its refinement is the result
};

// kAuto's cross-validation of one candidate.
struct CameraRefinementCandidate {
  CameraRefinement refinement = CameraRefinement::kHold;
  bool ok = false;       // fitted every fold that any candidate fitted
  std::string message;   // the first fold it failed on
  double holdout_rms_px = 0.0;  // over the folds every candidate fitted; NaN if none
  int num_points = 0;
};

struct CameraRefinementChoice {
  CameraRefinement chosen = CameraRefinement::kRefine;
  bool cross_validated = false;  // false: the fallback of the header
  int folds = 0;
  // In words, with the figures: "the lowest held-out RMS of a 5-fold
  // cross-validation on 20 stations (refine-intrinsics 0.312 px; refine
  // 0.318 px, hold 0.452 px)".
  std::string reason;
  std::vector<CameraRefinementCandidate> candidates;  // refine, refine-intrinsics, hold
};

struct ImageCalibrationResult : Outcome {  // the message names the file or station
  using Outcome::Outcome;

  CameraSetup setup = CameraSetup::kEyeInHand;
  Rigid3 X;  // eye-in-hand: camera_from_flange; eye-to-hand: target_from_flange
  Rigid3 Z;  // eye-in-hand: target_from_base;  eye-to-hand: camera_from_base
  CameraModel camera;          // the model the result was computed with
  bool camera_calibrated = false;  // from these images (not given)
  bool camera_refined = false;     // refined with X and Z (intrinsics at least)
  // What the refinement did with the camera, and with kAuto why.
  CameraRefinement camera_refinement = CameraRefinement::kHold;
  std::optional<CameraRefinementChoice> camera_choice;
  double reprojection_rms_px = 0.0;  // over the used points
  double pixel_sigma = 0.0;          // per axis, estimated from the residuals
  int used_stations = 0;
  int used_points = 0;
  std::vector<ImageStationReport> stations;
  // Covariance of (w_X, v_X, w_Z, v_Z) in the convention of `ml`
  // (docs/formats.md), and of (fx, fy, cx, cy, dist...) when the camera was
  // refined (refine.h).
  std::optional<Uncertainty> uncertainty;
  Eigen::MatrixXd camera_covariance;
  // The pose-level starts (step 5) and the one whose refinement is the
  // result: its method, X, Z and RMS residuals of A_i X = Z B_i (degrees,
  // the data's unit).
  std::vector<PoseStart> starts;
  std::string start_method;
  Rigid3 start_X, start_Z;
  double start_rms_rotation_deg = 0.0;
  double start_rms_translation = 0.0;
  // What the used stations determine (refine.h), and the scene's size the
  // translation limits are relative to.
  Observability observability;
  double scene_length = 0.0;
  // The refinement's Levenberg-Marquardt iterations and rounds.
  int refine_iterations = 0;
  int refine_rounds = 0;
  // The PnP floor: the median over the used stations of PnP's RMS (each
  // image fitted alone, the best any calibration can do per image), px.
  double pnp_median_rms_px = 0.0;
  // Cross-validation (step 7), when asked for.
  std::optional<CrossValidationResult> holdout;
  // The detections, one per station (for reports); empty observations for
  // stations without one.
  std::vector<TargetObservation> observations;
  // Wall time of each step, seconds.
  double detect_seconds = 0.0;
  double calibrate_seconds = 0.0;  // steps 2-6 (with kAuto's cross-validation)
  double holdout_seconds = 0.0;
  std::vector<std::string> warnings;
};

// Steps 1-7 on `images` (one per station of `dataset`, in order).
// Errors, with a one-line message naming the station or file: invalid
// options, target or camera; fewer than 3 stations; an image count that is
// not the station count; an empty image; images of different sizes; a
// camera whose size is not the images'; an invalid robot pose; the target
// found (and kept) in fewer than 3 images. And a result that would not be a
// calibration: stations that do not determine X and Z (kDegenerate: "the
// translation of X along the optical axis is not determined (...): the
// stations have only 2 distinct flange orientations ..."), a refinement
// that did not converge (kNoConvergence).
ImageCalibrationResult CalibrateImages(const ImageDataset& dataset,
                                       const std::vector<cv::Mat>& images,
                                       const ImagePipelineOptions& options = {});

// Steps 2-7 from detections already made (one per station, in order: this
// library's DetectTargets, or the user's own detector with `found` and the
// observation filled), in images of width x height pixels. The homography
// check is applied as in CalibrateImages (recomputed here when
// `homography` is not valid). The same errors, but for the images'.
ImageCalibrationResult CalibrateDetections(const ImageDataset& dataset,
                                           const std::vector<Detection>& detections, int width,
                                           int height, const ImagePipelineOptions& options = {});

}  // namespace axzb

#endif  // AXZB_IMAGES_PIPELINE_H_
