// Images in, calibration out: the image pipeline behind `axzb
// calibrate-images` (docs/formats.md) and the Python `calibrate_images`.
//
// Given a data set (dataset.h: the setup, the target, optionally the
// camera, and per station an image and the robot pose B_i =
// base_from_flange) and its images, it wires the separate pieces:
//  1. Detection of the target in every image, on all cores (detect.h),
//     with the homography check on undistorted pixels when the camera is
//     known (given, or after step 2). An image where the target is not found
//     or fails the check is reported (with the reason) and skipped.
//  2. The camera: the given one, or calibrated from the detections
//     (intrinsics.h, cv::calibrateCamera; its options hold k3 and the
//     tangential terms on request, and k3 below 10 views).
//  3. Per detection, camera_from_target by PnP (pnp.h), hence A_i
//     (setup.h: A_i = target_from_camera eye-in-hand, camera_from_target
//     eye-to-hand).
//  4. The pose-level start: `ml` (calibration/calibrate.h) on the pairs
//     (A_i, B_i), robust (RANSAC) from kRobustMinPairs + 2 stations on, its
//     noise estimated from the residuals.
//  5. The refinement on the images themselves (refine.h): every detected
//     point's reprojection through the chain robot pose -> X, Z -> camera
//     model, the camera held (a given one, by default) or refined with X
//     and Z (a calibrated one, by default), a robust loss, stations whose
//     residuals stay far above the rest left out with a reason; the
//     covariance of X and Z (and of the camera when refined) from the final
//     Jacobian.
//  6. Optionally, K-fold cross-validation of steps 2-5 (refine.h
//     CrossValidate): each fold calibrated without its stations (the
//     camera too, when it is calibrated from the images) predicts where the
//     target appears in them from their robot poses alone.
// X and Z keep the meaning of A_i X = Z B_i (setup.h, docs/formats.md).
#ifndef AXZB_IMAGES_PIPELINE_H_
#define AXZB_IMAGES_PIPELINE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/images/camera.h"
#include "axzb/images/dataset.h"
#include "axzb/images/detect.h"
#include "axzb/images/intrinsics.h"
#include "axzb/images/observation.h"
#include "axzb/images/refine.h"
#include "axzb/model/uncertainty.h"

namespace axzb {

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
  // its camera is only the start of the refinement on every image (the
  // default), at most this many views, evenly spread over the stations,
  // enter it (0: all).
  int calibration_max_views = 30;
  // Refine a given camera on the images with X and Z (default: held, as
  // given); refine a camera calibrated from the same images jointly with X
  // and Z (default: yes). Coefficients the intrinsics options hold (k3,
  // tangential) stay held.
  bool refine_given_camera = false;
  bool refine_calibrated_camera = true;
  // The refinement's loss, outlier rule and iterations (its intrinsics
  // flags are set from the two above).
  RefineOptions refine;
  // K-fold cross-validation (K >= 2; 0: none) and its seed.
  int holdout_folds = 0;
  uint64_t holdout_seed = 1;
  // Worker threads for detection; 0: all cores.
  int threads = 0;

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

struct ImageCalibrationResult : Outcome {  // the message names the file or station
  using Outcome::Outcome;

  CameraSetup setup = CameraSetup::kEyeInHand;
  Rigid3 X;  // eye-in-hand: camera_from_flange; eye-to-hand: target_from_flange
  Rigid3 Z;  // eye-in-hand: target_from_base;  eye-to-hand: camera_from_base
  CameraModel camera;          // the model the result was computed with
  bool camera_calibrated = false;  // from these images (not given)
  bool camera_refined = false;     // refined with X and Z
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
  // The pose-level start (step 4): its X, Z and RMS residuals of
  // A_i X = Z B_i (degrees, the data's unit).
  Rigid3 start_X, start_Z;
  double start_rms_rotation_deg = 0.0;
  double start_rms_translation = 0.0;
  // Cross-validation (step 6), when asked for.
  std::optional<CrossValidationResult> holdout;
  // The detections, one per station (for reports); empty observations for
  // stations without one.
  std::vector<TargetObservation> observations;
  // Wall time of each step, seconds.
  double detect_seconds = 0.0;
  double calibrate_seconds = 0.0;  // steps 2-5
  double holdout_seconds = 0.0;
  std::vector<std::string> warnings;
};

// Steps 1-6 on `images` (one per station of `dataset`, in order).
// Errors, with a one-line message naming the station or file: invalid
// options, target or camera; fewer than 3 stations; an image count that is
// not the station count; an empty image; images of different sizes; a
// camera whose size is not the images'; an invalid robot pose; the target
// found (and kept) in fewer than 3 images.
ImageCalibrationResult CalibrateImages(const ImageDataset& dataset,
                                       const std::vector<cv::Mat>& images,
                                       const ImagePipelineOptions& options = {});

// Steps 2-6 from detections already made (one per station, in order: this
// library's DetectTargets, or the user's own detector with `found` and the
// observation filled), in images of width x height pixels. The homography
// check is applied as in CalibrateImages (recomputed here when
// `homography` is not valid). The same errors, but for the images'.
ImageCalibrationResult CalibrateDetections(const ImageDataset& dataset,
                                           const std::vector<Detection>& detections, int width,
                                           int height, const ImagePipelineOptions& options = {});

}  // namespace axzb

#endif  // AXZB_IMAGES_PIPELINE_H_
