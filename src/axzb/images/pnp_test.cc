#include "axzb/images/pnp.h"

#include <cmath>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "axzb/core/so3.h"
#include "synthetic_views.h"

namespace axzb {
namespace {

using testing::SyntheticViews;
using testing::TestCamera;

Target Board() {
  Target t;
  t.type = TargetType::kChessboard;
  t.cols = 9;
  t.rows = 6;
  t.square = 25.0;
  return t;
}

TEST(PnP, RecoversThePoseFromExactPixels) {
  const Target target = Board();
  const CameraModel camera = TestCamera();
  for (const auto& view : SyntheticViews(target, camera, 10, 0.0, 11)) {
    const PnPResult r = EstimateCameraFromTarget(target, view.observation, camera);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_LT(RotationAngle(r.camera_from_target.rotation, view.camera_from_target.rotation), 1e-8);
    EXPECT_LT((r.camera_from_target.translation - view.camera_from_target.translation).norm(), 1e-6);
    EXPECT_LT(r.rms_px, 1e-6);
    EXPECT_GT(r.alternative_rms_px, r.rms_px);
    EXPECT_LT(OrthonormalityError(r.camera_from_target.rotation), 1e-12);
    EXPECT_NEAR(r.camera_from_target.rotation.determinant(), 1.0, 1e-12);
  }
}

TEST(PnP, NoisyPixelsGiveAPoseNearTheTruth) {
  const Target target = Board();
  const CameraModel camera = TestCamera();
  for (const auto& view : SyntheticViews(target, camera, 10, 0.3, 12)) {
    const PnPResult r = EstimateCameraFromTarget(target, view.observation, camera);
    ASSERT_TRUE(r.ok()) << r.message;
    // 54 points at 0.3 px from 450 mm: a few tenths of a degree, a few mm.
    EXPECT_LT(RotationAngle(r.camera_from_target.rotation, view.camera_from_target.rotation),
              0.5 * kRadPerDeg);
    EXPECT_LT((r.camera_from_target.translation - view.camera_from_target.translation).norm(), 3.0);
    EXPECT_GT(r.rms_px, 0.2);  // ~ sqrt(2) 0.3 minus the fitted degrees of freedom
    EXPECT_LT(r.rms_px, 0.6);
  }
}

TEST(PnP, PartialViewOfACharucoBoard) {
  Target t;
  t.type = TargetType::kCharuco;
  t.squares_x = 5;
  t.squares_y = 7;
  t.square = 0.036195;
  t.marker = 0.018256;
  const CameraModel camera = TestCamera();
  const Rigid3 truth = ViewOfTarget(t, 0.6, 0.4, 1.0, 0.2);
  const std::vector<Eigen::Vector3d> points = t.Points();
  TargetObservation o;
  for (int id : {0, 1, 5, 9, 14, 22}) {
    o.ids.push_back(id);
    o.pixels.push_back(ProjectPoints(camera, truth, {points[id]})[0]);
  }
  const PnPResult r = EstimateCameraFromTarget(t, o, camera);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(RotationAngle(r.camera_from_target.rotation, truth.rotation), 1e-7);
  EXPECT_LT((r.camera_from_target.translation - truth.translation).norm(), 1e-7);
}

TEST(PnP, RejectsTooFewCollinearAndBadObservations) {
  const Target target = Board();
  const CameraModel camera = TestCamera();
  const TargetObservation full = SyntheticViews(target, camera, 1, 0.0, 13)[0].observation;
  const auto first = [&](std::vector<int> ids) {
    TargetObservation o;
    for (int id : ids) {
      o.ids.push_back(id);
      o.pixels.push_back(full.pixels[id]);
    }
    return o;
  };
  PnPResult r = EstimateCameraFromTarget(target, first({0, 1, 2}), camera);
  EXPECT_EQ(r.status, Status::kTooFewPairs);
  EXPECT_NE(r.message.find("need at least 4"), std::string::npos) << r.message;
  r = EstimateCameraFromTarget(target, first({0, 1, 2, 3, 4, 5}), camera);  // one row
  EXPECT_EQ(r.status, Status::kDegenerate);
  EXPECT_NE(r.message.find("one line"), std::string::npos) << r.message;
  TargetObservation bad = full;
  bad.ids[0] = -1;
  EXPECT_EQ(EstimateCameraFromTarget(target, bad, camera).status, Status::kInvalidInput);
  CameraModel no_size = camera;
  no_size.width = 0;
  EXPECT_EQ(EstimateCameraFromTarget(target, full, no_size).status, Status::kInvalidInput);
}

TEST(PnP, ChoosesThePoseInFrontOfTheCamera) {
  // The pixels a target behind the camera (z < 0) would project to under a
  // pinhole without distortion. For a plane they are also those of the
  // pose in front with the first two rotation columns and the translation
  // negated; that pose, not the one behind, is the answer.
  const Target target = Board();
  CameraModel camera = TestCamera();
  camera.dist.clear();
  const Rigid3 front = ViewOfTarget(target, 450.0, 0.3, 0.5, 0.1);
  Rigid3 behind = front;
  behind.rotation.col(0) *= -1.0;
  behind.rotation.col(1) *= -1.0;
  behind.translation *= -1.0;
  const std::vector<Eigen::Vector3d> points = target.Points();
  TargetObservation o;
  for (size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3d p = behind * points[k];
    ASSERT_LT(p.z(), 0.0);
    o.ids.push_back(static_cast<int>(k));
    o.pixels.emplace_back(camera.K(0, 0) * p.x() / p.z() + camera.K(0, 2),
                          camera.K(1, 1) * p.y() / p.z() + camera.K(1, 2));
  }
  const PnPResult r = EstimateCameraFromTarget(target, o, camera);
  ASSERT_TRUE(r.ok()) << r.message;
  for (const Eigen::Vector3d& p : points) EXPECT_GT((r.camera_from_target * p).z(), 0.0);
  EXPECT_LT(RotationAngle(r.camera_from_target.rotation, front.rotation), 1e-8);
  EXPECT_LT(r.rms_px, 1e-6);
}

}  // namespace
}  // namespace axzb
