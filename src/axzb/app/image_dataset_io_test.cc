#include "axzb/app/image_dataset_io.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "axzb/app/image_files.h"
#include "axzb/app/image_manifest.h"
#include "axzb/app/industrial_calibration.h"
#include "axzb/app/rwhec.h"
#include "axzb/core/so3.h"

namespace axzb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* const kSharedCalData = AXZB_SHARED_DATA_DIR "/charuco_eye_to_hand/cal_data.yaml";

// A fresh directory per test, removed afterwards.
class DatasetIo : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("axzb_dataset_io_" + std::to_string(getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& relative) const { return (dir_ / relative).string(); }

  std::string Write(const std::string& relative, const std::string& text) const {
    const fs::path p = dir_ / relative;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  std::string WriteImage(const std::string& relative, int width, int height,
                         int type = CV_8UC1) const {
    const fs::path p = dir_ / relative;
    fs::create_directories(p.parent_path());
    cv::Mat image(height, width, type, cv::Scalar::all(90));
    EXPECT_TRUE(cv::imwrite(p.string(), image));
    return p.string();
  }

  fs::path dir_;
};

json RobotJson(const Rigid3& t) {
  json rows = json::array();
  const Eigen::Matrix4d m = t.ToMatrix();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

Rigid3 Pose(int i) {
  return Rigid3(ExpSO3(Eigen::Vector3d(0.3 + 0.1 * i, -0.2 * i, 0.5)),
                Eigen::Vector3d(100.0 * i, 20.0, 300.0 - i));
}

json Manifest(int stations = 3) {
  json doc;
  doc["setup"] = "eye-in-hand";
  doc["target"] = {{"type", "chessboard"}, {"cols", 6}, {"rows", 5}, {"square", 12.65}};
  doc["stations"] = json::array();
  for (int i = 0; i < stations; ++i) {
    doc["stations"].push_back(
        {{"image", "images/" + std::to_string(i) + ".png"}, {"robot", RobotJson(Pose(i))}});
  }
  return doc;
}

double PoseDistance(const Rigid3& a, const Rigid3& b) {
  return RotationAngle(a.rotation, b.rotation) + (a.translation - b.translation).norm();
}

// A failed read: one line, containing every one of `parts`.
template <typename T>
::testing::AssertionResult FailsWith(const StatusOr<T>& r, std::vector<std::string> parts) {
  if (r.ok()) return ::testing::AssertionFailure() << "read succeeded";
  const std::string& m = r.check.message;
  if (m.empty() || m.find('\n') != std::string::npos) {
    return ::testing::AssertionFailure() << "not a one-line message: " << m;
  }
  for (const std::string& p : parts) {
    if (m.find(p) == std::string::npos) {
      return ::testing::AssertionFailure() << "'" << p << "' not in: " << m;
    }
  }
  return ::testing::AssertionSuccess() << m;
}

// ------------------------------------------------------------ formats ---

TEST_F(DatasetIo, DetectsTheFormatFromThePath) {
  EXPECT_EQ(DetectImageDatasetFormat(dir_.string()), ImageDatasetFormat::kRwhec);
  EXPECT_EQ(DetectImageDatasetFormat("a/cal_data.yaml"), ImageDatasetFormat::kIndustrialCalibration);
  EXPECT_EQ(DetectImageDatasetFormat("a/cal_data.YML"), ImageDatasetFormat::kIndustrialCalibration);
  EXPECT_EQ(DetectImageDatasetFormat("a/manifest.json"), ImageDatasetFormat::kManifestJson);
  EXPECT_EQ(DetectImageDatasetFormat("manifest"), ImageDatasetFormat::kManifestJson);
  EXPECT_STREQ(ImageDatasetFormatToString(ImageDatasetFormat::kRwhec), "rwhec");
}

TEST(SharedDataSet, IndustrialCalibrationCharucoEyeToHand) {
  if (!fs::exists(kSharedCalData)) GTEST_SKIP() << kSharedCalData << " is absent";
  const StatusOr<ImageDataset> r = ReadImageDataset(kSharedCalData);
  ASSERT_TRUE(r.ok()) << r.check.message;
  const ImageDataset& d = r.value;
  EXPECT_EQ(d.setup, CameraSetup::kEyeToHand);
  EXPECT_EQ(d.target.type, TargetType::kCharuco);
  EXPECT_EQ(d.target.squares_x, 5);  // their cols
  EXPECT_EQ(d.target.squares_y, 7);  // their rows
  EXPECT_EQ(d.target.square, 0.036195);
  EXPECT_EQ(d.target.marker, 0.018256);
  EXPECT_EQ(d.target.dictionary, "DICT_6X6_250");
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->K(0, 0), 1352.02747);
  EXPECT_EQ(d.camera->K(1, 1), 1356.14287);
  EXPECT_EQ(d.camera->K(0, 2), 789.67065);
  EXPECT_EQ(d.camera->K(1, 2), 627.2995);
  EXPECT_TRUE(d.camera->dist.empty());
  EXPECT_EQ(d.camera->width, 0);  // not in their file
  ASSERT_TRUE(d.homography_threshold_px.has_value());
  EXPECT_EQ(*d.homography_threshold_px, 2.0);
  ASSERT_EQ(d.stations.size(), 16u);
  for (size_t i = 0; i < d.stations.size(); ++i) {
    EXPECT_EQ(d.stations[i].image, "images/" + std::to_string(i) + ".png");
    EXPECT_TRUE(fs::exists(d.stations[i].path)) << d.stations[i].path;
  }
  // poses/0.yaml, base_from_flange in metres, as the README reads it.
  const Rigid3& b0 = d.stations[0].base_from_flange;
  EXPECT_NEAR((b0.translation - Eigen::Vector3d(0.113074204220918, 0.5892802789268905,
                                                0.652673790716681)).norm(), 0.0, 1e-15);
  const Eigen::Quaterniond q(0.2389701531981282, -0.518597252130659, 0.815637690808429,
                             0.09319502827772819);
  EXPECT_LT(RotationAngle(b0.rotation, q.normalized().toRotationMatrix()), 1e-12);
  EXPECT_LT(OrthonormalityError(b0.rotation), 1e-12);

  const StatusOr<std::vector<cv::Mat>> images = LoadImages(d);
  ASSERT_TRUE(images.ok()) << images.check.message;
  ASSERT_EQ(images.value.size(), 16u);
  const StatusOr<CameraModel> camera = CameraWithImageSize(*d.camera, images.value);
  ASSERT_TRUE(camera.ok()) << camera.check.message;
  EXPECT_EQ(camera.value.width, 1600);
  EXPECT_EQ(camera.value.height, 1200);
  std::string error;
  EXPECT_TRUE(camera.value.IsValid(&error)) << error;
}

TEST_F(DatasetIo, ManifestWithEveryTargetTypeAndBothSetups) {
  const std::vector<json> targets = {
      {{"type", "chessboard"}, {"cols", 6}, {"rows", 5}, {"square", 12.65}},
      {{"type", "charuco"}, {"squares_x", 5}, {"squares_y", 7}, {"square", 36.0},
       {"marker", 18.0}, {"dictionary", "DICT_5X5_100"}},
      {{"type", "charuco"}, {"squares_x", 5}, {"squares_y", 7}, {"square", 36.0},
       {"marker", 18.0}, {"dictionary", 10}},
      {{"type", "circles"}, {"cols", 4}, {"rows", 11}, {"square", 20.0}},
      {{"type", "acircles"}, {"cols", 4}, {"rows", 11}, {"square", 10.0}},
  };
  for (const std::string setup : {"eye-in-hand", "eye-to-hand"}) {
    for (const json& target : targets) {
      json doc = Manifest();
      doc["setup"] = setup;
      doc["target"] = target;
      doc["units"] = "mm";
      doc["truth"] = {{"X", RobotJson(Pose(7))}};
      const std::string path = Write("m.json", doc.dump());
      const StatusOr<ImageDataset> r = ReadImageDataset(path);
      ASSERT_TRUE(r.ok()) << r.check.message;
      EXPECT_EQ(r.value.setup, *StringToSetup(setup));
      EXPECT_EQ(TargetTypeToString(r.value.target.type), target["type"].get<std::string>());
      EXPECT_FALSE(r.value.camera.has_value());
      ASSERT_EQ(r.value.stations.size(), 3u);
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(r.value.stations[i].image, "images/" + std::to_string(i) + ".png");
        EXPECT_EQ(r.value.stations[i].path, Path("images/" + std::to_string(i) + ".png"));
        EXPECT_LT(PoseDistance(r.value.stations[i].base_from_flange, Pose(i)), 1e-12);
      }
    }
  }
  json doc = Manifest();
  doc["target"] = targets[2];
  EXPECT_EQ(ParseImageManifestJson(doc.dump(), "").value.target.dictionary, "DICT_6X6_250");
  doc["target"] = targets[4];
  const Target t = ParseImageManifestJson(doc.dump(), "").value.target;
  EXPECT_EQ(t.cols, 4);
  EXPECT_EQ(t.rows, 11);
  EXPECT_EQ(t.square, 10.0);
}

TEST_F(DatasetIo, ManifestCameraRobotConventionAndPaths) {
  json doc = Manifest();
  doc["camera"] = {{"K", {{800.0, 0.0, 320.0}, {0.0, 790.0, 240.0}, {0.0, 0.0, 1.0}}},
                   {"dist", {-0.1, 0.01, 0.0, 0.0, 0.0}},
                   {"image_size", {640, 480}}};
  doc["stations"][1]["image"] = "/abs/elsewhere.png";
  StatusOr<ImageDataset> r = ParseImageManifestJson(doc.dump(), "/data/set", "m.json");
  ASSERT_TRUE(r.ok()) << r.check.message;
  ASSERT_TRUE(r.value.camera.has_value());
  EXPECT_EQ(r.value.camera->K(1, 1), 790.0);
  EXPECT_EQ(r.value.camera->dist.size(), 5u);
  EXPECT_EQ(r.value.camera->width, 640);
  EXPECT_EQ(r.value.stations[0].path, "/data/set/images/0.png");
  EXPECT_EQ(r.value.stations[1].path, "/abs/elsewhere.png");

  doc["camera"].erase("image_size");
  r = ParseImageManifestJson(doc.dump(), "");
  ASSERT_TRUE(r.ok()) << r.check.message;
  EXPECT_EQ(r.value.camera->width, 0);
  EXPECT_EQ(r.value.stations[0].path, "images/0.png");

  // flange_from_base: every robot matrix is the inverse of the flange pose.
  json inverse = Manifest();
  inverse["robot_convention"] = "flange_from_base";
  for (int i = 0; i < 3; ++i) inverse["stations"][i]["robot"] = RobotJson(Pose(i).Inverse());
  r = ParseImageManifestJson(inverse.dump(), "");
  ASSERT_TRUE(r.ok()) << r.check.message;
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(PoseDistance(r.value.stations[i].base_from_flange, Pose(i)), 1e-12);
  }
  inverse["robot_convention"] = "base_from_flange";
  r = ParseImageManifestJson(inverse.dump(), "");
  ASSERT_TRUE(r.ok());
  EXPECT_LT(PoseDistance(r.value.stations[1].base_from_flange, Pose(1).Inverse()), 1e-12);
  inverse["robot_convention"] = "tool0";
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(inverse.dump(), "", "m.json"),
                        {"m.json: robot_convention 'tool0' is not supported (known: base_from_flange, flange_from_base)"}));

  // Rotations printed with few digits are accepted and snapped onto SO(3).
  json rounded = Manifest(1);
  for (auto& row : rounded["stations"][0]["robot"]) {
    for (auto& v : row) v = std::round(v.get<double>() * 1e4) / 1e4;
  }
  r = ParseImageManifestJson(rounded.dump(), "");
  ASSERT_TRUE(r.ok()) << r.check.message;
  EXPECT_LT(OrthonormalityError(r.value.stations[0].base_from_flange.rotation), 1e-12);
}

TEST_F(DatasetIo, IndustrialCalibrationFormatInATempDir) {
  const std::string pose0 = "x: 0.1\ny: 0.2\nz: 0.3\nqx: 0\nqy: 0\nqz: 0.7071067811865476\nqw: 0.7071067811865476\n";
  Write("poses/0.yaml", pose0);
  Write("poses/1.yaml", "{x: 1, y: 2, z: 3, qx: 0, qy: 0, qz: 0, qw: 1}");
  const std::string cal = R"(data:
  - {image: images/a.png, pose: poses/0.yaml}
  - pose: poses/1.yaml
    image: images/b.png
target_finder:
  type: industrial_calibration::ModifiedCircleGridTargetFinderPlugin
  rows: 10
  cols: 9
  spacing: 0.0254
  circle_detector_params: {minThreshold: 20}
static_camera: false
)";
  const StatusOr<ImageDataset> r = ReadImageDataset(Write("cal.yml", cal));
  ASSERT_TRUE(r.ok()) << r.check.message;
  EXPECT_EQ(r.value.setup, CameraSetup::kEyeInHand);
  EXPECT_EQ(r.value.target.type, TargetType::kCircleGrid);
  EXPECT_EQ(r.value.target.cols, 9);
  EXPECT_EQ(r.value.target.rows, 10);
  EXPECT_EQ(r.value.target.square, 0.0254);
  EXPECT_FALSE(r.value.camera.has_value());
  EXPECT_FALSE(r.value.homography_threshold_px.has_value());
  ASSERT_EQ(r.value.stations.size(), 2u);
  EXPECT_EQ(r.value.stations[1].path, Path("images/b.png"));
  const Rigid3 expected(ExpSO3(Eigen::Vector3d(0.0, 0.0, kPi / 2)), Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_LT(PoseDistance(r.value.stations[0].base_from_flange, expected), 1e-12);
}

TEST_F(DatasetIo, IndustrialCalibrationErrorsNameTheFileAndKey) {
  const std::string good_pose = "{x: 1, y: 2, z: 3, qx: 0, qy: 0, qz: 0, qw: 1}";
  const auto read_pose = [&](const std::string&) {
    return StatusOr<std::string>(std::string(good_pose));
  };
  const std::string finder =
      "target_finder: {type: CharucoGridTargetFinder, rows: 7, cols: 5, chessboard_dim: 0.036, "
      "aruco_marker_dim: 0.018, dictionary: 10}\n";
  const std::string data = "data: [{image: i.png, pose: p.yaml}]\n";
  const auto parse = [&](const std::string& text) {
    return ParseIndustrialCalibrationYaml(text, "", "cal_data.yaml", read_pose);
  };
  ASSERT_TRUE(parse(data + finder + "static_camera: true\n").ok());
  EXPECT_TRUE(FailsWith(parse(data + finder), {"cal_data.yaml", "missing key 'static_camera'"}));
  EXPECT_TRUE(FailsWith(parse(data + finder + "static_camera: maybe\n"),
                        {"cal_data.yaml: static_camera: must be true or false"}));
  EXPECT_TRUE(FailsWith(
      parse(data + "static_camera: true\ntarget_finder: {type: Foo}\n"),
      {"cal_data.yaml: target_finder.type 'Foo' is not supported (known: CharucoGridTargetFinder"}));
  EXPECT_TRUE(FailsWith(parse(data + "static_camera: true\ntarget_finder: {type: ArucoGridTargetFinder}\n"),
                        {"'ArucoGridTargetFinder' is not supported"}));
  std::string bad_dictionary = finder;
  bad_dictionary.replace(bad_dictionary.find("dictionary: 10"), 14, "dictionary: 99");
  EXPECT_TRUE(FailsWith(parse(data + bad_dictionary + "static_camera: true\n"),
                        {"target_finder.dictionary: '99' is not one of OpenCV's"}));
  std::string no_rows = finder;
  no_rows.replace(no_rows.find("rows: 7, "), 9, "");
  EXPECT_TRUE(FailsWith(parse(data + no_rows + "static_camera: true\n"),
                        {"cal_data.yaml: target_finder: missing key 'rows'"}));
  EXPECT_TRUE(FailsWith(parse(finder + "static_camera: true\n"), {"missing key 'data'"}));
  EXPECT_TRUE(FailsWith(parse("data: [{image: i.png}]\n" + finder + "static_camera: true\n"),
                        {"cal_data.yaml: data[0]: missing key 'pose'"}));
  EXPECT_TRUE(FailsWith(parse(data + finder + "static_camera: true\nintrinsics: {fx: 1, fy: -2, cx: 0, cy: 0}\n"),
                        {"cal_data.yaml: intrinsics: camera: K: fx and fy must be > 0"}));
  EXPECT_TRUE(FailsWith(parse(data + finder + "static_camera: true\nhomography_threshold: -1\n"),
                        {"homography_threshold: must be > 0"}));
  EXPECT_TRUE(FailsWith(parse("data: [\n"), {"cal_data.yaml: malformed YAML"}));
  EXPECT_TRUE(FailsWith(parse("- 1\n- 2\n"), {"cal_data.yaml: the top level must be a map"}));

  // Pose files: the file, the key, the station.
  const auto pose = [](const std::string& text) {
    return ParseIndustrialCalibrationPose(text, "poses/7.yaml");
  };
  EXPECT_TRUE(FailsWith(pose("{x: 1, y: 2, z: 3, qx: 0, qy: 0, qz: 0}"),
                        {"poses/7.yaml: missing key 'qw'"}));
  EXPECT_TRUE(FailsWith(pose("{x: 1, y: a, z: 3, qx: 0, qy: 0, qz: 0, qw: 1}"),
                        {"poses/7.yaml: y: must be a finite number, got 'a'"}));
  EXPECT_TRUE(FailsWith(pose("{x: 1, y: .nan, z: 3, qx: 0, qy: 0, qz: 0, qw: 1}"), {"y: must be a finite"}));
  EXPECT_TRUE(FailsWith(pose("{x: 1, y: 2, z: 3, qx: 0, qy: 0, qz: 0, qw: 0.9}"),
                        {"poses/7.yaml: quaternion (qx, qy, qz, qw): not a unit quaternion (norm 0.9); normalise it"}));
  EXPECT_TRUE(FailsWith(pose("{x: 1, y: 2, z: 3, qx: 0, qy: 0, qz: 0, qw: 0}"), {"not a rotation"}));
  const auto bad_pose = [&](const std::string&) {
    return StatusOr<std::string>(std::string("{x: 1}"));
  };
  EXPECT_TRUE(FailsWith(ParseIndustrialCalibrationYaml(data + finder + "static_camera: true\n", "",
                                                       "cal_data.yaml", bad_pose),
                        {"p.yaml: missing key 'y'", "(data[0].pose of cal_data.yaml)"}));
  // A pose file that is not there.
  Write("cal_data.yaml", data + finder + "static_camera: true\n");
  EXPECT_TRUE(FailsWith(ReadImageDataset(Path("cal_data.yaml")),
                        {"cal_data.yaml: data[0].pose: cannot read", "p.yaml"}));
}

TEST_F(DatasetIo, RwhecDirectory) {
  Write("calibration_object.txt",
        "chess_mm_height 28.5\n\nchess_mm_width 28.5\n\nchess_height 6\n\nchess_width 8\n");
  // Their B_i: flange_from_base, in mm, for image0, image1, image2, image10.
  std::ostringstream robot;
  robot.precision(17);
  robot << "4\n";
  for (int i = 0; i < 4; ++i) {
    const Eigen::Matrix4d m = Pose(i).Inverse().ToMatrix();
    for (int r = 0; r < 4; ++r) robot << m(r, 0) << " " << m(r, 1) << " " << m(r, 2) << " " << m(r, 3) << "\n";
    robot << "\n";
  }
  Write("robot_cali.txt", robot.str());
  for (const char* name : {"image10.png", "image2.png", "image0.png", "image1.png"}) {
    WriteImage(std::string("images/camera0/") + name, 8, 6);
  }
  Write("images/camera0/camera_intrinsics_guess.txt", "1 0 2 0 1 2 0 0 1");
  Write("images/camera0/image3.png~", "backup");
  Write("ExperimentDetails.txt", "anything");
  StatusOr<ImageDataset> r = ReadImageDataset(dir_.string());
  ASSERT_TRUE(r.ok()) << r.check.message;
  const ImageDataset& d = r.value;
  EXPECT_EQ(d.setup, CameraSetup::kEyeInHand);
  EXPECT_EQ(d.target.type, TargetType::kChessboard);
  EXPECT_EQ(d.target.cols, 8);  // chess_width: inner corners per row
  EXPECT_EQ(d.target.rows, 6);
  EXPECT_EQ(d.target.square, 28.5);
  EXPECT_FALSE(d.camera.has_value());
  ASSERT_EQ(d.stations.size(), 4u);
  const char* order[4] = {"image0.png", "image1.png", "image2.png", "image10.png"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(d.stations[i].image, std::string("images/camera0/") + order[i]);
    EXPECT_EQ(d.stations[i].path, Path(std::string("images/camera0/") + order[i]));
    EXPECT_LT(PoseDistance(d.stations[i].base_from_flange, Pose(i)), 1e-9) << i;
    EXPECT_LT(OrthonormalityError(d.stations[i].base_from_flange.rotation), 1e-12);
  }
  ASSERT_TRUE(LoadImages(d, 2).ok());

  // Count and images disagree; a second camera; a rectangle.
  WriteImage("images/camera0/image11.png", 8, 6);
  EXPECT_TRUE(FailsWith(ReadImageDataset(dir_.string()),
                        {"robot_cali.txt: 4 robot poses, but", "holds 5 images"}));
  fs::remove(Path("images/camera0/image11.png"));
  WriteImage("images/camera1/image0.png", 8, 6);
  EXPECT_TRUE(FailsWith(ReadImageDataset(dir_.string()),
                        {"2 camera folders ('camera0', 'camera1')", "one camera"}));
  fs::remove_all(Path("images/camera1"));
  Write("calibration_object.txt", "chess_mm_height 28.5 chess_mm_width 30 chess_height 6 chess_width 8");
  EXPECT_TRUE(FailsWith(ReadImageDataset(dir_.string()),
                        {"calibration_object.txt: chess_mm_height", "only square"}));
}

TEST(RwhecText, CalibrationObjectAndRobotFileErrors) {
  EXPECT_TRUE(FailsWith(ParseRwhecCalibrationObject("chess_mm_height 1 chess_mm_width 1 chess_height 6", "co.txt"),
                        {"co.txt: missing 'chess_width"}));
  EXPECT_TRUE(FailsWith(ParseRwhecCalibrationObject("chess_mm_height x chess_mm_width 1", "co.txt"),
                        {"co.txt: chess_mm_height: 'x' is not a number"}));
  EXPECT_TRUE(FailsWith(ParseRwhecCalibrationObject("chess_mm_height 5 chess_mm_width 5 chess_height 6 chess_width 6", "co.txt"),
                        {"co.txt: target:", "ambiguous"}));
  // The order of the tags does not matter (their FindValueOfFieldInFile).
  const StatusOr<Target> t =
      ParseRwhecCalibrationObject("chess_width 9 chess_height 4 chess_mm_width 2 chess_mm_height 2", "co.txt");
  ASSERT_TRUE(t.ok()) << t.check.message;
  EXPECT_EQ(t.value.cols, 9);

  const std::string identity = "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n";
  ASSERT_TRUE(ParseRwhecRobotPoses("2\n" + identity + identity, "robot_cali.txt").ok());
  EXPECT_TRUE(FailsWith(ParseRwhecRobotPoses("3\n" + identity + identity, "robot_cali.txt"),
                        {"robot_cali.txt: announces 3 matrices but ends in matrix[2]"}));
  EXPECT_TRUE(FailsWith(ParseRwhecRobotPoses("1\n" + identity + identity, "robot_cali.txt"),
                        {"16 more numbers"}));
  EXPECT_TRUE(FailsWith(ParseRwhecRobotPoses("two\n" + identity, "robot_cali.txt"),
                        {"the first number must be the count"}));
  EXPECT_TRUE(FailsWith(ParseRwhecRobotPoses("1\n1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1", "robot_cali.txt"),
                        {"robot_cali.txt: matrix[0]: bottom row"}));
  EXPECT_TRUE(FailsWith(ParseRwhecRobotPoses("1\n2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1", "robot_cali.txt"),
                        {"robot_cali.txt: matrix[0]: rotation block is not a rotation"}));
  EXPECT_TRUE(FailsWith(ParseRwhecRobotPoses("1\n1 0 0 0 0 1 0 0 0 0 1 nan 0 0 0 1", "robot_cali.txt"),
                        {"matrix[0]: entry [2][3] is not a finite number"}));
  EXPECT_TRUE(FailsWith(ParseRwhecRobotPoses("1\n1 0 0 0 0 1 0 0 0 0 1 zz 0 0 0 1", "robot_cali.txt"),
                        {"matrix[0][2][3]: 'zz' is not a number"}));
}

// ----------------------------------------- docs/formats.md's errors ---

TEST_F(DatasetIo, UnreadableOrMalformedManifest) {
  EXPECT_TRUE(FailsWith(ReadImageDataset(Path("missing.json")), {"missing.json"}));
  EXPECT_TRUE(FailsWith(ReadImageDataset(Write("m.json", "{\"setup\": ")),
                        {"m.json: malformed JSON"}));
  EXPECT_TRUE(FailsWith(ReadImageDataset(Write("m.json", "[1, 2]")), {"m.json", "top level"}));
  json doc = Manifest();
  doc.erase("setup");
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "m.json"), {"m.json: setup: missing"}));
  doc = Manifest();
  doc["setup"] = "eye-on-hand";
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "m.json"),
                        {"m.json: setup 'eye-on-hand' is not supported (known: eye-in-hand, eye-to-hand)"}));
  doc = Manifest();
  doc["stations"] = json::array();
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "m.json"),
                        {"m.json: stations: must be a non-empty array"}));
  doc = Manifest();
  doc["stations"][2].erase("image");
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "m.json"),
                        {"m.json: stations[2].image: missing"}));
  doc = Manifest();
  doc["camera"] = {{"K", {{800.0, 0.0, 320.0}, {0.0, 790.0, 240.0}, {0.0, 0.0, 1.0}}},
                   {"dist", {0.1, 0.2, 0.3}}};
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "m.json"),
                        {"m.json: camera: dist must have 4, 5, 8, 12 or 14"}));
  doc["camera"]["dist"] = json::array();
  doc["camera"]["image_size"] = {640, -480};
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "m.json"),
                        {"m.json: camera.image_size[1]: must be a positive integer"}));
}

TEST_F(DatasetIo, UnknownOrBadTarget) {
  json doc = Manifest();
  doc["target"]["type"] = "checkerboard";
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "m.json"),
                        {"m.json: target.type 'checkerboard' is not supported (known: chessboard, "
                         "charuco, circles, acircles)"}));
  doc["target"]["type"] = "x\ny";  // a user's newline never reaches the message
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "m.json"), {"'x\\x0ay'"}));
  doc = Manifest();
  doc["target"]["cols"] = 6.5;
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "m.json"),
                        {"m.json: target.cols: must be an integer from 1 to 1000"}));
  doc["target"]["cols"] = 5;
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "m.json"),
                        {"m.json: target:", "ambiguous"}));
  doc = Manifest();
  doc["target"] = {{"type", "charuco"}, {"squares_x", 5}, {"squares_y", 7}, {"square", 36.0},
                   {"marker", 18.0}, {"dictionary", "DICT_9X9_1"}};
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "m.json"),
                        {"m.json: target: unknown ArUco dictionary 'DICT_9X9_1'"}));
  doc["target"].erase("dictionary");
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "m.json"),
                        {"m.json: target.dictionary: missing"}));
}

TEST_F(DatasetIo, BadRobotMatrix) {
  json doc = Manifest(5);
  doc["stations"][4]["robot"][0][0] = 2.0;
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "manifest.json"),
                        {"manifest.json: stations[4].robot: rotation block is not a rotation ("}));
  doc = Manifest(5);
  doc["stations"][3]["robot"][3][0] = 0.5;
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "manifest.json"),
                        {"manifest.json: stations[3].robot: bottom row"}));
  doc = Manifest(5);
  doc["stations"][1]["robot"][1][2] = "0.5";
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "manifest.json"),
                        {"manifest.json: stations[1].robot[1][2]: must be a number"}));
  doc = Manifest(5);
  doc["stations"][0]["robot"].erase(3);
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "manifest.json"),
                        {"manifest.json: stations[0].robot: must be a 4x4 array"}));
  doc = Manifest(5);
  doc["stations"][2]["robot"] = {{-1, 0, 0, 5}, {0, 1, 0, 6}, {0, 0, 1, 7}, {0, 0, 0, 1}};  // det -1
  EXPECT_TRUE(FailsWith(ParseImageManifestJson(doc.dump(), "", "manifest.json"),
                        {"stations[2].robot: rotation block is a reflection"}));
}

TEST_F(DatasetIo, MissingUnreadableAndDifferentlySizedImages) {
  const std::string manifest = Write("m.json", Manifest(3).dump());
  const ImageDataset d = ReadImageDataset(manifest).value;
  WriteImage("images/0.png", 32, 24);
  WriteImage("images/2.png", 32, 24, CV_8UC3);
  EXPECT_TRUE(FailsWith(LoadImages(d), {"stations[1]: image 'images/1.png'", "no such file"}));
  Write("images/1.png", "this is not a PNG");
  EXPECT_TRUE(FailsWith(LoadImages(d), {"stations[1]: image 'images/1.png'", "cannot be read as an image"}));
  fs::remove(Path("images/1.png"));
  fs::create_directories(Path("images/1.png"));
  EXPECT_TRUE(FailsWith(LoadImages(d), {"stations[1]", "is a directory"}));
  fs::remove_all(Path("images/1.png"));
  ASSERT_EQ(mkfifo(Path("images/1.png").c_str(), 0600), 0);  // would block a reader
  EXPECT_TRUE(FailsWith(LoadImages(d), {"stations[1]", "is not a regular file"}));
  fs::remove(Path("images/1.png"));
  WriteImage("images/1.png", 30, 24);
  EXPECT_TRUE(FailsWith(LoadImages(d, 1), {"stations[1]: image 'images/1.png' is 30 x 24 pixels, but "
                                           "stations[0]: image 'images/0.png' is 32 x 24"}));
  WriteImage("images/1.png", 32, 24);
  const StatusOr<std::vector<cv::Mat>> images = LoadImages(d, 3);
  ASSERT_TRUE(images.ok()) << images.check.message;
  EXPECT_EQ(images.value[0].channels(), 1);  // as stored
  EXPECT_EQ(images.value[2].channels(), 3);

  // A camera with a size must match the images; one without gets theirs.
  ImageDataset with_camera = d;
  with_camera.camera = CameraModel();
  with_camera.camera->width = 640;
  with_camera.camera->height = 480;
  EXPECT_TRUE(FailsWith(LoadImages(with_camera), {"camera: image_size is 640 x 480, but the images are 32 x 24"}));
  EXPECT_TRUE(FailsWith(CameraWithImageSize(*with_camera.camera, images.value), {"640 x 480"}));
  const StatusOr<CameraModel> filled = CameraWithImageSize(CameraModel(), images.value);
  ASSERT_TRUE(filled.ok());
  EXPECT_EQ(filled.value.width, 32);
  EXPECT_EQ(filled.value.height, 24);
  EXPECT_TRUE(FailsWith(CameraWithImageSize(CameraModel(), {}), {"no images"}));
}

}  // namespace
}  // namespace axzb
