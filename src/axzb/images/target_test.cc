#include "axzb/images/target.h"

#include <gtest/gtest.h>
#include <opencv2/aruco/charuco.hpp>

#include "axzb/core/so3.h"
#include "axzb/images/camera.h"
#include "axzb/images/setup.h"

namespace axzb {
namespace {

TEST(Target, NamesRoundTrip) {
  for (TargetType t : {TargetType::kChessboard, TargetType::kCharuco, TargetType::kCircleGrid,
                       TargetType::kAsymmetricCircleGrid}) {
    EXPECT_EQ(StringToTargetType(TargetTypeToString(t)), t);
  }
  EXPECT_FALSE(StringToTargetType("checkerboard"));
}

TEST(Target, CharucoCornersAreOpenCvs) {
  Target t;
  t.type = TargetType::kCharuco;
  t.squares_x = 5;
  t.squares_y = 7;
  t.square = 0.036195;
  t.marker = 0.018256;
  t.dictionary = "DICT_6X6_250";
  std::string error;
  ASSERT_TRUE(t.IsValid(&error)) << error;
  const auto board = cv::aruco::CharucoBoard::create(
      5, 7, static_cast<float>(t.square), static_cast<float>(t.marker),
      cv::aruco::getPredefinedDictionary(*ArucoDictionaryId(t.dictionary)));
  const std::vector<Eigen::Vector3d> points = t.Points();
  ASSERT_EQ(points.size(), board->chessboardCorners.size());
  for (size_t k = 0; k < points.size(); ++k) {
    const cv::Point3f& c = board->chessboardCorners[k];
    EXPECT_NEAR(points[k].x(), c.x, 1e-7) << k;
    EXPECT_NEAR(points[k].y(), c.y, 1e-7) << k;
    EXPECT_EQ(c.z, 0.0f);
  }
}

TEST(Target, GridLayouts) {
  Target t;
  t.type = TargetType::kAsymmetricCircleGrid;
  t.cols = 4;
  t.rows = 3;
  t.square = 10.0;
  const std::vector<Eigen::Vector3d> p = t.Points();
  ASSERT_EQ(p.size(), 12u);
  EXPECT_EQ(p[1], Eigen::Vector3d(20.0, 0.0, 0.0));   // row 0, column 1
  EXPECT_EQ(p[4], Eigen::Vector3d(10.0, 10.0, 0.0));  // row 1 is offset by one square
  t.type = TargetType::kChessboard;
  t.cols = 6;
  t.rows = 5;
  EXPECT_EQ(t.Points()[7], Eigen::Vector3d(10.0, 10.0, 0.0));
}

TEST(Target, RejectsBadSpecifications) {
  std::string error;
  Target t;
  t.cols = 6;
  t.rows = 5;
  t.square = 0.0;
  EXPECT_FALSE(t.IsValid(&error));
  t.square = 1.0;
  t.rows = 6;
  EXPECT_FALSE(t.IsValid(&error));  // square board: ambiguous orientation
  t.type = TargetType::kCharuco;
  t.squares_x = 30;
  t.squares_y = 30;
  t.marker = 0.5;
  t.dictionary = "DICT_4X4_50";
  EXPECT_FALSE(t.IsValid(&error));
  EXPECT_NE(error.find("markers"), std::string::npos) << error;
  t.dictionary = "DICT_NOPE";
  EXPECT_FALSE(t.IsValid(&error));
}

TEST(CameraSetup, CameraFromTargetSatisfiesTheEquation) {
  const Rigid3 X(ExpSO3(Eigen::Vector3d(0.1, -0.4, 2.0)), Eigen::Vector3d(10, 20, 30));
  const Rigid3 Z(ExpSO3(Eigen::Vector3d(-1.0, 0.3, 0.2)), Eigen::Vector3d(500, -200, 100));
  const Rigid3 B(ExpSO3(Eigen::Vector3d(0.7, 0.7, -0.1)), Eigen::Vector3d(300, 100, 600));
  for (CameraSetup s : {CameraSetup::kEyeInHand, CameraSetup::kEyeToHand}) {
    const Rigid3 A = PoseA(s, CameraFromTarget(s, X, Z, B));
    const Rigid3 lhs = A * X, rhs = Z * B;
    EXPECT_LT((lhs.ToMatrix() - rhs.ToMatrix()).norm(), 1e-9) << SetupToString(s);
    EXPECT_EQ(StringToSetup(SetupToString(s)), s);
  }
}

TEST(Camera, ValidatesAndProjectsLikeAPinhole) {
  CameraModel c;
  c.K << 500, 0, 320, 0, 510, 240, 0, 0, 1;
  c.width = 640;
  c.height = 480;
  std::string error;
  EXPECT_TRUE(c.IsValid(&error)) << error;
  const std::vector<Eigen::Vector2d> u =
      ProjectPoints(c, Rigid3(), {Eigen::Vector3d(0.1, -0.2, 2.0)});
  ASSERT_EQ(u.size(), 1u);
  EXPECT_NEAR(u[0].x(), 320 + 500 * 0.05, 1e-9);
  EXPECT_NEAR(u[0].y(), 240 - 510 * 0.1, 1e-9);
  c.dist = {0.1, 0.0, 0.0};
  EXPECT_FALSE(c.IsValid(&error));
  c.dist.clear();
  c.K(0, 1) = 1.0;
  EXPECT_FALSE(c.IsValid(&error));
}

}  // namespace
}  // namespace axzb
