#include "axzb/images/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "axzb/calibration/calibrate.h"
#include "axzb/core/validate.h"
#include "axzb/images/pnp.h"
#include "axzb/images/setup.h"
#include "axzb/model/metrics.h"
#include "axzb/numerics/statistics.h"

namespace axzb {

bool ImagePipelineOptions::IsValid(std::string* error) const {
  if (homography_threshold_px && !(std::isfinite(*homography_threshold_px) &&
                                   *homography_threshold_px >= 0.0)) {
    *error = "images: homography_threshold_px must be a finite number >= 0";
    return false;
  }
  if (holdout_folds != 0 && holdout_folds < 2) {
    *error = "images: holdout_folds must be 0 (none) or at least 2";
    return false;
  }
  if (threads < 0) {
    *error = "images: threads must be >= 0 (0: all cores)";
    return false;
  }
  if (calibration_max_views != 0 && calibration_max_views < kIntrinsicsMinViews) {
    *error = "images: calibration_max_views must be 0 (all) or at least " +
             std::to_string(kIntrinsicsMinViews);
    return false;
  }
  return detection.IsValid(error) && intrinsics.IsValid(error) && refine.IsValid(error);
}

namespace {

constexpr double kNoRms = std::numeric_limits<double>::quiet_NaN();
constexpr int kMinStations = 3;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

ImageCalibrationResult PipelineFailure(Status status, std::string message) {
  ImageCalibrationResult r;
  r.status = status;
  r.message = std::move(message);
  return r;
}

std::string Station(size_t i, const ImageDataset& dataset) {
  return "stations[" + std::to_string(i) + "] (" + dataset.stations[i].image + ")";
}

// The views cv::calibrateCamera is given: all, or evenly spread over `use`
// when the camera is only the refinement's start.
std::vector<TargetObservation> CalibrationViews(const std::vector<TargetObservation>& found,
                                                const std::vector<int>& use,
                                                const ImagePipelineOptions& options) {
  const size_t m = use.size();
  const size_t k = options.refine_calibrated_camera && options.calibration_max_views > 0
                       ? std::min<size_t>(m, options.calibration_max_views)
                       : m;
  std::vector<TargetObservation> views;
  for (size_t j = 0; j < k; ++j) views.push_back(found[use[j * m / k]]);
  return views;
}

// What one fit (the whole data set, or a cross-validation fold) produces.
struct Fit {
  RefineResult refined;
  Rigid3 start_X, start_Z;
  PairResidual start_rms;
  bool camera_calibrated = false;
  std::vector<std::string> warnings;
};

// Steps 2-5 on the stations `use` (indices of detected stations): the
// camera (given, or calibrated from these stations' detections), PnP, the
// pose-level start, the refinement. Per-station failures (PnP) are written
// to `reasons` when given (the full fit), and those stations skipped.
StatusOr<Fit> FitStations(const ImageDataset& dataset, const std::vector<TargetObservation>& found,
                          const std::vector<int>& use, int width, int height,
                          const ImagePipelineOptions& options,
                          std::vector<std::string>* reasons = nullptr,
                          std::vector<PnPResult>* poses = nullptr) {
  Fit fit;
  CameraModel camera;
  bool higher_order_fixed = false;
  if (dataset.camera) {
    camera = *dataset.camera;
    camera.width = width;
    camera.height = height;
  } else {
    const IntrinsicsResult intrinsics = CalibrateIntrinsics(
        dataset.target, CalibrationViews(found, use, options), width, height, options.intrinsics);
    if (!intrinsics.ok()) {
      return Check::Fail(intrinsics.status, "camera calibration: " + intrinsics.message);
    }
    camera = intrinsics.camera;
    higher_order_fixed = intrinsics.higher_order_fixed;
    fit.camera_calibrated = true;
  }

  // PnP, and the pairs (A_i, B_i) of the stations it found a pose for.
  Problem problem;
  std::vector<StationObservation> stations(dataset.stations.size());
  std::vector<int> posed;
  for (int i : use) {
    const PnPResult pnp = EstimateCameraFromTarget(dataset.target, found[i], camera);
    if (poses) (*poses)[i] = pnp;
    if (!pnp.ok()) {
      if (reasons) (*reasons)[i] = "PnP failed: " + pnp.message;
      continue;
    }
    problem.pairs.push_back({PoseA(dataset.setup, pnp.camera_from_target),
                             dataset.stations[i].base_from_flange});
    stations[i].observation = found[i];
    posed.push_back(i);
  }
  for (size_t i = 0; i < stations.size(); ++i) {
    stations[i].base_from_flange = dataset.stations[i].base_from_flange;
  }
  if (static_cast<int>(posed.size()) < kMinStations) {
    return Check::Fail(Status::kTooFewPairs,
                        "the camera's pose was found in only " + std::to_string(posed.size()) +
                            " images (need " + std::to_string(kMinStations) + ")");
  }

  // The pose-level start: ml without a noise model (estimated), robust when
  // there are enough stations to outvote a wrong PnP pose.
  CalibrateOptions start_options;
  start_options.robust = static_cast<int>(posed.size()) >= kRobustMinPairs + 2;
  const CalibrationReport start = Calibrate(problem, start_options);
  if (!start.result.ok()) {
    return Check::Fail(start.result.status, "pose-level start: " + start.result.message);
  }
  fit.start_X = start.result.X;
  fit.start_Z = start.result.Z;
  fit.start_rms = RmsResidual(start.result.residuals);

  RefineOptions refine = options.refine;
  const bool refine_camera =
      fit.camera_calibrated ? options.refine_calibrated_camera : options.refine_given_camera;
  refine.refine_intrinsics = refine.refine_intrinsics || refine_camera;
  refine.refine_distortion = refine.refine_distortion || refine_camera;
  refine.fix_k3 = refine.fix_k3 || options.intrinsics.fix_k3 || higher_order_fixed;
  refine.fix_tangential = refine.fix_tangential || options.intrinsics.zero_tangent;
  refine.fix_aspect_ratio = refine.fix_aspect_ratio || options.intrinsics.fix_aspect_ratio;
  refine.fix_principal_point =
      refine.fix_principal_point || options.intrinsics.fix_principal_point;
  fit.refined = RefineOnImages(dataset.setup, dataset.target, camera, stations, fit.start_X,
                               fit.start_Z, refine);
  if (!fit.refined.ok()) {
    return Check::Fail(fit.refined.status, "refinement: " + fit.refined.message);
  }
  return fit;
}


// The checks both entry points share: options, target, stations, robot
// poses, the camera against the image size.
Check CheckDataset(const ImageDataset& dataset, size_t inputs, const char* what, int width,
                   int height, const ImagePipelineOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Check::Fail(Status::kInvalidOptions, error);
  if (!dataset.target.IsValid(&error)) return Check::Fail(Status::kInvalidInput, error);
  const size_t n = dataset.stations.size();
  if (static_cast<int>(n) < kMinStations) {
    return Check::Fail(Status::kTooFewPairs, "need at least " + std::to_string(kMinStations) +
                                                 " stations, got " + std::to_string(n));
  }
  if (inputs != n) {
    return Check::Fail(Status::kInvalidInput, std::to_string(inputs) + " " + what + " for " +
                                                  std::to_string(n) + " stations");
  }
  for (size_t i = 0; i < n; ++i) {
    const Check pose = CheckRigid(dataset.stations[i].base_from_flange, Station(i, dataset) + ".robot");
    if (!pose.ok()) return pose;
  }
  if (!(width > 0 && height > 0)) return Check::Fail(Status::kInvalidInput, "the image size must be positive");
  if (dataset.camera) {
    CameraModel sized = *dataset.camera;
    if (sized.width == 0 && sized.height == 0) {
      sized.width = width;
      sized.height = height;
    }
    if (!sized.IsValid(&error)) return Check::Fail(Status::kInvalidInput, error);
    if (sized.width != width || sized.height != height) {
      return Check::Fail(Status::kInvalidInput,
                         "camera.image_size is " + std::to_string(sized.width) + " x " +
                             std::to_string(sized.height) + " but the images are " +
                             std::to_string(width) + " x " + std::to_string(height));
    }
  }
  return Check::Ok();
}

// The detection options of the pipeline: the camera (sized), the threads;
// the homography check is the pipeline's own (Steps2To6), so it is off here.
DetectionOptions PipelineDetection(const ImageDataset& dataset, int width, int height,
                                   const ImagePipelineOptions& options) {
  DetectionOptions detection = options.detection;
  detection.threads = options.threads;
  detection.homography_threshold_px = 0.0;
  if (dataset.camera) {
    detection.camera = *dataset.camera;
    detection.camera->width = width;
    detection.camera->height = height;
  }
  return detection;
}

ImageCalibrationResult Steps2To6(const ImageDataset& dataset, const std::vector<Detection>& detections,
                                 int width, int height, const ImagePipelineOptions& options,
                                 double detect_seconds);

}  // namespace

ImageCalibrationResult CalibrateImages(const ImageDataset& dataset,
                                       const std::vector<cv::Mat>& images,
                                       const ImagePipelineOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const int width = images.empty() ? 0 : images[0].cols;
  const int height = images.empty() ? 0 : images[0].rows;
  Check check = CheckDataset(dataset, images.size(), "images", width, height, options);
  for (size_t i = 0; check.ok() && i < images.size(); ++i) {
    if (images[i].empty()) {
      check = Check::Fail(Status::kInvalidInput, Station(i, dataset) + ": empty image");
    } else if (images[i].size() != images[0].size()) {
      check = Check::Fail(Status::kInvalidInput,
                          Station(i, dataset) + ": image of " + std::to_string(images[i].cols) +
                              " x " + std::to_string(images[i].rows) + " pixels, but " +
                              Station(0, dataset) + " is " + std::to_string(width) + " x " +
                              std::to_string(height));
    }
  }
  if (!check.ok()) return PipelineFailure(check.status, check.message);
  const std::vector<Detection> detections =
      DetectTargets(images, dataset.target, PipelineDetection(dataset, width, height, options));
  return Steps2To6(dataset, detections, width, height, options, SecondsSince(start));
}

ImageCalibrationResult CalibrateDetections(const ImageDataset& dataset,
                                           const std::vector<Detection>& detections, int width,
                                           int height, const ImagePipelineOptions& options) {
  Check check = CheckDataset(dataset, detections.size(), "detections", width, height, options);
  const std::vector<Eigen::Vector3d> points = dataset.target.Points();
  for (size_t i = 0; check.ok() && i < detections.size(); ++i) {
    const TargetObservation& o = detections[i].observation;
    if (!detections[i].found) continue;
    if (o.pixels.size() != o.ids.size()) {
      check = Check::Fail(Status::kInvalidInput, Station(i, dataset) + ": ids and pixels differ in number");
    }
    for (size_t k = 0; check.ok() && k < o.ids.size(); ++k) {
      if (o.ids[k] < 0 || o.ids[k] >= static_cast<int>(points.size()) || !o.pixels[k].allFinite()) {
        check = Check::Fail(Status::kInvalidInput, Station(i, dataset) + ": point " + std::to_string(k) +
                                                       " has an id outside the target or a non-finite pixel");
      }
    }
  }
  if (!check.ok()) return PipelineFailure(check.status, check.message);
  return Steps2To6(dataset, detections, width, height, options, 0.0);
}

namespace {

ImageCalibrationResult Steps2To6(const ImageDataset& dataset, const std::vector<Detection>& detections,
                                 int width, int height, const ImagePipelineOptions& options,
                                 double detect_seconds) {
  const size_t n = dataset.stations.size();
  ImageCalibrationResult result;
  result.setup = dataset.setup;
  result.stations.resize(n);
  for (size_t i = 0; i < n; ++i) result.stations[i].image = dataset.stations[i].image;
  result.detect_seconds = detect_seconds;
  const auto calibrate_start = std::chrono::steady_clock::now();

  // The homography check: the user's threshold on the largest residual, or
  // the data set's on the mean, or the detection options'.
  double threshold = options.detection.homography_threshold_px;
  HomographyStatistic statistic = options.detection.homography_statistic;
  if (options.homography_threshold_px) {
    threshold = *options.homography_threshold_px;
    statistic = HomographyStatistic::kMax;
  } else if (dataset.homography_threshold_px) {
    threshold = *dataset.homography_threshold_px;
    statistic = HomographyStatistic::kMean;
  }
  const bool mean = statistic == HomographyStatistic::kMean;
  std::optional<CameraModel> sized_camera = dataset.camera;
  if (sized_camera) {
    sized_camera->width = width;
    sized_camera->height = height;
  }

  std::vector<TargetObservation> found(n);
  std::vector<std::string> reasons(n);
  std::vector<int> detected;
  for (size_t i = 0; i < n; ++i) {
    ImageStationReport& s = result.stations[i];
    s.detected = detections[i].found;
    s.homography = detections[i].homography;
    s.num_points = static_cast<int>(detections[i].observation.size());
    if (detections[i].found) {
      found[i] = detections[i].observation;
      detected.push_back(static_cast<int>(i));
    } else {
      reasons[i] = detections[i].reason.empty() ? "not detected" : detections[i].reason;
    }
  }
  const auto too_few = [&](const std::vector<int>& kept) {
    std::string why;
    for (size_t i = 0; i < n && why.size() < 200; ++i) {
      if (!reasons[i].empty()) why += (why.empty() ? "" : "; ") + Station(i, dataset) + ": " + reasons[i];
    }
    return PipelineFailure(Status::kTooFewPairs,
                           "the target was found in only " + std::to_string(kept.size()) + " of " +
                               std::to_string(n) + " images (need " + std::to_string(kMinStations) +
                               ")" + (why.empty() ? "" : ": " + why));
  };
  if (static_cast<int>(detected.size()) < kMinStations) return too_few(detected);

  // The homography check on undistorted pixels: with the given camera, or,
  // without one, with a first calibration on every detection (and the fit
  // below calibrates again without the rejected views).
  std::optional<CameraModel> check_camera = sized_camera;
  if (!check_camera && threshold > 0.0) {
    const IntrinsicsResult first = CalibrateIntrinsics(
        dataset.target, CalibrationViews(found, detected, options), width, height, options.intrinsics);
    if (first.ok()) check_camera = first.camera;
  }
  if (check_camera && threshold > 0.0) {
    std::vector<int> kept;
    for (int i : detected) {
      ImageStationReport& s = result.stations[i];
      if (!s.homography.valid || !dataset.camera) {
        s.homography = ComputeHomographyResiduals(dataset.target, found[i], check_camera);
      }
      const double value = mean ? s.homography.mean_px : s.homography.max_px;
      if (!s.homography.valid) {
        reasons[i] = "homography check: " + s.homography.message;
        continue;
      }
      if (value > threshold) {
        char text[200];
        std::snprintf(text, sizeof(text),
                      "homography check: %s residual %.2f px (largest at point %d) exceeds %.2f px",
                      mean ? "mean" : "largest", value, s.homography.worst_id, threshold);
        reasons[i] = text;
        continue;
      }
      kept.push_back(i);
    }
    if (static_cast<int>(kept.size()) < kMinStations) return too_few(kept);
    detected = kept;
  }

  std::vector<PnPResult> poses(n);
  const StatusOr<Fit> fitted =
      FitStations(dataset, found, detected, width, height, options, &reasons, &poses);
  if (!fitted.ok()) return PipelineFailure(fitted.check.status, fitted.check.message);
  const Fit& fit = fitted.value;
  const RefineResult& refined = fit.refined;
  result.calibrate_seconds = SecondsSince(calibrate_start);

  result.X = refined.X;
  result.Z = refined.Z;
  result.camera = refined.camera;
  result.camera_calibrated = fit.camera_calibrated;
  result.camera_refined =
      fit.camera_calibrated ? options.refine_calibrated_camera : options.refine_given_camera;
  result.reprojection_rms_px = refined.rms_px;
  result.pixel_sigma = refined.pixel_sigma;
  result.used_stations = refined.used_stations;
  result.used_points = refined.used_points;
  result.uncertainty = refined.uncertainty;
  result.camera_covariance = refined.camera_covariance;
  result.start_X = fit.start_X;
  result.start_Z = fit.start_Z;
  result.start_rms_rotation_deg = fit.start_rms.rotation_deg;
  result.start_rms_translation = fit.start_rms.translation;
  result.warnings = refined.warnings;
  result.observations.resize(n);
  for (size_t i = 0; i < n; ++i) {
    result.stations[i].detected = detections[i].found;
    ImageStationReport& s = result.stations[i];
    const StationRefinement& r = refined.stations[i];
    s.used = r.used && reasons[i].empty();
    s.reason = !reasons[i].empty() ? reasons[i] : r.used ? "" : r.reason;
    s.reprojection_rms_px = r.num_points > 0 ? r.rms_px : kNoRms;
    s.holdout_rms_px = kNoRms;
    if (poses[i].ok()) {
      s.camera_from_target = poses[i].camera_from_target;
      s.pnp_rms_px = poses[i].rms_px;
    }
    if (detections[i].found) result.observations[i] = detections[i].observation;
  }

  // Step 6.
  if (options.holdout_folds > 0) {
    const auto holdout_start = std::chrono::steady_clock::now();
    std::vector<StationObservation> stations(n);
    for (size_t i = 0; i < n; ++i) {
      stations[i].base_from_flange = dataset.stations[i].base_from_flange;
      if (result.stations[i].used) stations[i].observation = found[i];
    }
    ImagePipelineOptions fold_options = options;
    fold_options.holdout_folds = 0;
    const FitFunction fold_fit = [&](const std::vector<int>& training) -> StatusOr<FittedCalibration> {
      const StatusOr<Fit> f = FitStations(dataset, found, training, width, height, fold_options);
      if (!f.ok()) return f.check;
      return FittedCalibration{f.value.refined.X, f.value.refined.Z, f.value.refined.camera};
    };
    CrossValidationOptions cv;
    cv.folds = options.holdout_folds;
    cv.seed = options.holdout_seed;
    const CrossValidationResult holdout =
        CrossValidate(dataset.setup, dataset.target, stations, fold_fit, cv);
    if (holdout.ok() || !holdout.folds.empty()) {
      result.holdout = holdout;
      for (size_t i = 0; i < n && i < holdout.station_rms_px.size(); ++i) {
        result.stations[i].holdout_rms_px = holdout.station_rms_px[i];
      }
      if (!holdout.ok()) result.warnings.push_back("cross-validation: " + holdout.message);
    } else {
      result.warnings.push_back("no cross-validation: " + holdout.message);
    }
    result.holdout_seconds = SecondsSince(holdout_start);
  }

  // A camera held fixed that does not describe the lens (or robot poses
  // worse than the images) shows as residuals well above those of PnP,
  // which fits each image on its own.
  std::vector<double> pnp_rms;
  for (const ImageStationReport& s : result.stations) {
    if (s.used && s.pnp_rms_px > 0.0) pnp_rms.push_back(s.pnp_rms_px);
  }
  if (!result.camera_refined && !pnp_rms.empty() && result.reprojection_rms_px > 2.0 * Median(pnp_rms)) {
    char text[300];
    std::snprintf(text, sizeof(text),
                  "the reprojection RMS (%.2f px) is %.1fx that of PnP in each image alone (median "
                  "%.2f px): the camera model held fixed may not describe the lens (try refining it with X and Z), "
                  "or the robot poses are less accurate than the images",
                  result.reprojection_rms_px, result.reprojection_rms_px / Median(pnp_rms),
                  Median(pnp_rms));
    result.warnings.push_back(text);
  }
  const int not_detected = static_cast<int>(std::count_if(
      result.stations.begin(), result.stations.end(), [](const ImageStationReport& s) { return !s.detected; }));
  if (not_detected > 0) {
    result.warnings.push_back("the target was not found in " + std::to_string(not_detected) + " of " +
                              std::to_string(n) + " images (see stations[].reason)");
  }
  result.status = Status::kOk;
  return result;
}

}  // namespace

}  // namespace axzb
