#include "axzb/images/camera.h"

#include <gtest/gtest.h>

namespace axzb {
namespace {

CameraModel DistortedCamera(int width, int height, std::vector<double> dist) {
  CameraModel c;
  const double f = 0.8 * width;
  c.K << f, 0.0, 0.5 * width - 2.5, 0.0, 1.01 * f, 0.5 * height + 3.5, 0.0, 0.0, 1.0;
  c.width = width;
  c.height = height;
  c.dist = std::move(dist);
  return c;
}

TEST(UndistortPoints, InvertsProjectPointsForEveryCoefficientCount) {
  const std::vector<std::vector<double>> models = {
      {-0.25, 0.08, 0.001, -0.002},
      {-0.32, 0.14, 0.0008, -0.0006, -0.03},
      {-0.3, 0.1, 0.001, 0.001, -0.02, 0.05, -0.02, 0.01},
      {-0.3, 0.1, 0.001, 0.001, -0.02, 0.05, -0.02, 0.01, 0.002, -0.001, 0.001, 0.0005},
      {-0.3, 0.1, 0.001, 0.001, -0.02, 0.05, -0.02, 0.01, 0.002, -0.001, 0.001, 0.0005, 0.01,
       -0.02},
  };
  for (const std::vector<double>& dist : models) {
    const CameraModel camera = DistortedCamera(640, 480, dist);
    std::vector<Eigen::Vector2d> pixels;
    for (double v = -0.5; v <= 480.0; v += 37.3) {
      for (double u = -0.5; u <= 640.0; u += 41.7) pixels.emplace_back(u, v);
    }
    const std::vector<Eigen::Vector2d> rays = UndistortPoints(camera, pixels);
    ASSERT_EQ(rays.size(), pixels.size());
    std::vector<Eigen::Vector3d> points;
    for (const Eigen::Vector2d& r : rays) {
      ASSERT_TRUE(r.allFinite()) << dist.size() << " coefficients";
      points.emplace_back(r.x(), r.y(), 1.0);
    }
    const std::vector<Eigen::Vector2d> back = ProjectPoints(camera, Rigid3(), points);
    for (size_t i = 0; i < pixels.size(); ++i) {
      EXPECT_LT((back[i] - pixels[i]).norm(), 1e-7)
          << dist.size() << " coefficients, pixel " << pixels[i].transpose();
    }
  }
}

TEST(UndistortPoints, NoRayBeyondTheFoldOfTheDistortion) {
  // r_d = r (1 - 0.5 r^2) peaks at r_d = 0.544 (272 px from the centre at f = 500).
  CameraModel camera;
  camera.K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  camera.width = 640;
  camera.height = 480;
  camera.dist = {-0.5, 0.0, 0.0, 0.0};
  const std::vector<Eigen::Vector2d> rays =
      UndistortPoints(camera, {Eigen::Vector2d(320 + 200, 240), Eigen::Vector2d(320 + 300, 240)});
  EXPECT_TRUE(rays[0].allFinite());
  EXPECT_NEAR(
      ProjectPoints(camera, Rigid3(), {Eigen::Vector3d(rays[0].x(), rays[0].y(), 1.0)})[0].x(),
      520.0, 1e-7);
  EXPECT_FALSE(rays[1].allFinite());
}

}  // namespace
}  // namespace axzb
