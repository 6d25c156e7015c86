// Never a confident wrong answer (issue 17): data sets whose stations do
// not determine X and Z, or whose pose-level start is far off, give an
// error naming what is not determined, or X and Z within their reported
// uncertainty of the truth.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "axzb/calibration/calibrate.h"
#include "axzb/core/so3.h"
#include "axzb/images/pipeline.h"
#include "axzb/images/pnp.h"
#include "axzb/images/synthetic.h"
#include "axzb/model/metrics.h"
#include "test_util.h"

namespace axzb {
namespace {

// The detections of a synthetic set's stations `half` and its data set.
struct ImageHalf {
  ImageDataset dataset;
  std::vector<Detection> detections;
};

ImageHalf TakeHalf(const SyntheticImages& data, const std::vector<int>& half, bool with_camera) {
  SyntheticImages sub = data;
  sub.stations.clear();
  ImageHalf h;
  for (int i : half) {
    sub.stations.push_back(data.stations[i]);
    Detection d;
    d.found = true;
    d.observation = data.stations[i].observation;
    h.detections.push_back(d);
  }
  h.dataset = SyntheticDataset(sub, with_camera);
  return h;
}

// `count` of the `n` stations, drawn from `rng`, ascending.
std::vector<int> RandomSubset(int n, int count, Rng& rng) {
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int i = n; i > 1; --i) std::swap(order[i - 1], order[static_cast<size_t>(rng.Uniform() * i)]);
  order.resize(count);
  std::sort(order.begin(), order.end());
  return order;
}

// The property of the issue: not ok with a message that names what is
// not determined, or every component of X and Z within 5 reported
// standard deviations of the truth. Returns whether the result was ok.
bool ExpectNoConfidentWrongAnswer(const ImageCalibrationResult& r, const SyntheticImages& truth,
                                  const std::string& where) {
  if (!r.ok()) {
    EXPECT_EQ(r.status, Status::kDegenerate) << where << ": " << r.message;
    EXPECT_NE(r.message.find("not determined"), std::string::npos) << where << ": " << r.message;
    EXPECT_TRUE(r.message.find(" of X ") != std::string::npos || r.message.find(" of Z ") != std::string::npos)
        << where << ": " << r.message;
    EXPECT_EQ(std::count(r.message.begin(), r.message.end(), '\n'), 0) << where;
    return false;
  }
  EXPECT_TRUE(r.uncertainty.has_value()) << where;
  if (!r.uncertainty) return true;
  const Eigen::Matrix<double, 12, 1> e = ErrorVector(r.X, r.Z, truth.X, truth.Z);
  for (int k = 0; k < 12; ++k) {
    const double sigma = std::sqrt(r.uncertainty->covariance(k, k));
    EXPECT_LE(std::abs(e(k)), 5.0 * sigma)
        << where << ": component " << k << " of (w_X, v_X, w_Z, v_Z) is off by " << e(k) << ", sigma " << sigma
        << " (camera " << CameraRefinementToString(r.camera_refinement) << ", start " << r.start_method << ")";
  }
  return true;
}

SyntheticImagesOptions Family(CameraSetup setup, int stations, uint64_t seed) {
  SyntheticImagesOptions o;
  o.setup = setup;
  o.stations = stations;
  o.seed = seed;
  o.noise_seed = seed;
  o.pixel_sigma = 0.2;
  return o;
}

// The property over random halves of sets with repeated orientations:
// 12 of 20 stations (60 %) sharing one to three flange orientations, both
// setups, the camera given or calibrated from the images.
TEST(PipelineTrust, RepeatedOrientationsNeverGiveAConfidentWrongAnswer) {
  int ok = 0, refused = 0;
  for (CameraSetup setup : {CameraSetup::kEyeInHand, CameraSetup::kEyeToHand}) {
    for (int groups = 1; groups <= testing::Problems(3, 2); ++groups) {
      SyntheticImagesOptions o = Family(setup, 20, 40 + groups);
      o.motion.shared_stations = 12;
      o.motion.shared_orientations = groups;
      const SyntheticImages data = MakeSyntheticImages(o);
      ASSERT_EQ(data.stations.size(), 20u);
      Rng rng(groups);
      for (int trial = 0; trial < testing::Problems(5, 2); ++trial) {
        const std::vector<int> half = RandomSubset(20, 10, rng);
        const bool with_camera = trial % 2 == 0;
        const ImageHalf h = TakeHalf(data, half, with_camera);
        const ImageCalibrationResult r = CalibrateDetections(h.dataset, h.detections, 640, 480);
        const std::string where = std::string(SetupToString(setup)) + ", " + std::to_string(groups) +
                                  " shared orientations, trial " + std::to_string(trial) +
                                  (with_camera ? ", camera given" : ", camera calibrated");
        (ExpectNoConfidentWrongAnswer(r, data, where) ? ok : refused)++;
      }
    }
  }
  // Both outcomes occur: most halves determine X and Z, some do not.
  EXPECT_GT(ok, 0);
  std::printf("repeated orientations: %d ok, %d refused\n", ok, refused);
}

// Every flange rotation about parallel axes, and pure translations: no
// half determines X and Z, every one says which part is not.
TEST(PipelineTrust, ParallelAxesAndPureTranslationsAreRefusedWithTheReason) {
  for (CameraSetup setup : {CameraSetup::kEyeInHand, CameraSetup::kEyeToHand}) {
    for (int kind = 0; kind < 2; ++kind) {
      SyntheticImagesOptions o = Family(setup, 16, 60 + kind);
      if (kind == 0) {
        o.motion.parallel_axes = true;
      } else {
        o.motion.shared_stations = 16;
        o.motion.shared_orientations = 1;
      }
      const SyntheticImages data = MakeSyntheticImages(o);
      ASSERT_EQ(data.stations.size(), 16u);
      Rng rng(7 + kind);
      for (int trial = 0; trial < testing::Problems(3, 1); ++trial) {
        const ImageHalf h = TakeHalf(data, RandomSubset(16, 8, rng), trial % 2 == 0);
        const ImageCalibrationResult r = CalibrateDetections(h.dataset, h.detections, 640, 480);
        const std::string where = std::string(SetupToString(setup)) +
                                  (kind == 0 ? ", parallel axes" : ", pure translations") + ", trial " +
                                  std::to_string(trial);
        EXPECT_FALSE(r.ok()) << where;
        ExpectNoConfidentWrongAnswer(r, data, where);
        const std::string reason = kind == 0 ? "about nearly one axis" : "1 distinct flange orientation";
        EXPECT_NE(r.message.find(reason), std::string::npos) << where << ": " << r.message;
      }
    }
  }
}

// The issue's set: a 9 x 6 chessboard of 200 mm squares seen from 3-8 m
// by a 1920 x 1080 camera of f = 1080 px without distortion, eye-in-hand,
// X = camera_from_flange without translation; 19 stations, the first 6 of
// one flange orientation.
SyntheticImagesOptions LargeBoardSet(uint64_t seed) {
  SyntheticImagesOptions o;
  o.setup = CameraSetup::kEyeInHand;
  o.stations = 19;
  o.seed = seed;
  o.noise_seed = seed;
  o.target.type = TargetType::kChessboard;
  o.target.cols = 9;
  o.target.rows = 6;
  o.target.square = 200.0;
  CameraModel camera;
  camera.K << 1080.0, 0.0, 960.0, 0.0, 1080.0, 540.0, 0.0, 0.0, 1.0;
  camera.width = 1920;
  camera.height = 1080;
  o.camera = camera;
  o.views.min_fill = 0.125;  // 8 m
  o.views.max_fill = 0.33;   // 3 m
  o.views.max_tilt_deg = 35.0;
  o.views.max_roll_deg = 30.0;
  o.pixel_sigma = 0.03;
  o.X = Rigid3(ExpSO3(Eigen::Vector3d(0.3, -0.2, 1.4)), Eigen::Vector3d::Zero());
  o.Z = Rigid3(ExpSO3(Eigen::Vector3d(2.4, 0.4, -0.3)), Eigen::Vector3d(-2500, 1200, 6000));
  o.motion.shared_stations = 6;
  o.motion.shared_orientations = 1;
  return o;
}

// Halves of the issue's set: the 6 stations of the shared orientation and
// 4 others, the camera calibrated from the images. They determine X and Z
// (5 distinct orientations): every half is calibrated, right within its
// uncertainty. A consensus of the shared stations and one other (motion
// about one axis) does not determine X and Z; the robust start must not
// keep it (calibration/robust.h), so on these halves it is a start, not a
// failure.
TEST(PipelineTrust, TheIssuesLargeBoardHalvesAreCalibrated) {
  SyntheticImagesOptions o = LargeBoardSet(5);
  o.pixel_sigma = 0.02;
  const SyntheticImages data = MakeSyntheticImages(o);
  ASSERT_EQ(data.stations.size(), 19u);
  Rng rng(5);
  int robust_starts = 0;
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<int> others;
    for (int i = 6; i < 19; ++i) others.push_back(i);
    for (size_t i = others.size(); i > 1; --i) {
      std::swap(others[i - 1], others[static_cast<size_t>(rng.Uniform() * i)]);
    }
    // Every half is drawn (the same sequence whatever is run); some run.
    const bool runs = testing::FullSize() ? trial <= 2 || trial >= 10 : trial == 0 || trial == 11;
    if (!runs) continue;
    std::vector<int> half = {0, 1, 2, 3, 4, 5};
    for (int k = 0; k < 4; ++k) half.push_back(others[k]);
    const ImageHalf h = TakeHalf(data, half, false);
    const ImageCalibrationResult r = CalibrateDetections(h.dataset, h.detections, 1920, 1080);
    const std::string where = "large board, trial " + std::to_string(trial);
    EXPECT_TRUE(r.ok()) << where << ": " << r.message;
    ExpectNoConfidentWrongAnswer(r, data, where);
    for (const PoseStart& s : r.starts) {
      if (s.method != "ml (robust)") continue;
      ++robust_starts;
      EXPECT_TRUE(s.ok) << where << ": " << s.message;
    }
  }
  EXPECT_EQ(robust_starts, testing::FullSize() ? 5 : 2) << "a robust start on every half";
}

// The issue's mechanism, reproduced on the refinement: a pose-level start
// that fits the stations of the shared orientation but is 2.6 km off along
// the direction they leave undetermined puts the other stations behind the
// camera. Left out for good (as before), the rest did not determine X, and
// the refinement ended "ok" with a tiny RMS and a wrong X. Now they come
// back once the estimate lets them, and a set that stays undetermined is
// an error naming the translation of X.
TEST(PipelineTrust, ABadStartDoesNotLeaveStationsOutForGood) {
  SyntheticImagesOptions o = LargeBoardSet(5);
  const SyntheticImages data = MakeSyntheticImages(o);
  // The 6 stations of one orientation, then 4 others.
  std::vector<StationObservation> stations(data.stations.begin(), data.stations.begin() + 10);
  // The start: the truth with t_X moved 2.6 km along the optical axis (X
  // is camera_from_flange: its translation is in the camera frame), and Z
  // moved so that the shared orientation's stations see the target exactly
  // where they do (camera_from_target = X inv(B) inv(Z)).
  const double shift = 2.6e6;
  const Rigid3 X0(data.X.rotation, data.X.translation + shift * Eigen::Vector3d::UnitZ());
  // X0 inv(B_0) inv(Z0) = X inv(B_0) inv(Z)  =>  inv(Z0) = B_0 inv(X0) X inv(B_0) inv(Z).
  const Rigid3& B0 = data.stations[0].base_from_flange;
  const Rigid3 Z0 = (B0 * X0.Inverse() * data.X * B0.Inverse() * data.Z.Inverse()).Inverse();
  RefineOptions options;
  const RefineResult r = RefineOnImages(o.setup, data.target, data.camera, stations, X0, Z0, options);
  if (r.ok()) {
    // Every station came back: a wrong answer no longer fits the images
    // (this start ends in a local minimum hundreds of pixels off, which the
    // pipeline's other starts beat).
    EXPECT_EQ(r.used_stations, 10);
    const TruthError e = CompareToTruth(r.X, r.Z, data.X, data.Z);
    EXPECT_FALSE(e.trans_err_x > 10.0 && r.rms_px < 1.0) << "a confident wrong answer";
  } else {
    EXPECT_NE(r.message.find("not determined"), std::string::npos) << r.message;
  }
}

}  // namespace
}  // namespace axzb
