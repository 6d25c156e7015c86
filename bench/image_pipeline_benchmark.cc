// The image pipeline (images/pipeline.h) against the truth and against its
// peers, on rendered images (images/synthetic.h) and on the shared real
// data set. Measures, asserts nothing.
//
//   build/bench/axzb_image_pipeline_benchmark [--trials T] [--data CAL_DATA_YAML]
//
//  1. Speed: the whole pipeline (detection on all cores, camera
//     calibration, PnP, ml start, refinement) on 88 rendered images of
//     640 x 480 (a 9 x 6 chessboard, eye-in-hand), with the camera given and
//     calibrated from the images; median of 3 runs, per step.
//  2. Rendered data sets (20 stations, T seeds, both setups, camera
//     calibrated from the images): the errors of X and Z against the truth
//     and the 5-fold held-out RMS of: the pipeline; its pose-level start
//     alone (PnP then ml); OpenCV's pipeline (calibrateCamera -> solvePnP ->
//     calibrateRobotWorldHandEye, reference/opencv_image_pipeline.h) on the
//     same detections and folds.
//  3. Consistency of the reported uncertainty over T seeds (12 stations, new
//     views and noise each): the mean of e^T C^-1 e (12 when honest).
//  4. The shared data set (eye-to-hand, ChArUco, its intrinsics given): the
//     2-fold held-out RMS over 5 seeds of the folds: the pipeline with the
//     intrinsics held, the pipeline refining them, the pose-level start,
//     OpenCV's pipeline with the given intrinsics.
//  5. What to refine (--intrinsics auto): on rendered sets (20 stations,
//     camera calibrated from the images, both setups) whose robot has no,
//     typical or large kinematic errors (images/synthetic.h SyntheticRobot,
//     simulation/robot_errors.h), and on the shared set (camera given), the
//     5-fold (shared set: 4-fold, seeds 1-5) held-out RMS of the three fixed
//     choices, of auto, and of OpenCV's pipeline on the same detections and
//     folds; per set the ratio of auto to the best fixed choice, and the
//     time of one calibration with auto (no hold-out).
//
//   --section N runs only section N.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "axzb/app/image_dataset_io.h"
#include "axzb/app/image_files.h"
#include "axzb/calibration/calibrate.h"
#include "axzb/images/detect.h"
#include "axzb/images/pipeline.h"
#include "axzb/images/pnp.h"
#include "axzb/images/synthetic.h"
#include "axzb/model/metrics.h"
#include "axzb/numerics/statistics.h"
#include "reference/opencv_image_pipeline.h"

namespace {

using namespace axzb;

Target Chessboard() {
  Target t;
  t.type = TargetType::kChessboard;
  t.cols = 9;
  t.rows = 6;
  t.square = 15.0;
  return t;
}

RenderOptions Realistic(uint64_t seed) {
  RenderOptions o;
  o.blur_sigma_px = 0.8;
  o.noise_sigma = 2.0;
  o.illumination_gradient = 0.2;
  o.jpeg_quality = 90;
  o.seed = seed;
  return o;
}

struct Rendered {
  SyntheticImages truth;
  std::vector<cv::Mat> images;
};

Rendered Render(CameraSetup setup, int stations, uint64_t seed) {
  SyntheticImagesOptions o;
  o.setup = setup;
  o.stations = stations;
  o.seed = seed;
  o.noise_seed = seed;
  o.target = Chessboard();
  Rendered r;
  r.truth = MakeSyntheticImages(o);
  r.images = RenderSyntheticImages(r.truth, Realistic(seed)).value;
  return r;
}

std::vector<StationObservation> Stations(const ImageDataset& dataset, const ImageCalibrationResult& r) {
  std::vector<StationObservation> stations(dataset.stations.size());
  for (size_t i = 0; i < stations.size(); ++i) {
    stations[i].base_from_flange = dataset.stations[i].base_from_flange;
    if (r.stations[i].used) stations[i].observation = r.observations[i];
  }
  return stations;
}

// The peers as cross-validation fits on the pipeline's detections.
FitFunction OpenCvFit(const ImageDataset& dataset, const std::vector<StationObservation>& stations,
                      const std::optional<CameraModel>& camera, int width, int height) {
  return [=](const std::vector<int>& training) -> StatusOr<FittedCalibration> {
    const reference::OpenCvImageFit f = reference::OpenCvImagePipeline(
        dataset.setup, dataset.target, camera, width, height, stations, training);
    if (!f.ok) return Check::Fail(Status::kNoConvergence, f.message);
    return FittedCalibration{f.X, f.Z, f.camera};
  };
}

// PnP then ml (the pose-level start alone), with the pipeline's camera.
FitFunction PoseLevelFit(const ImageDataset& dataset, const std::vector<StationObservation>& stations,
                         const CameraModel& camera) {
  return [=](const std::vector<int>& training) -> StatusOr<FittedCalibration> {
    Problem problem;
    for (int i : training) {
      const PnPResult pnp = EstimateCameraFromTarget(dataset.target, stations[i].observation, camera);
      if (!pnp.ok()) continue;
      problem.pairs.push_back({PoseA(dataset.setup, pnp.camera_from_target), stations[i].base_from_flange});
    }
    const CalibrationReport r = Calibrate(problem);
    if (!r.result.ok()) return Check::Fail(r.result.status, r.result.message);
    return FittedCalibration{r.result.X, r.result.Z, camera};
  };
}

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void Speed() {
  std::printf("1. Speed: 88 rendered images of 640 x 480 (9 x 6 chessboard, eye-in-hand), median of 3 runs, seconds\n");
  const Rendered data = Render(CameraSetup::kEyeInHand, 88, 1);
  std::printf("   %zu images rendered\n", data.images.size());
  for (bool given : {true, false}) {
    std::vector<double> detect, calibrate, total, refine;
    for (int run = 0; run < 3; ++run) {
      const auto start = std::chrono::steady_clock::now();
      const ImageCalibrationResult r = CalibrateImages(SyntheticDataset(data.truth, given), data.images);
      total.push_back(Seconds(start));
      if (!r.ok()) {
        std::printf("   failed: %s\n", r.message.c_str());
        return;
      }
      detect.push_back(r.detect_seconds);
      calibrate.push_back(r.calibrate_seconds);
    }
    std::printf("   camera %-10s total %.3f = detection %.3f + calibration %.3f (camera, PnP, ml, refinement)\n",
                given ? "given" : "calibrated", Median(total), Median(detect), Median(calibrate));
  }
}

void RenderedSets(int trials) {
  std::printf("\n2. Rendered data sets, 20 stations, camera calibrated from the images, %d seeds: median errors, "
              "5-fold held-out RMS (px)\n", trials);
  std::printf("   %-12s %-22s %9s %9s %9s %9s %10s\n", "setup", "method", "rot X deg", "X mm",
              "rot Z deg", "Z mm", "held out");
  for (CameraSetup setup : {CameraSetup::kEyeInHand, CameraSetup::kEyeToHand}) {
    std::vector<double> e[3][4], h[3];
    for (int t = 0; t < trials; ++t) {
      const Rendered data = Render(setup, 20, 100 + t);
      const ImageDataset dataset = SyntheticDataset(data.truth, false);
      ImagePipelineOptions o;
      o.holdout_folds = 5;
      o.holdout_seed = t + 1;
      const ImageCalibrationResult r = CalibrateImages(dataset, data.images, o);
      if (!r.ok() || !r.holdout) continue;
      const std::vector<StationObservation> stations = Stations(dataset, r);
      CrossValidationOptions cv;
      cv.folds = 5;
      cv.seed = t + 1;
      const CrossValidationResult pose = CrossValidate(
          setup, dataset.target, stations, PoseLevelFit(dataset, stations, r.camera), cv);
      const CrossValidationResult opencv = CrossValidate(
          setup, dataset.target, stations,
          OpenCvFit(dataset, stations, std::nullopt, r.camera.width, r.camera.height), cv);
      std::vector<int> all;
      for (size_t i = 0; i < stations.size(); ++i) {
        if (stations[i].observation.size() > 0) all.push_back(static_cast<int>(i));
      }
      const reference::OpenCvImageFit full = reference::OpenCvImagePipeline(
          setup, dataset.target, std::nullopt, r.camera.width, r.camera.height, stations, all);
      const TruthError errors[3] = {
          CompareToTruth(r.X, r.Z, data.truth.X, data.truth.Z),
          CompareToTruth(r.start_X, r.start_Z, data.truth.X, data.truth.Z),
          CompareToTruth(full.X, full.Z, data.truth.X, data.truth.Z)};
      const double held[3] = {r.holdout->rms_px, pose.ok() ? pose.rms_px : NAN, opencv.ok() ? opencv.rms_px : NAN};
      for (int m = 0; m < 3; ++m) {
        e[m][0].push_back(errors[m].rot_err_x_deg);
        e[m][1].push_back(errors[m].trans_err_x);
        e[m][2].push_back(errors[m].rot_err_z_deg);
        e[m][3].push_back(errors[m].trans_err_z);
        if (std::isfinite(held[m])) h[m].push_back(held[m]);
      }
    }
    const char* names[3] = {"pipeline (images)", "PnP + ml (its start)", "OpenCV pipeline"};
    for (int m = 0; m < 3; ++m) {
      std::printf("   %-12s %-22s %9.4f %9.4f %9.4f %9.4f %10.3f\n", SetupToString(setup), names[m],
                  Median(e[m][0]), Median(e[m][1]), Median(e[m][2]), Median(e[m][3]), Median(h[m]));
    }
    std::printf("   %-12s OpenCV's held-out RMS / the pipeline's: %.1fx\n", SetupToString(setup),
                Median(h[2]) / Median(h[0]));
  }
}

void Consistency(int trials) {
  std::printf("\n3. Reported uncertainty, 12 stations, %d seeds: mean of e^T C^-1 e (12 when honest)\n", trials);
  for (bool given : {true, false}) {
    for (CameraSetup setup : {CameraSetup::kEyeInHand, CameraSetup::kEyeToHand}) {
      double sum = 0.0;
      int count = 0;
      for (int t = 0; t < trials; ++t) {
        const Rendered data = Render(setup, 12, 500 + t);
        const ImageCalibrationResult r = CalibrateImages(SyntheticDataset(data.truth, given), data.images);
        if (!r.ok() || !r.uncertainty) continue;
        const Eigen::Matrix<double, 12, 1> e = ErrorVector(r.X, r.Z, data.truth.X, data.truth.Z);
        sum += e.dot(r.uncertainty->covariance.ldlt().solve(e));
        ++count;
      }
      std::printf("   camera %-10s %-12s %6.2f over %d trials\n", given ? "given" : "calibrated",
                  SetupToString(setup), count ? sum / count : NAN, count);
    }
  }
}

void Shared(const std::string& path) {
  std::printf("\n4. The shared data set (%s): 2-fold held-out RMS, px, over the folds' seeds 1-5\n", path.c_str());
  const StatusOr<ImageDataset> dataset = ReadImageDataset(path);
  if (!dataset.ok()) {
    std::printf("   skipped: %s\n", dataset.check.message.c_str());
    return;
  }
  const StatusOr<std::vector<cv::Mat>> images = LoadImages(dataset.value);
  if (!images.ok()) {
    std::printf("   skipped: %s\n", images.check.message.c_str());
    return;
  }
  const char* names[4] = {"pipeline, intrinsics held", "pipeline, intrinsics refined", "PnP + ml (the start)",
                          "OpenCV pipeline (given intrinsics)"};
  std::vector<double> held[4];
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    ImagePipelineOptions o;
    o.holdout_folds = 2;
    o.holdout_seed = seed;
    const ImageCalibrationResult fixed = CalibrateImages(dataset.value, images.value, o);
    o.given_camera = CameraRefinement::kRefine;
    const ImageCalibrationResult refined = CalibrateImages(dataset.value, images.value, o);
    if (!fixed.ok() || !refined.ok()) {
      std::printf("   failed: %s%s\n", fixed.message.c_str(), refined.message.c_str());
      return;
    }
    const std::vector<StationObservation> stations = Stations(dataset.value, fixed);
    CrossValidationOptions cv;
    cv.folds = 2;
    cv.seed = seed;
    const CrossValidationResult pose = CrossValidate(
        dataset.value.setup, dataset.value.target, stations, PoseLevelFit(dataset.value, stations, fixed.camera), cv);
    const CrossValidationResult opencv = CrossValidate(
        dataset.value.setup, dataset.value.target, stations,
        OpenCvFit(dataset.value, stations, fixed.camera, fixed.camera.width, fixed.camera.height), cv);
    held[0].push_back(fixed.holdout->rms_px);
    held[1].push_back(refined.holdout->rms_px);
    held[2].push_back(pose.rms_px);
    held[3].push_back(opencv.rms_px);
  }
  for (int m = 0; m < 4; ++m) {
    double mean = 0.0;
    for (double v : held[m]) mean += v / held[m].size();
    std::printf("   %-36s mean %.3f (%.3f to %.3f)\n", names[m], mean,
                *std::min_element(held[m].begin(), held[m].end()),
                *std::max_element(held[m].begin(), held[m].end()));
  }
}

// Detections of rendered images, once per set: the pipeline's inputs.
struct DetectedSet {
  SyntheticImages truth;
  ImageDataset dataset;
  std::vector<Detection> detections;
};

DetectedSet DetectRendered(const SyntheticImagesOptions& o, uint64_t seed, bool with_camera) {
  DetectedSet d;
  d.truth = MakeSyntheticImages(o);
  const std::vector<cv::Mat> images = RenderSyntheticImages(d.truth, Realistic(seed)).value;
  d.dataset = SyntheticDataset(d.truth, with_camera);
  d.detections = DetectTargets(images, d.dataset.target);
  return d;
}

// The held-out RMS of the pipeline with `refinement` (5 choices: the three
// fixed, auto, and NaN on failure).
double HeldOut(const ImageDataset& dataset, const std::vector<Detection>& detections, int width, int height,
               CameraRefinement refinement, int folds, uint64_t seed, ImageCalibrationResult* out = nullptr) {
  ImagePipelineOptions o;
  o.given_camera = refinement;
  o.calibrated_camera = refinement;
  o.holdout_folds = folds;
  o.holdout_seed = seed;
  const ImageCalibrationResult r = CalibrateDetections(dataset, detections, width, height, o);
  if (out) *out = r;
  return r.ok() && r.holdout && r.holdout->ok() ? r.holdout->rms_px : NAN;
}

// OpenCV's pipeline held out on the pipeline's detections and folds.
double OpenCvHeldOut(const ImageDataset& dataset, const ImageCalibrationResult& r, int folds, uint64_t seed) {
  const std::vector<StationObservation> stations = Stations(dataset, r);
  CrossValidationOptions cv;
  cv.folds = folds;
  cv.seed = seed;
  std::optional<CameraModel> camera = dataset.camera;
  if (camera) {
    camera->width = r.camera.width;
    camera->height = r.camera.height;
  }
  const CrossValidationResult opencv = CrossValidate(
      dataset.setup, dataset.target, stations, OpenCvFit(dataset, stations, camera, r.camera.width, r.camera.height),
      cv);
  return opencv.ok() ? opencv.rms_px : NAN;
}

void WhatToRefine(int trials, const std::string& shared) {
  const CameraRefinement choices[4] = {CameraRefinement::kRefine, CameraRefinement::kRefineIntrinsics,
                                       CameraRefinement::kHold, CameraRefinement::kAuto};
  std::printf("\n5. What to refine: held-out RMS (px, median over sets), auto / best fixed choice per set, "
              "auto's choices, OpenCV's pipeline\n");
  std::printf("   %-12s %-8s %8s %8s %8s %8s %8s  %-22s %-16s %s\n", "setup", "robot", "refine", "r-intr", "hold",
              "auto", "OpenCV", "auto/best: median max", "chosen (r/ri/h)", "auto s");
  struct Level {
    const char* name;
    double scale;  // of the default robot errors; < 0: no robot model
  };
  const Level levels[3] = {{"exact", -1.0}, {"typical", 1.0}, {"large", 3.0}};
  int over = 0, sets = 0;
  for (CameraSetup setup : {CameraSetup::kEyeInHand, CameraSetup::kEyeToHand}) {
    for (const Level& level : levels) {
      std::vector<double> held[5], ratio, seconds;
      int chosen[3] = {0, 0, 0};
      for (int t = 0; t < trials; ++t) {
        SyntheticImagesOptions o;
        o.setup = setup;
        o.stations = 20;
        o.seed = 300 + t;
        o.noise_seed = 300 + t;
        o.target = Chessboard();
        if (level.scale > 0.0) {
          SyntheticRobot robot;
          RobotErrorOptions& e = robot.errors;
          e.joint_offset_sigma_deg *= level.scale;
          e.twist_sigma_deg *= level.scale;
          e.link_sigma *= level.scale;
          e.pose_rotation_sigma_deg *= level.scale;
          e.pose_translation_sigma *= level.scale;
          e.seed = 300 + t;
          o.robot = robot;
        }
        const DetectedSet d = DetectRendered(o, 300 + t, false);
        double h[5];
        ImageCalibrationResult auto_result;
        for (int c = 0; c < 4; ++c) {
          h[c] = HeldOut(d.dataset, d.detections, d.truth.camera.width, d.truth.camera.height, choices[c], 5,
                         t + 1, c == 3 ? &auto_result : nullptr);
        }
        h[4] = auto_result.ok() ? OpenCvHeldOut(d.dataset, auto_result, 5, t + 1) : NAN;
        for (int c = 0; c < 5; ++c) {
          if (std::isfinite(h[c])) held[c].push_back(h[c]);
        }
        const double best = std::min({h[0], h[1], h[2]});
        if (std::isfinite(h[3]) && std::isfinite(best)) {
          ratio.push_back(h[3] / best);
          ++sets;
          over += h[3] / best > 1.02;
        }
        const auto start = std::chrono::steady_clock::now();
        ImagePipelineOptions timing;
        const ImageCalibrationResult r =
            CalibrateDetections(d.dataset, d.detections, d.truth.camera.width, d.truth.camera.height, timing);
        seconds.push_back(Seconds(start));
        if (r.ok()) chosen[static_cast<int>(r.camera_refinement) - 1]++;
      }
      std::printf("   %-12s %-8s %8.3f %8.3f %8.3f %8.3f %8.3f  %8.3f %8.3f      %2d/%2d/%2d %12.2f\n",
                  SetupToString(setup), level.name, Median(held[0]), Median(held[1]), Median(held[2]),
                  Median(held[3]), Median(held[4]), Median(ratio),
                  ratio.empty() ? NAN : *std::max_element(ratio.begin(), ratio.end()), chosen[0], chosen[1],
                  chosen[2], Median(seconds));
    }
  }
  // The shared set, camera given.
  const StatusOr<ImageDataset> dataset = ReadImageDataset(shared);
  if (!dataset.ok()) {
    std::printf("   shared set skipped: %s\n", dataset.check.message.c_str());
  } else {
    const StatusOr<std::vector<cv::Mat>> images = LoadImages(dataset.value);
    if (images.ok()) {
      const int width = images.value[0].cols, height = images.value[0].rows;
      DetectionOptions detection;
      detection.camera = *dataset.value.camera;
      detection.camera->width = width;
      detection.camera->height = height;
      detection.homography_threshold_px = 0.0;
      const std::vector<Detection> detections = DetectTargets(images.value, dataset.value.target, detection);
      for (uint64_t seed = 1; seed <= 5; ++seed) {
        double h[5];
        ImageCalibrationResult auto_result;
        for (int c = 0; c < 4; ++c) {
          h[c] = HeldOut(dataset.value, detections, width, height, choices[c], 4, seed,
                         c == 3 ? &auto_result : nullptr);
        }
        h[4] = auto_result.ok() ? OpenCvHeldOut(dataset.value, auto_result, 4, seed) : NAN;
        const double best = std::min({h[0], h[1], h[2]});
        ++sets;
        over += !(h[3] / best <= 1.02);
        std::printf("   %-12s %-8s %8.3f %8.3f %8.3f %8.3f %8.3f  %8.3f (folds' seed %d, auto chose %s)\n",
                    "shared set", "real", h[0], h[1], h[2], h[3], h[4], h[3] / best, static_cast<int>(seed),
                    auto_result.ok() ? CameraRefinementToString(auto_result.camera_refinement) : "-");
      }
    }
  }
  std::printf("   sets where auto is more than 2%% above the best fixed choice: %d of %d\n", over, sets);
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 10;
  int section = 0;
  std::string data = AXZB_SHARED_DATA_DIR "/charuco_eye_to_hand/cal_data.yaml";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--trials" && i + 1 < argc) {
      trials = std::atoi(argv[++i]);
    } else if (arg == "--data" && i + 1 < argc) {
      data = argv[++i];
    } else if (arg == "--section" && i + 1 < argc) {
      section = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--trials T] [--data CAL_DATA_YAML] [--section N]\n", argv[0]);
      return 1;
    }
  }
  if (section == 0 || section == 1) Speed();
  if (section == 0 || section == 2) RenderedSets(trials);
  if (section == 0 || section == 3) Consistency(trials);
  if (section == 0 || section == 4) Shared(data);
  if (section == 0 || section == 5) WhatToRefine(trials, data);
  return 0;
}
