#include "axzb/app/industrial_calibration.h"

#include <exception>
#include <filesystem>
#include <optional>

#include <yaml-cpp/yaml.h>

#include "axzb/app/internal/image_json.h"
#include "axzb/app/internal/text.h"
#include "axzb/app/internal/yaml_fields.h"
#include "axzb/app/text_files.h"
#include "axzb/core/matrices.h"

namespace axzb {
namespace {

using internal::kMaxGridSize;
using internal::YamlFields;

const char* const kKnownFinders = "CharucoGridTargetFinder, ModifiedCircleGridTargetFinder";

std::string InDir(const std::string& base_dir, const std::string& relative) {
  if (base_dir.empty()) return relative;
  return (std::filesystem::path(base_dir) / std::filesystem::path(relative)).string();
}

// "industrial_calibration::FooPlugin" -> "Foo".
std::string FinderType(const std::string& name) {
  std::string type = internal::Trim(name);
  const std::string ns = "industrial_calibration::", plugin = "Plugin";
  if (type.rfind(ns, 0) == 0) type = type.substr(ns.size());
  if (type.size() > plugin.size() && internal::EndsWith(type, plugin)) {
    type = type.substr(0, type.size() - plugin.size());
  }
  return type;
}

// OpenCV's dictionary name from their integer id (or a name as such).
StatusOr<std::string> ParseDictionaryYaml(const YAML::Node& finder, const YamlFields& f) {
  const StatusOr<std::string> dictionary =
      f.Scalar(finder, "dictionary", "target_finder", "OpenCV's dictionary id, e.g. 10");
  if (!dictionary.ok()) return dictionary.check;
  const std::optional<long long> id = internal::ParseInteger(dictionary.value);
  std::optional<std::string> name;
  if (id) {
    if (*id >= 0 && *id <= 1000) name = ArucoDictionaryName(static_cast<int>(*id));
  } else if (ArucoDictionaryId(internal::Trim(dictionary.value))) {
    name = internal::Trim(dictionary.value);
  }
  if (!name) {
    return f.Error("target_finder.dictionary",
                   internal::Quote(dictionary.value) +
                       " is not one of OpenCV's predefined dictionaries (0 = "
                       "DICT_4X4_50 ... 10 = DICT_6X6_250 ... 20 = DICT_APRILTAG_36h11)");
  }
  return *name;
}

// The finder's rows and cols (both target finders have them).
struct FinderGrid {
  int rows = 0;
  int cols = 0;
};
StatusOr<FinderGrid> ParseFinderGrid(const YAML::Node& finder, const YamlFields& f) {
  const StatusOr<long long> rows = f.Integer(finder, "rows", "target_finder", 1, kMaxGridSize);
  if (!rows.ok()) return rows.check;
  const StatusOr<long long> cols = f.Integer(finder, "cols", "target_finder", 1, kMaxGridSize);
  if (!cols.ok()) return cols.check;
  return FinderGrid{static_cast<int>(rows.value), static_cast<int>(cols.value)};
}

StatusOr<Target> ParseCharucoFinder(const YAML::Node& finder, const YamlFields& f) {
  const StatusOr<FinderGrid> grid = ParseFinderGrid(finder, f);
  if (!grid.ok()) return grid.check;
  const StatusOr<double> square = f.Number(finder, "chessboard_dim", "target_finder");
  if (!square.ok()) return square.check;
  const StatusOr<double> marker = f.Number(finder, "aruco_marker_dim", "target_finder");
  if (!marker.ok()) return marker.check;
  const StatusOr<std::string> dictionary = ParseDictionaryYaml(finder, f);
  if (!dictionary.ok()) return dictionary.check;
  Target t;
  t.type = TargetType::kCharuco;
  t.squares_x = grid.value.cols;  // CharucoBoard::create(cols, rows, ...)
  t.squares_y = grid.value.rows;
  t.square = square.value;
  t.marker = marker.value;
  t.dictionary = dictionary.value;
  return t;
}

StatusOr<Target> ParseCircleGridFinder(const YAML::Node& finder, const YamlFields& f) {
  const StatusOr<FinderGrid> grid = ParseFinderGrid(finder, f);
  if (!grid.ok()) return grid.check;
  const StatusOr<double> spacing = f.Number(finder, "spacing", "target_finder");
  if (!spacing.ok()) return spacing.check;
  const YAML::Node asymmetric = finder["asymmetric"];
  bool is_asymmetric = false;
  if (asymmetric.IsDefined() && asymmetric.IsScalar() &&
      YAML::convert<bool>::decode(asymmetric, is_asymmetric) && is_asymmetric) {
    return f.Error("target_finder.asymmetric",
                   "an asymmetric modified circle grid is not supported (upstream's "
                   "ModifiedCircleGridTargetFinder is a symmetric grid)");
  }
  Target t;
  t.type = TargetType::kCircleGrid;
  t.cols = grid.value.cols;
  t.rows = grid.value.rows;
  t.square = spacing.value;
  return t;
}

StatusOr<Target> ParseTargetFinder(const YAML::Node& doc, const YamlFields& f) {
  const YAML::Node finder = doc["target_finder"];
  if (!finder.IsDefined() || finder.IsNull()) {
    return f.Error("", std::string("missing key 'target_finder' (a map with 'type': ") + kKnownFinders + ")");
  }
  if (!finder.IsMap()) return f.Error("target_finder", "must be a map with a 'type'");
  const StatusOr<std::string> type_name =
      f.Scalar(finder, "type", "target_finder", std::string("one of ") + kKnownFinders);
  if (!type_name.ok()) return type_name.check;
  const std::string type = FinderType(type_name.value);
  const bool charuco = type == "CharucoGridTargetFinder";
  if (!charuco && type != "ModifiedCircleGridTargetFinder") {
    return f.Unsupported("target_finder.type", type_name.value, kKnownFinders);
  }
  const StatusOr<Target> t = charuco ? ParseCharucoFinder(finder, f) : ParseCircleGridFinder(finder, f);
  if (!t.ok()) return t.check;
  std::string error;
  if (!t.value.IsValid(&error)) return f.Error("target_finder", error);
  return t;
}

StatusOr<CameraSetup> ParseStaticCamera(const YAML::Node& doc, const YamlFields& f) {
  const YAML::Node static_camera = doc["static_camera"];
  if (!static_camera.IsDefined() || static_camera.IsNull()) {
    return f.Error("", "missing key 'static_camera' (true: the camera is fixed, "
                       "eye-to-hand; false: it is on the flange, eye-in-hand)");
  }
  bool is_static = false;
  if (!static_camera.IsScalar() || !YAML::convert<bool>::decode(static_camera, is_static)) {
    return f.Error("static_camera", "must be true or false");
  }
  return is_static ? CameraSetup::kEyeToHand : CameraSetup::kEyeInHand;
}

// A pinhole camera without distortion from {fx, fy, cx, cy}; nullopt when
// the key is absent.
StatusOr<std::optional<CameraModel>> ParseIntrinsics(const YAML::Node& doc, const YamlFields& f) {
  const YAML::Node intrinsics = doc["intrinsics"];
  if (!intrinsics.IsDefined() || intrinsics.IsNull()) return std::optional<CameraModel>();
  if (!intrinsics.IsMap()) return f.Error("intrinsics", "must be a map {fx, fy, cx, cy}");
  double v[4];
  const char* keys[4] = {"fx", "fy", "cx", "cy"};
  for (int k = 0; k < 4; ++k) {
    const StatusOr<double> n = f.Number(intrinsics, keys[k], "intrinsics");
    if (!n.ok()) return n.check;
    v[k] = n.value;
  }
  CameraModel camera;
  camera.K << v[0], 0.0, v[2], 0.0, v[1], v[3], 0.0, 0.0, 1.0;
  const Check valid = internal::CheckCameraWithoutSize(camera);
  if (!valid.ok()) return f.Error("intrinsics", valid.message);
  return std::optional<CameraModel>(camera);
}

StatusOr<ImageStation> ParseDataEntry(const YAML::Node& entry, const std::string& where,
                                      const std::string& base_dir, const YamlFields& f,
                                      const TextFileReader& read_pose_file) {
  if (!entry.IsMap()) return f.Error(where, "must be a map {image, pose}");
  const StatusOr<std::string> image = f.Scalar(entry, "image", where, "a path to an image");
  if (!image.ok()) return image.check;
  const StatusOr<std::string> pose = f.Scalar(entry, "pose", where, "a path to a pose file");
  if (!pose.ok()) return pose.check;
  for (const auto* p : {&image, &pose}) {
    if (p->value.empty() || p->value.find('\0') != std::string::npos) {
      return f.Error(where + (p == &image ? ".image" : ".pose"), "must be a non-empty path");
    }
  }
  const StatusOr<std::string> pose_text = read_pose_file(InDir(base_dir, pose.value));
  if (!pose_text.ok()) return f.Error(where + ".pose", pose_text.check.message);
  const StatusOr<Rigid3> base_from_flange = ParseIndustrialCalibrationPose(pose_text.value, pose.value);
  if (!base_from_flange.ok()) {
    return internal::InvalidInput(base_from_flange.check.message + " (" + where + ".pose of " +
                                  f.file() + ")");
  }
  ImageStation station;
  station.image = image.value;
  station.path = InDir(base_dir, image.value);
  station.base_from_flange = base_from_flange.value;
  return station;
}

StatusOr<ImageDataset> ParseCalData(const std::string& text, const std::string& base_dir,
                                    const YamlFields& f, const TextFileReader& read_pose_file) {
  const StatusOr<YAML::Node> loaded = f.LoadMap(text, "data, target_finder, static_camera, ...");
  if (!loaded.ok()) return loaded.check;
  const YAML::Node& doc = loaded.value;
  ImageDataset dataset;
  const StatusOr<CameraSetup> setup = ParseStaticCamera(doc, f);
  if (!setup.ok()) return setup.check;
  dataset.setup = setup.value;
  const StatusOr<Target> target = ParseTargetFinder(doc, f);
  if (!target.ok()) return target.check;
  dataset.target = target.value;
  const StatusOr<std::optional<CameraModel>> camera = ParseIntrinsics(doc, f);
  if (!camera.ok()) return camera.check;
  dataset.camera = camera.value;

  const YAML::Node threshold = doc["homography_threshold"];
  if (threshold.IsDefined() && !threshold.IsNull()) {
    const StatusOr<double> t = f.Number(doc, "homography_threshold", "");
    if (!t.ok()) return t.check;
    if (!(t.value > 0.0)) return f.Error("homography_threshold", "must be > 0 (pixels)");
    dataset.homography_threshold_px = t.value;
  }

  const YAML::Node data = doc["data"];
  if (!data.IsDefined() || data.IsNull()) return f.Error("", "missing key 'data' (a list of {image, pose})");
  if (!data.IsSequence() || data.size() == 0) return f.Error("data", "must be a non-empty list of {image, pose}");
  size_t i = 0;
  for (const YAML::Node& entry : data) {
    StatusOr<ImageStation> station =
        ParseDataEntry(entry, "data[" + std::to_string(i++) + "]", base_dir, f, read_pose_file);
    if (!station.ok()) return station.check;
    dataset.stations.push_back(std::move(station.value));
  }
  return dataset;
}

StatusOr<Rigid3> ParsePose(const std::string& text, const YamlFields& f) {
  const StatusOr<YAML::Node> loaded = f.LoadMap(text, "x, y, z, qx, qy, qz, qw");
  if (!loaded.ok()) return loaded.check;
  double v[7];
  const char* keys[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
  for (int k = 0; k < 7; ++k) {
    const StatusOr<double> n = f.Number(loaded.value, keys[k], "");
    if (!n.ok()) return n.check;
    v[k] = n.value;
  }
  const std::string where = f.file() + ": quaternion (qx, qy, qz, qw)";
  const StatusOr<Eigen::Matrix3d> R = QuaternionToRotation(v[6], v[3], v[4], v[5], where);
  if (!R.ok()) return internal::InvalidInput(R.check.message);
  return Rigid3(R.value, Eigen::Vector3d(v[0], v[1], v[2]));  // x, y, z are finite (Number)
}

}  // namespace

StatusOr<ImageDataset> ParseIndustrialCalibrationYaml(const std::string& text,
                                                      const std::string& base_dir,
                                                      const std::string& name,
                                                      const TextFileReader& read_pose_file) {
  try {
    return ParseCalData(text, base_dir, YamlFields(name), read_pose_file);
  } catch (const std::exception& e) {
    return internal::InvalidInput(name + ": cannot read the file: " + e.what());
  }
}

StatusOr<Rigid3> ParseIndustrialCalibrationPose(const std::string& text, const std::string& name) {
  try {
    return ParsePose(text, YamlFields(name));
  } catch (const std::exception& e) {
    return internal::InvalidInput(name + ": cannot read the pose: " + e.what());
  }
}

StatusOr<ImageDataset> ReadIndustrialCalibration(const std::string& path) {
  const StatusOr<std::string> text = ReadDatasetFile(path);
  if (!text.ok()) return text.check;
  const std::string base = std::filesystem::path(path).parent_path().string();
  return ParseIndustrialCalibrationYaml(text.value, base, path, ReadDatasetFile);
}

}  // namespace axzb
