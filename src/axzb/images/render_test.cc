#include "axzb/images/render.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "axzb/core/so3.h"  // kPi

namespace axzb {
namespace {

CameraModel Camera(int width, int height, std::vector<double> dist = {}) {
  CameraModel c;
  const double f = 0.8 * width;
  c.K << f, 0.0, 0.5 * width - 2.5, 0.0, 1.01 * f, 0.5 * height + 3.5, 0.0, 0.0, 1.0;
  c.width = width;
  c.height = height;
  c.dist = std::move(dist);
  return c;
}

// Strong barrel distortion: about 25 px at the image corners of 480 x 360.
const std::vector<double> kStrongDistortion = {-0.32, 0.14, 0.0008, -0.0006, -0.03};

Target Chessboard(int cols = 9, int rows = 6) {
  Target t;
  t.type = TargetType::kChessboard;
  t.cols = cols;
  t.rows = rows;
  t.square = 0.025;
  return t;
}

TEST(CameraRays, LatticeRaysProjectOntoPixelCentres) {
  const CameraModel camera = Camera(160, 120, kStrongDistortion);
  const CameraRays rays = ComputeCameraRays(camera);
  ASSERT_EQ(rays.normalized.rows, 122);
  ASSERT_EQ(rays.normalized.cols, 162);
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector2d> pixels;
  for (int r = 0; r < rays.normalized.rows; r += 11) {
    for (int c = 0; c < rays.normalized.cols; c += 13) {
      const cv::Vec2d n = rays.normalized.at<cv::Vec2d>(r, c);
      points.emplace_back(n[0], n[1], 1.0);
      pixels.emplace_back(c - 1.0, r - 1.0);
    }
  }
  const std::vector<Eigen::Vector2d> back = ProjectPoints(camera, Rigid3(), points);
  for (size_t i = 0; i < back.size(); ++i) EXPECT_LT((back[i] - pixels[i]).norm(), 1e-7);
  CameraModel bad = camera;
  bad.width = 0;
  EXPECT_TRUE(ComputeCameraRays(bad).normalized.empty());
}

// The geometry, checked with OpenCV's detector (not ours): at zero noise the
// corners found by findChessboardCorners + cornerSubPix land on
// ProjectPoints, without a bias, under strong distortion.
TEST(RenderTarget, ChessboardCornersLandOnProjectPoints) {
  const Target target = Chessboard();
  for (const bool distorted : {false, true}) {
    const CameraRays rays =
        ComputeCameraRays(Camera(480, 360, distorted ? kStrongDistortion : std::vector<double>{}));
    const std::vector<Rigid3> views = SampleViews(target, rays.camera, 5, 11);
    ASSERT_EQ(views.size(), 5u);
    RenderOptions options;
    options.blur_sigma_px = 0.7;  // cornerSubPix needs an edge wider than a pixel
    Eigen::Vector2d bias = Eigen::Vector2d::Zero();
    double sum2 = 0.0, max = 0.0;
    int n = 0;
    for (const Rigid3& view : views) {
      const StatusOr<RenderedTarget> r = RenderTarget(rays, target, view, options);
      ASSERT_TRUE(r.ok()) << r.check.message;
      ASSERT_EQ(r.value.truth.size(), 54u);
      std::vector<cv::Point2f> corners;
      ASSERT_TRUE(cv::findChessboardCorners(r.value.image, cv::Size(9, 6), corners));
      cv::cornerSubPix(
          r.value.image, corners, cv::Size(5, 5), cv::Size(-1, -1),
          cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-4));
      for (size_t k = 0; k < corners.size(); ++k) {
        const Eigen::Vector2d e =
            Eigen::Vector2d(corners[k].x, corners[k].y) - r.value.truth.pixels[k];
        bias += e;
        sum2 += e.squaredNorm();
        max = std::max(max, e.norm());
        ++n;
      }
    }
    bias /= n;
    EXPECT_LT(bias.norm(), 0.01) << "distorted " << distorted;
    EXPECT_LT(std::sqrt(sum2 / n), 0.06) << "distorted " << distorted;
    EXPECT_LT(max, 0.2) << "distorted " << distorted;
  }
}

// Every marker of a face-on ChArUco board decodes with its own id: the
// markers are drawn where, and the way round, OpenCV's board has them.
TEST(RenderTarget, CharucoMarkersDecode) {
  Target target;
  target.type = TargetType::kCharuco;
  target.squares_x = 5;
  target.squares_y = 7;
  target.square = 0.036;
  target.marker = 0.018;
  target.dictionary = "DICT_6X6_250";
  const CameraModel camera = Camera(480, 360);
  const StatusOr<RenderedTarget> r =
      RenderTarget(camera, target, ViewOfTarget(target, 0.45, 0.3, 1.0, 0.2), {});
  ASSERT_TRUE(r.ok()) << r.check.message;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(
      r.value.image, cv::aruco::getPredefinedDictionary(cv::aruco::DICT_6X6_250), corners, ids);
  std::sort(ids.begin(), ids.end());
  std::vector<int> expected(17);
  for (int i = 0; i < 17; ++i) expected[i] = i;
  EXPECT_EQ(ids, expected);
}

TEST(RenderTarget, LevelsQuietZoneAndBackground) {
  const Target target = Chessboard();
  const CameraModel camera = Camera(480, 360);
  const Rigid3 view = ViewOfTarget(target, 0.5, 0.0, 0.0, 0.0);
  RenderOptions options;
  const StatusOr<RenderedTarget> r = RenderTarget(camera, target, view, options);
  ASSERT_TRUE(r.ok()) << r.check.message;
  const auto grey_at = [&](double x, double y) {
    const Eigen::Vector2d p = ProjectPoints(camera, view, {Eigen::Vector3d(x, y, 0.0)})[0];
    return static_cast<int>(r.value.image.at<uchar>(static_cast<int>(std::lround(p.y())),
                                                    static_cast<int>(std::lround(p.x()))));
  };
  const double s = target.square;
  EXPECT_EQ(grey_at(-0.5 * s, -0.5 * s), 30);     // the square outside corner 0: black
  EXPECT_EQ(grey_at(0.5 * s, -0.5 * s), 220);     // its neighbour: white
  EXPECT_EQ(grey_at(8.5 * s, 5.5 * s), 220);      // outside the last corner: white (9 + 6 odd)
  EXPECT_EQ(grey_at(-1.5 * s, 2.0 * s), 220);     // quiet zone
  EXPECT_EQ(r.value.image.at<uchar>(2, 2), 128);  // background
  EXPECT_EQ(grey_at(-0.5 * s, 5.5 * s), 30);      // (0, rows): 0 + 6 even, black
}

TEST(RenderTarget, NoiseBlurJpegAndGradient) {
  const Target target = Chessboard();
  const CameraRays rays = ComputeCameraRays(Camera(320, 240));
  const Rigid3 view = ViewOfTarget(target, 0.45, 0.4, 0.5, 0.1);
  RenderOptions options;
  const cv::Mat clean = RenderTarget(rays, target, view, options).value.image;
  options.noise_sigma = 4.0;
  options.seed = 3;
  const cv::Mat noisy = RenderTarget(rays, target, view, options).value.image;
  EXPECT_EQ(cv::norm(noisy, RenderTarget(rays, target, view, options).value.image, cv::NORM_INF),
            0.0);
  options.seed = 4;
  EXPECT_GT(cv::norm(noisy, RenderTarget(rays, target, view, options).value.image, cv::NORM_INF),
            0.0);
  cv::Mat difference;
  cv::subtract(noisy, clean, difference, cv::noArray(), CV_64F);
  cv::Scalar mean, deviation;
  cv::meanStdDev(difference, mean, deviation);
  EXPECT_NEAR(deviation[0], 4.0, 0.2);  // rounding adds 1/12 grey^2
  EXPECT_NEAR(mean[0], 0.0, 0.1);

  options = RenderOptions();
  options.jpeg_quality = 60;
  const cv::Mat jpeg = RenderTarget(rays, target, view, options).value.image;
  const double mean_change = cv::norm(jpeg, clean, cv::NORM_L1) / clean.total();
  EXPECT_GT(mean_change, 0.1);
  EXPECT_LT(mean_change, 4.0);

  options = RenderOptions();
  options.blur_sigma_px = 2.0;
  const cv::Mat blurred = RenderTarget(rays, target, view, options).value.image;
  cv::Mat gx_clean, gx_blurred;
  cv::Sobel(clean, gx_clean, CV_32F, 1, 0);
  cv::Sobel(blurred, gx_blurred, CV_32F, 1, 0);
  double max_clean = 0.0, max_blurred = 0.0;
  cv::minMaxLoc(cv::abs(gx_clean), nullptr, &max_clean);
  cv::minMaxLoc(cv::abs(gx_blurred), nullptr, &max_blurred);
  EXPECT_LT(max_blurred, 0.5 * max_clean);

  options = RenderOptions();
  options.illumination_gradient = 0.4;
  const cv::Mat lit = RenderTarget(rays, target, view, options).value.image;
  EXPECT_NEAR(lit.at<uchar>(1, 0), std::lround(128 * 0.8), 1);
  EXPECT_NEAR(lit.at<uchar>(1, 319), std::lround(128 * 1.2), 1);
}

TEST(RenderTarget, SeenFromBehindTheBoardIsBlank) {
  const Target target = Chessboard();
  const CameraModel camera = Camera(320, 240);
  // Turned about the target's y axis by pi: the camera on the +z side.
  const Rigid3 view = ViewOfTarget(target, 0.5, kPi, 0.0, 0.0);
  const StatusOr<RenderedTarget> r = RenderTarget(camera, target, view, {});
  ASSERT_TRUE(r.ok());
  double min = 0.0, max = 0.0;
  cv::minMaxLoc(r.value.image, &min, &max);
  EXPECT_EQ(min, 128.0);
  EXPECT_EQ(max, 220.0);
}

TEST(RenderTarget, RejectsBadInput) {
  const CameraModel camera = Camera(160, 120);
  Target target = Chessboard();
  RenderOptions options;
  options.supersampling = 0;
  StatusOr<RenderedTarget> r = RenderTarget(camera, target, Rigid3(), options);
  EXPECT_EQ(r.check.status, Status::kInvalidOptions);
  EXPECT_NE(r.check.message.find("supersampling"), std::string::npos);
  options = RenderOptions();
  options.jpeg_quality = 101;
  EXPECT_FALSE(RenderTarget(camera, target, Rigid3(), options).ok());
  target.rows = 9;  // square chessboard
  r = RenderTarget(camera, target, Rigid3(), {});
  EXPECT_EQ(r.check.status, Status::kInvalidInput);
  EXPECT_NE(r.check.message.find("target"), std::string::npos);
  CameraRays rays = ComputeCameraRays(camera);
  rays.camera.width = 200;  // no longer the rays' camera
  EXPECT_FALSE(RenderTarget(rays, Chessboard(), Rigid3(), {}).ok());
}

TEST(Views, FaceOnViewAndSampledViews) {
  const Target target = Chessboard();
  const CameraModel camera = Camera(480, 360);
  const Rigid3 view = ViewOfTarget(target, 0.5, 0.0, 0.0, 0.0);
  const Eigen::Vector3d centre(4 * 0.025, 2.5 * 0.025, 0.0);
  EXPECT_LT(((view * centre) - Eigen::Vector3d(0, 0, 0.5)).norm(), 1e-12);
  EXPECT_LT((view.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  // Upside down: the target's x axis along -u.
  const Rigid3 turned = ViewOfTarget(target, 0.5, 0.0, 0.0, kPi);
  EXPECT_LT(((turned.rotation * Eigen::Vector3d::UnitX()) + Eigen::Vector3d::UnitX()).norm(),
            1e-12);
  // Tilted towards +x: the camera sits on the +x side of the normal.
  const Rigid3 tilted = ViewOfTarget(target, 0.5, 0.5, 0.0, 0.0);
  EXPECT_GT(tilted.Inverse().translation.x(), centre.x());
  EXPECT_LT(((tilted * centre) - Eigen::Vector3d(0, 0, 0.5)).norm(), 1e-12);

  ViewSamplingOptions options;
  options.margin_px = 15.0;
  const std::vector<Rigid3> a = SampleViews(target, camera, 8, 42, options);
  const std::vector<Rigid3> b = SampleViews(target, camera, 8, 42, options);
  ASSERT_EQ(a.size(), 8u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].ToMatrix(), b[i].ToMatrix());
    for (const Eigen::Vector2d& p : ProjectPoints(camera, a[i], target.Points())) {
      EXPECT_GE(p.x(), 15.0);
      EXPECT_GE(p.y(), 15.0);
      EXPECT_LE(p.x(), 480 - 16.0);
      EXPECT_LE(p.y(), 360 - 16.0);
    }
  }
  EXPECT_NE(SampleViews(target, camera, 1, 43, options)[0].ToMatrix(), a[0].ToMatrix());
  options.max_fill = 2.0;
  EXPECT_TRUE(SampleViews(target, camera, 3, 42, options).empty());
}

}  // namespace
}  // namespace axzb
