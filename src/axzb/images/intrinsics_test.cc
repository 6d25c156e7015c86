#include "axzb/images/intrinsics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "axzb/core/so3.h"
#include "synthetic_views.h"

namespace axzb {
namespace {

using testing::Observations;
using testing::SyntheticViews;
using testing::TestCamera;

Target IntrinsicsChessboard() {
  Target t;
  t.type = TargetType::kChessboard;
  t.cols = 9;
  t.rows = 6;
  t.square = 25.0;  // mm
  return t;
}

// Each estimated parameter minus the truth, over its reported standard
// deviation: fx fy cx cy k1 k2 p1 p2 k3.
std::vector<double> NormalisedErrors(const IntrinsicsResult& r, const CameraModel& truth) {
  std::vector<double> z = {
      (r.camera.K(0, 0) - truth.K(0, 0)) / r.std_fx_px, (r.camera.K(1, 1) - truth.K(1, 1)) / r.std_fy_px,
      (r.camera.K(0, 2) - truth.K(0, 2)) / r.std_cx_px, (r.camera.K(1, 2) - truth.K(1, 2)) / r.std_cy_px};
  for (size_t j = 0; j < truth.dist.size(); ++j) {
    z.push_back((r.camera.dist[j] - truth.dist[j]) / r.std_dist[j]);
  }
  return z;
}

TEST(Intrinsics, RecoversTheCameraWithinItsReportedStandardDeviations) {
  const Target target = IntrinsicsChessboard();
  const CameraModel truth = TestCamera();
  // Over several seeds, each error within 4 reported sigmas, and the sigmas
  // honest on average: the RMS of the normalised errors near 1 (0.88 here
  // for 12 seeds, 0.99 for 120). OpenCV's own deviations, sqrt(2) too
  // large, would give about 0.62 and fail the lower bound.
  double sum_sq = 0.0;
  int count = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    const auto views = SyntheticViews(target, truth, 15, 0.3, seed);
    const IntrinsicsResult r = CalibrateIntrinsics(target, Observations(views), truth.width,
                                                   truth.height);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_FALSE(r.higher_order_fixed);
    ASSERT_EQ(r.camera.dist.size(), 5u);
    // OpenCV's RMS is of |u - u_hat| (both axes): sqrt(2) x 0.3 px.
    EXPECT_NEAR(r.rms_px, 0.3 * std::sqrt(2.0), 0.05);
    ASSERT_EQ(r.view_rms_px.size(), views.size());
    for (double z : NormalisedErrors(r, truth)) {
      EXPECT_LT(std::abs(z), 4.0) << "seed " << seed;
      sum_sq += z * z;
      ++count;
    }
  }
  const double rms_z = std::sqrt(sum_sq / count);
  EXPECT_GT(rms_z, 0.7);
  EXPECT_LT(rms_z, 1.35);
}

TEST(Intrinsics, NoiseFreeViewsGiveTheCameraAndThePoses) {
  const Target target = IntrinsicsChessboard();
  const CameraModel truth = TestCamera();
  const auto views = SyntheticViews(target, truth, 12, 0.0, 3);
  const IntrinsicsResult r =
      CalibrateIntrinsics(target, Observations(views), truth.width, truth.height);
  ASSERT_TRUE(r.ok()) << r.message;
  // calibrateCamera works on float points: 1e-4 px is its rounding.
  EXPECT_LT(r.rms_px, 1e-3);
  EXPECT_LT((r.camera.K - truth.K).cwiseAbs().maxCoeff(), 0.05);
  for (size_t j = 0; j < truth.dist.size(); ++j) EXPECT_NEAR(r.camera.dist[j], truth.dist[j], 1e-4);
  EXPECT_EQ(r.camera.width, truth.width);
  EXPECT_EQ(r.camera.height, truth.height);
  EXPECT_EQ(r.num_points, 12 * target.NumPoints());
  ASSERT_EQ(r.camera_from_target.size(), views.size());
  for (size_t i = 0; i < views.size(); ++i) {
    EXPECT_LT(RotationAngle(r.camera_from_target[i].rotation, views[i].camera_from_target.rotation),
              1e-5);
    EXPECT_LT((r.camera_from_target[i].translation - views[i].camera_from_target.translation).norm(),
              0.01);
  }
}

TEST(Intrinsics, FewViewsHoldK3AtZero) {
  const Target target = IntrinsicsChessboard();
  const CameraModel truth = TestCamera();
  const auto views = SyntheticViews(target, truth, 5, 0.2, 4);
  const IntrinsicsResult r =
      CalibrateIntrinsics(target, Observations(views), truth.width, truth.height);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.higher_order_fixed);
  ASSERT_EQ(r.camera.dist.size(), 5u);
  EXPECT_EQ(r.camera.dist[4], 0.0);
  EXPECT_EQ(r.std_dist[4], 0.0);
  EXPECT_GT(r.std_dist[0], 0.0);
  IntrinsicsOptions off;
  off.min_views_for_higher_order = 0;
  const IntrinsicsResult free_k3 =
      CalibrateIntrinsics(target, Observations(views), truth.width, truth.height, off);
  ASSERT_TRUE(free_k3.ok()) << free_k3.message;
  EXPECT_FALSE(free_k3.higher_order_fixed);
  EXPECT_NE(free_k3.camera.dist[4], 0.0);
}

TEST(Intrinsics, OptionsMapOntoOpenCvsFlags) {
  const Target target = IntrinsicsChessboard();
  const CameraModel truth = TestCamera();
  const std::vector<TargetObservation> views =
      Observations(SyntheticViews(target, truth, 12, 0.2, 5));
  IntrinsicsOptions o;
  o.fix_aspect_ratio = true;
  o.zero_tangent = true;
  o.fix_principal_point = true;
  IntrinsicsResult r = CalibrateIntrinsics(target, views, truth.width, truth.height, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.camera.K(0, 0), r.camera.K(1, 1));
  EXPECT_EQ(r.camera.dist[2], 0.0);
  EXPECT_EQ(r.camera.dist[3], 0.0);
  EXPECT_EQ(r.std_cx_px, 0.0);
  EXPECT_NEAR(r.camera.K(0, 2), 0.5 * truth.width, 0.5 + 1e-9);  // OpenCV's start, the centre
  EXPECT_NEAR(r.camera.K(1, 2), 0.5 * truth.height, 0.5 + 1e-9);
  for (int n : {0, 4, 8, 12, 14}) {
    IntrinsicsOptions m;
    m.num_distortion = n;
    r = CalibrateIntrinsics(target, views, truth.width, truth.height, m);
    ASSERT_TRUE(r.ok()) << n << ": " << r.message;
    EXPECT_EQ(r.camera.dist.size(), static_cast<size_t>(n));
    EXPECT_EQ(r.std_dist.size(), static_cast<size_t>(n));
    std::string error;
    EXPECT_TRUE(r.camera.IsValid(&error)) << error;
  }
}

TEST(Intrinsics, PartialViewsOfACharucoBoard) {
  Target t;
  t.type = TargetType::kCharuco;
  t.squares_x = 8;
  t.squares_y = 6;
  t.square = 30.0;
  t.marker = 22.0;
  const CameraModel truth = TestCamera();
  std::vector<TargetObservation> views =
      Observations(SyntheticViews(t, truth, 12, 0.2, 6));
  for (size_t i = 0; i < views.size(); ++i) {  // drop every third corner of every other view
    if (i % 2) continue;
    TargetObservation partial;
    for (size_t k = 0; k < views[i].size(); ++k) {
      if ((k + i) % 3 == 0) continue;
      partial.ids.push_back(views[i].ids[k]);
      partial.pixels.push_back(views[i].pixels[k]);
    }
    views[i] = partial;
  }
  const IntrinsicsResult r = CalibrateIntrinsics(t, views, truth.width, truth.height);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.camera.K(0, 0), truth.K(0, 0), 5 * r.std_fx_px + 1e-6);
  EXPECT_NEAR(r.camera.K(1, 2), truth.K(1, 2), 5 * r.std_cy_px + 1e-6);
}

TEST(Intrinsics, RejectsBadInputWithAClearStatus) {
  const Target target = IntrinsicsChessboard();
  const CameraModel truth = TestCamera();
  std::vector<TargetObservation> views =
      Observations(SyntheticViews(target, truth, 4, 0.2, 7));
  const auto run = [&](const std::vector<TargetObservation>& v, int w = 640, int h = 480,
                       const IntrinsicsOptions& o = {}) {
    const IntrinsicsResult r = CalibrateIntrinsics(target, v, w, h, o);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.message.find('\n'), std::string::npos);
    return r;
  };
  IntrinsicsResult r = run({views[0], views[1]});
  EXPECT_EQ(r.status, Status::kTooFewPairs);
  EXPECT_NE(r.message.find("at least 3 views"), std::string::npos) << r.message;

  std::vector<TargetObservation> few = views;
  few[1].ids.resize(5);
  few[1].pixels.resize(5);
  r = run(few);
  EXPECT_EQ(r.status, Status::kTooFewPairs);
  EXPECT_NE(r.message.find("views[1]: 5 points, need at least 6"), std::string::npos) << r.message;

  std::vector<TargetObservation> bad = views;
  bad[2].ids[3] = 999;
  r = run(bad);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("views[2]: ids[3] = 999"), std::string::npos) << r.message;
  bad = views;
  bad[0].pixels[0].x() = std::nan("");
  EXPECT_NE(run(bad).message.find("views[0]: pixels[0] is not finite"), std::string::npos);
  bad = views;
  bad[3].pixels.pop_back();
  EXPECT_EQ(run(bad).status, Status::kInvalidInput);

  EXPECT_EQ(run(views, 0, 480).status, Status::kInvalidInput);
  IntrinsicsOptions o;
  o.num_distortion = 3;
  EXPECT_EQ(run(views, 640, 480, o).status, Status::kInvalidOptions);
  Target invalid = target;
  invalid.square = -1.0;
  EXPECT_FALSE(CalibrateIntrinsics(invalid, views, 640, 480).ok());
}

}  // namespace
}  // namespace axzb
