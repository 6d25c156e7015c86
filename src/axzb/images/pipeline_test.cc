#include "axzb/images/pipeline.h"

#include <cmath>
#include <filesystem>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "axzb/app/image_dataset_io.h"
#include "axzb/app/image_files.h"
#include "axzb/core/so3.h"
#include "axzb/images/synthetic.h"
#include "axzb/model/metrics.h"
#include "axzb/numerics/statistics.h"
#ifdef AXZB_WITH_OPENCV
#include "reference/opencv_image_pipeline.h"
#endif

namespace axzb {
namespace {

// Rendered images as a camera makes them: blur, sensor noise, a mild
// lighting gradient.
RenderOptions Realistic(uint64_t seed) {
  RenderOptions o;
  o.blur_sigma_px = 0.8;
  o.noise_sigma = 2.0;
  o.illumination_gradient = 0.2;
  o.seed = seed;
  return o;
}

struct Rendered {
  SyntheticImages truth;
  std::vector<cv::Mat> images;
};

Rendered Render(CameraSetup setup, int stations, uint64_t seed, const Target& target) {
  SyntheticImagesOptions o;
  o.setup = setup;
  o.stations = stations;
  o.seed = seed;
  o.target = target;
  Rendered r;
  r.truth = MakeSyntheticImages(o);
  const StatusOr<std::vector<cv::Mat>> images = RenderSyntheticImages(r.truth, Realistic(seed));
  EXPECT_TRUE(images.ok()) << images.check.message;
  r.images = images.value;
  return r;
}

Target Chessboard() {
  Target t;
  t.type = TargetType::kChessboard;
  t.cols = 9;
  t.rows = 6;
  t.square = 15.0;
  return t;
}

Target Charuco() {
  Target t;
  t.type = TargetType::kCharuco;
  t.squares_x = 7;
  t.squares_y = 5;
  t.square = 20.0;
  t.marker = 14.0;
  t.dictionary = "DICT_5X5_100";
  return t;
}

// e^T C^-1 e of the (X, Z) error against the truth under the reported
// covariance: chi-square with 12 degrees of freedom when the uncertainty is
// honest.
double Nees(const ImageCalibrationResult& r, const SyntheticImages& truth) {
  const Eigen::Matrix<double, 12, 1> e = ErrorVector(r.X, r.Z, truth.X, truth.Z);
  return e.dot(r.uncertainty->covariance.ldlt().solve(e));
}

TEST(ImagePipeline, RecoversXAndZFromRenderedImagesWithTheGivenCamera) {
  for (CameraSetup setup : {CameraSetup::kEyeInHand, CameraSetup::kEyeToHand}) {
    SCOPED_TRACE(SetupToString(setup));
    const Rendered data = Render(setup, 12, 3, Chessboard());
    const ImageCalibrationResult r =
        CalibrateImages(SyntheticDataset(data.truth, true), data.images);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.used_stations, 12);
    EXPECT_FALSE(r.camera_calibrated);
    EXPECT_FALSE(r.camera_refined);
    ASSERT_TRUE(r.uncertainty.has_value());
    // Within its reported uncertainty (chi-square 12, 0.999: 32.9) ...
    EXPECT_LT(Nees(r, data.truth), ChiSquareQuantile(12, 0.999));
    // ... which is sub-millimetre and a few hundredths of a degree here.
    EXPECT_LT(r.uncertainty->x_rotation_deg(), 0.2);
    EXPECT_LT(r.uncertainty->z_translation(), 2.0);
    // The refinement on the images fits them better than every pose-level
    // start, and one of them was refined into the result.
    ASSERT_FALSE(r.starts.empty());
    int chosen = 0;
    for (const PoseStart& s : r.starts) {
      EXPECT_TRUE(s.ok) << s.method << ": " << s.message;
      EXPECT_LE(r.reprojection_rms_px, s.image_rms_px) << s.method;
      chosen += s.chosen;
    }
    EXPECT_EQ(chosen, 1);
    EXPECT_FALSE(r.start_method.empty());
    EXPECT_LT(r.reprojection_rms_px, 0.5);
    for (const ImageStationReport& s : r.stations) {
      EXPECT_TRUE(s.detected && s.used) << s.image << ": " << s.reason;
      EXPECT_EQ(s.num_points, 54);
    }
  }
}

// Without a camera: calibrated from the same images, then refined with X
// and Z; the intrinsics land within their reported deviations.
TEST(ImagePipeline, CalibratesTheCameraFromTheImagesToo) {
  const Rendered data = Render(CameraSetup::kEyeInHand, 16, 5, Chessboard());
  ImagePipelineOptions o;
  o.calibrated_camera = CameraRefinement::kRefine;
  const ImageCalibrationResult r = CalibrateImages(SyntheticDataset(data.truth, false), data.images, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.camera_refinement, CameraRefinement::kRefine);
  EXPECT_FALSE(r.camera_choice.has_value());
  EXPECT_TRUE(r.camera_calibrated);
  EXPECT_TRUE(r.camera_refined);
  ASSERT_TRUE(r.uncertainty.has_value());
  EXPECT_LT(Nees(r, data.truth), ChiSquareQuantile(12, 0.999));
  ASSERT_EQ(r.camera_covariance.rows(), 4 + static_cast<int>(r.camera.dist.size()));
  const double truth[4] = {data.truth.camera.K(0, 0), data.truth.camera.K(1, 1), data.truth.camera.K(0, 2),
                           data.truth.camera.K(1, 2)};
  const double estimate[4] = {r.camera.K(0, 0), r.camera.K(1, 1), r.camera.K(0, 2), r.camera.K(1, 2)};
  for (int k = 0; k < 4; ++k) {
    const double sigma = std::sqrt(r.camera_covariance(k, k));
    EXPECT_LT(std::abs(estimate[k] - truth[k]), 4.0 * sigma + 1e-9) << "intrinsic " << k;
    EXPECT_LT(sigma, 3.0) << "intrinsic " << k;  // pixels: determined
  }
}

// The default for a camera calibrated from the images: the data choose
// what to refine, by cross-validation on the stations, and say why.
TEST(ImagePipeline, ChoosesWhatToRefineByCrossValidation) {
  const Rendered data = Render(CameraSetup::kEyeToHand, 14, 21, Chessboard());
  const ImageCalibrationResult r = CalibrateImages(SyntheticDataset(data.truth, false), data.images);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_TRUE(r.camera_choice.has_value());
  const CameraRefinementChoice& choice = *r.camera_choice;
  EXPECT_TRUE(choice.cross_validated) << choice.reason;
  EXPECT_EQ(choice.folds, 5);
  EXPECT_EQ(choice.chosen, r.camera_refinement);
  ASSERT_EQ(choice.candidates.size(), 3u);
  double best = 1e300;
  for (const CameraRefinementCandidate& c : choice.candidates) {
    EXPECT_TRUE(c.ok) << c.message;
    EXPECT_GT(c.num_points, 0);
    EXPECT_TRUE(std::isfinite(c.holdout_rms_px));
    best = std::min(best, c.holdout_rms_px);
  }
  for (const CameraRefinementCandidate& c : choice.candidates) {
    if (c.refinement == choice.chosen) {
      EXPECT_LE(c.holdout_rms_px, (1.0 + ImagePipelineOptions().selection_margin) * best);
    }
  }
  EXPECT_NE(choice.reason.find(CameraRefinementToString(choice.chosen)), std::string::npos) << choice.reason;
  EXPECT_NE(choice.reason.find("cross-validation"), std::string::npos) << choice.reason;
  ASSERT_TRUE(r.uncertainty.has_value());
  EXPECT_LT(Nees(r, data.truth), ChiSquareQuantile(12, 0.999));
}

// calibrateCamera's intrinsics held are not exact: their error is in the
// reported uncertainty of X and Z (refine.h), which stays honest.
TEST(ImagePipeline, HoldingACalibratedCameraCountsItsError) {
  for (uint64_t seed : {5, 23}) {
    const Rendered data = Render(CameraSetup::kEyeInHand, 12, seed, Chessboard());
    ImagePipelineOptions o;
    o.calibrated_camera = CameraRefinement::kHold;
    const ImageCalibrationResult r = CalibrateImages(SyntheticDataset(data.truth, false), data.images, o);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_FALSE(r.camera_refined);
    ASSERT_TRUE(r.uncertainty.has_value());
    EXPECT_LT(Nees(r, data.truth), ChiSquareQuantile(12, 0.999)) << "seed " << seed;
  }
}

TEST(ImagePipeline, EyeToHandCharucoWithPartialViews) {
  const Rendered data = Render(CameraSetup::kEyeToHand, 10, 7, Charuco());
  // Cover a quarter of one image: that view keeps only part of the corners.
  std::vector<cv::Mat> images = data.images;
  images[2] = images[2].clone();
  images[2](cv::Rect(0, 0, images[2].cols / 2, images[2].rows / 2)).setTo(200);
  const ImageCalibrationResult r = CalibrateImages(SyntheticDataset(data.truth, true), images);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.used_stations, 10);
  EXPECT_LT(r.stations[2].num_points, 24);
  EXPECT_GE(r.stations[2].num_points, 6);
  EXPECT_LT(Nees(r, data.truth), ChiSquareQuantile(12, 0.999));
}

// A bad image is reported and skipped, not fatal; the held-out RMS comes
// with the cross-validation.
TEST(ImagePipeline, SkipsABadImageAndCrossValidates) {
  Rendered data = Render(CameraSetup::kEyeInHand, 10, 9, Chessboard());
  data.images[4] = cv::Mat(data.images[4].size(), data.images[4].type(), cv::Scalar(128));  // no target
  ImagePipelineOptions o;
  o.holdout_folds = 3;
  const ImageCalibrationResult r = CalibrateImages(SyntheticDataset(data.truth, true), data.images, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.stations[4].detected);
  EXPECT_FALSE(r.stations[4].used);
  EXPECT_NE(r.stations[4].reason.find("not found"), std::string::npos) << r.stations[4].reason;
  EXPECT_EQ(r.used_stations, 9);
  ASSERT_TRUE(r.holdout.has_value());
  EXPECT_EQ(r.holdout->folds.size(), 3u);
  // Predicted from the robot poses alone, the held-out points are a little
  // worse than the fitted ones but of the same order (rendering noise only).
  EXPECT_GT(r.holdout->rms_px, 0.8 * r.reprojection_rms_px);
  EXPECT_LT(r.holdout->rms_px, 3.0 * r.reprojection_rms_px);
  EXPECT_TRUE(std::isnan(r.stations[4].holdout_rms_px));
  EXPECT_TRUE(std::isfinite(r.stations[0].holdout_rms_px));
}

// A station whose robot pose was recorded wrong is left out by the
// refinement's outlier rule, with its reason.
TEST(ImagePipeline, LeavesOutAStationWithAWrongRobotPose) {
  const Rendered data = Render(CameraSetup::kEyeInHand, 12, 11, Chessboard());
  ImageDataset dataset = SyntheticDataset(data.truth, true);
  Rigid3& pose = dataset.stations[6].base_from_flange;
  pose = Rigid3(pose.rotation * ExpSO3(Eigen::Vector3d(0.0, 0.05, 0.0)), pose.translation);
  const ImageCalibrationResult r = CalibrateImages(dataset, data.images);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.stations[6].detected);
  EXPECT_FALSE(r.stations[6].used);
  EXPECT_FALSE(r.stations[6].reason.empty());
  EXPECT_EQ(r.used_stations, 11);
  EXPECT_LT(Nees(r, data.truth), ChiSquareQuantile(12, 0.999));
}

TEST(ImagePipeline, ErrorsNameTheStation) {
  const Rendered data = Render(CameraSetup::kEyeInHand, 4, 13, Chessboard());
  const ImageDataset dataset = SyntheticDataset(data.truth, true);
  std::vector<cv::Mat> images = data.images;
  cv::resize(images[2], images[2], cv::Size(320, 240));
  ImageCalibrationResult r = CalibrateImages(dataset, images);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("stations[2] (synthetic/002.png)"), std::string::npos) << r.message;

  images = data.images;
  images.pop_back();
  EXPECT_EQ(CalibrateImages(dataset, images).status, Status::kInvalidInput);

  images.clear();
  for (const cv::Mat& image : data.images) images.push_back(image.clone());
  for (int i : {0, 1}) images[i].setTo(128);
  r = CalibrateImages(dataset, images);
  EXPECT_EQ(r.status, Status::kTooFewPairs);
  EXPECT_NE(r.message.find("of 4 images (need 3)"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("stations[0] (synthetic/000.png): chessboard 9 x 6 not found"),
            std::string::npos)
      << r.message;

  ImageDataset bad = dataset;
  bad.stations[1].base_from_flange.rotation(0, 0) = std::nan("");
  r = CalibrateImages(bad, data.images);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("stations[1]"), std::string::npos) << r.message;

  bad = dataset;
  bad.camera->width = 800;
  EXPECT_EQ(CalibrateImages(bad, data.images).status, Status::kInvalidInput);

  ImagePipelineOptions o;
  o.holdout_folds = 1;
  EXPECT_EQ(CalibrateImages(dataset, data.images, o).status, Status::kInvalidOptions);
}

// Detections made elsewhere go in as well: the same answer.
TEST(ImagePipeline, CalibratesFromGivenDetections) {
  const Rendered data = Render(CameraSetup::kEyeInHand, 8, 15, Chessboard());
  const ImageDataset dataset = SyntheticDataset(data.truth, true);
  const ImageCalibrationResult from_images = CalibrateImages(dataset, data.images);
  DetectionOptions d;
  d.camera = data.truth.camera;
  const std::vector<Detection> detections = DetectTargets(data.images, dataset.target, d);
  const ImageCalibrationResult from_detections =
      CalibrateDetections(dataset, detections, data.truth.camera.width, data.truth.camera.height);
  ASSERT_TRUE(from_images.ok() && from_detections.ok()) << from_detections.message;
  EXPECT_LT((from_images.X.ToMatrix() - from_detections.X.ToMatrix()).norm(), 1e-9);
  std::vector<Detection> wrong = detections;
  wrong[3].observation.ids[0] = 999;
  const ImageCalibrationResult r = CalibrateDetections(dataset, wrong, 640, 480);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("stations[3]"), std::string::npos) << r.message;
}

#ifdef AXZB_WITH_OPENCV
// The shared real data set (eye-to-hand, ChArUco, given intrinsics): the
// target is used in every image, and with the given intrinsics held the
// held-out RMS of the calibration (2-fold, from the robot poses alone) is
// below that of OpenCV's pipeline (solvePnP -> calibrateRobotWorldHandEye)
// on the same folds.
TEST(ImagePipeline, SharedCharucoSetPredictsBetterThanOpenCvsPipeline) {
  const std::string path = AXZB_SHARED_DATA_DIR "/charuco_eye_to_hand/cal_data.yaml";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
  const StatusOr<ImageDataset> dataset = ReadImageDataset(path);
  ASSERT_TRUE(dataset.ok()) << dataset.check.message;
  const StatusOr<std::vector<cv::Mat>> images = LoadImages(dataset.value);
  ASSERT_TRUE(images.ok()) << images.check.message;
  ImagePipelineOptions o;
  o.holdout_folds = 2;
  const ImageCalibrationResult r = CalibrateImages(dataset.value, images.value, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.used_stations, 16);
  ASSERT_TRUE(r.holdout && r.holdout->ok());
  std::vector<StationObservation> stations(r.stations.size());
  for (size_t i = 0; i < stations.size(); ++i) {
    stations[i].base_from_flange = dataset.value.stations[i].base_from_flange;
    stations[i].observation = r.observations[i];
  }
  const FitFunction opencv = [&](const std::vector<int>& training) -> StatusOr<FittedCalibration> {
    const reference::OpenCvImageFit f = reference::OpenCvImagePipeline(
        dataset.value.setup, dataset.value.target, r.camera, r.camera.width, r.camera.height,
        stations, training);
    if (!f.ok) return Check::Fail(Status::kNoConvergence, f.message);
    return FittedCalibration{f.X, f.Z, f.camera};
  };
  CrossValidationOptions cv;
  cv.folds = 2;
  cv.seed = o.holdout_seed;
  const CrossValidationResult peer =
      CrossValidate(dataset.value.setup, dataset.value.target, stations, opencv, cv);
  ASSERT_TRUE(peer.ok()) << peer.message;
  EXPECT_LT(r.holdout->rms_px, peer.rms_px);
}
#endif

}  // namespace
}  // namespace axzb
