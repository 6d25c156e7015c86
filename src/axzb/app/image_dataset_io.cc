#include "axzb/app/image_dataset_io.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <sstream>
#include <system_error>
#include <thread>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "axzb/app/internal/json_util.h"
#include "axzb/app/internal/manifest_json.h"
#include "axzb/app/json_io.h"
#include "axzb/core/matrices.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"

namespace axzb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Grid dimensions beyond this are refused before Target sees them (its
// point count is an int product).
constexpr long long kMaxGridSize = 1000;
constexpr long long kMaxImageSide = 1 << 20;
constexpr long long kMaxRwhecMatrices = 1000000;

// Control characters would break the one-line rule: every message leaves
// through here.
std::string OneLine(std::string m) {
  for (char& c : m) {
    if (c == '\n' || c == '\r' || c == '\t' || c == '\v' || c == '\f') c = ' ';
  }
  return m;
}

Check Fail(const std::string& message) { return Check::Fail(Status::kInvalidInput, OneLine(message)); }

// A user's string in a message: quoted, control bytes escaped, bounded.
std::string Quote(const std::string& s) {
  constexpr size_t kMax = 80;
  std::string out = "'";
  for (size_t k = 0; k < s.size(); ++k) {
    if (k == kMax) {
      out += "...";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(s[k]);
    if (c < 0x20 || c == 0x7f) {
      char buffer[8];
      std::snprintf(buffer, sizeof(buffer), "\\x%02x", c);
      out += buffer;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "'";
}

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// A decimal number, the whole string (locale-free); a leading '+' allowed.
std::optional<double> ParseDouble(const std::string& text) {
  std::string s = Trim(text);
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<long long> ParseInteger(const std::string& text) {
  std::string s = Trim(text);
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  if (s.empty()) return std::nullopt;
  long long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

std::string Resolve(const std::string& base_dir, const std::string& relative) {
  if (base_dir.empty()) return relative;
  return (fs::path(base_dir) / fs::path(relative)).string();
}

std::string Dimensions(int width, int height) {
  return std::to_string(width) + " x " + std::to_string(height);
}

// K and dist through CameraModel::IsValid; a size left at 0 (not given)
// does not count against it.
Check CheckCameraWithoutSize(const CameraModel& camera) {
  CameraModel c = camera;
  if (c.width == 0 && c.height == 0) c.width = c.height = 1;
  std::string error;
  if (!c.IsValid(&error)) return Check::Fail(Status::kInvalidInput, error);
  return Check::Ok();
}

// B_i from a robot matrix already checked by CheckHomogeneous: the rotation
// snapped onto SO(3), then inverted when the matrix is flange_from_base.
Rigid3 BaseFromFlange(const Eigen::Matrix4d& robot, bool flange_from_base) {
  const Rigid3 snapped(ProjectToSO3(robot.topLeftCorner<3, 3>()), robot.topRightCorner<3, 1>());
  return flange_from_base ? snapped.Inverse() : snapped;
}

// A text file of at most kMaxDatasetFileBytes.
StatusOr<std::string> ReadBoundedFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!ec && fs::is_directory(status)) return Fail("'" + path + "' is a directory");
  // A FIFO or a device could block or never end.
  if (!ec && fs::exists(status) && !fs::is_regular_file(status) && path != "-") {
    return Fail("'" + path + "' is not a regular file");
  }
  if (!ec && fs::is_regular_file(status)) {
    const uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > kMaxDatasetFileBytes) {
      return Fail("'" + path + "' is " + std::to_string(size) +
                               " bytes, more than the " + std::to_string(kMaxDatasetFileBytes) +
                               " a data set file may have");
    }
  }
  StatusOr<std::string> text = ReadTextFile(path);
  if (text.ok() && text.value.size() > kMaxDatasetFileBytes) {
    return Fail("'" + path + "' is larger than the " +
                             std::to_string(kMaxDatasetFileBytes) +
                             " bytes a data set file may have");
  }
  return text;
}

// ---------------------------------------------------------------- JSON ---

class JsonFields {
 public:
  explicit JsonFields(std::string name) : name_(std::move(name)) {}

  Check Error(const std::string& where, const std::string& what) const {
    return Fail(name_ + ": " + where + ": " + what);
  }

  // "<file>: <where> '<value>' is not supported (known: <known>)".
  Check Unsupported(const std::string& where, const std::string& value,
                    const std::string& known) const {
    return Fail(name_ + ": " + where + " " + Quote(value) + " is not supported (known: " +
                   known + ")");
  }

  StatusOr<long long> Integer(const json& object, const char* key, const std::string& where,
                              long long lo, long long hi) const {
    const std::string at = where + "." + key;
    const auto it = object.find(key);
    const std::string range =
        "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
    if (it == object.end()) return Error(at, "missing (" + range + ")");
    long long v = 0;
    if (it->is_number_unsigned()) {
      const uint64_t u = it->get<uint64_t>();
      if (u > static_cast<uint64_t>(hi)) return Error(at, "must be " + range);
      v = static_cast<long long>(u);
    } else if (it->is_number_integer()) {
      v = it->get<int64_t>();
    } else {
      return Error(at, "must be " + range + ", got " + std::string(it->type_name()));
    }
    if (v < lo || v > hi) return Error(at, "must be " + range + ", got " + std::to_string(v));
    long long out;
    out = v;
    return out;
  }

  StatusOr<double> Number(const json& object, const char* key, const std::string& where) const {
    const std::string at = where + "." + key;
    const auto it = object.find(key);
    if (it == object.end()) return Error(at, "missing (a number)");
    if (!it->is_number()) {
      return Error(at, "must be a number, got " + std::string(it->type_name()));
    }
    double out;
    out = it->get<double>();
    if (!std::isfinite(out)) return Error(at, "must be a finite number");
    return out;
  }

  StatusOr<std::string> String(const json& object, const char* key, const std::string& where,
                               const std::string& what) const {
    const std::string at = where.empty() ? std::string(key) : where + "." + key;
    const auto it = object.find(key);
    if (it == object.end()) return Error(at, "missing (" + what + ")");
    if (!it->is_string()) {
      return Error(at, "must be " + what + ", got " + std::string(it->type_name()));
    }
    std::string out;
    out = it->get<std::string>();
    return out;
  }

  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

StatusOr<Target> ParseTargetJson(const json& j, const JsonFields& f) {
  if (!j.is_object()) {
    return f.Error("target", "must be an object {\"type\": \"chessboard\", ...}");
  }
  const StatusOr<std::string> type_name =
      f.String(j, "type", "target", "a string: chessboard, charuco, circles or acircles");
  if (!type_name.ok()) return type_name.check;
  const std::optional<TargetType> type = StringToTargetType(type_name.value);
  if (!type) {
    return f.Unsupported("target.type", type_name.value,
                                 "chessboard, charuco, circles, acircles");
  }
  Target t;
  t.type = *type;
  const StatusOr<double> square = f.Number(j, "square", "target");
  if (!square.ok()) return square.check;
  t.square = square.value;
  if (t.type == TargetType::kCharuco) {
    const StatusOr<long long> sx = f.Integer(j, "squares_x", "target", 1, kMaxGridSize);
    if (!sx.ok()) return sx.check;
    const StatusOr<long long> sy = f.Integer(j, "squares_y", "target", 1, kMaxGridSize);
    if (!sy.ok()) return sy.check;
    const StatusOr<double> marker = f.Number(j, "marker", "target");
    if (!marker.ok()) return marker.check;
    t.squares_x = static_cast<int>(sx.value);
    t.squares_y = static_cast<int>(sy.value);
    t.marker = marker.value;
    const auto d = j.find("dictionary");
    if (d == j.end()) {
      return f.Error("target.dictionary", "missing (OpenCV's name, e.g. \"DICT_6X6_250\")");
    }
    if (d->is_string()) {
      t.dictionary = d->get<std::string>();
    } else if (d->is_number_integer()) {
      std::optional<std::string> name;
      if (d->is_number_unsigned() && d->get<uint64_t>() <= 1000) {
        name = ArucoDictionaryName(static_cast<int>(d->get<uint64_t>()));
      }
      if (!name) {
        return f.Error("target.dictionary",
                               "not one of OpenCV's predefined dictionary ids (0 = DICT_4X4_50 "
                               "... 20 = DICT_APRILTAG_36h11)");
      }
      t.dictionary = *name;
    } else {
      return f.Error("target.dictionary",
                             "must be OpenCV's dictionary name (\"DICT_6X6_250\") or id");
    }
  } else {
    const StatusOr<long long> cols = f.Integer(j, "cols", "target", 1, kMaxGridSize);
    if (!cols.ok()) return cols.check;
    const StatusOr<long long> rows = f.Integer(j, "rows", "target", 1, kMaxGridSize);
    if (!rows.ok()) return rows.check;
    t.cols = static_cast<int>(cols.value);
    t.rows = static_cast<int>(rows.value);
  }
  std::string error;
  if (!t.IsValid(&error)) return Fail(f.name() + ": " + error);
  Target out;
  out = t;
  return out;
}

StatusOr<CameraModel> ParseCameraJson(const json& j, const JsonFields& f) {
  if (!j.is_object()) {
    return f.Error("camera", "must be an object {\"K\": 3x3, \"dist\": [...], "
                                          "\"image_size\": [w, h]}");
  }
  CameraModel camera;
  const auto K = j.find("K");
  if (K == j.end()) return f.Error("camera.K", "missing (3x3 array of numbers)");
  if (!K->is_array() || K->size() != 3) {
    return f.Error("camera.K", "must be a 3x3 array of numbers");
  }
  for (int r = 0; r < 3; ++r) {
    const json& row = (*K)[r];
    if (!row.is_array() || row.size() != 3) {
      return f.Error("camera.K[" + std::to_string(r) + "]",
                                  "must be an array of 3 numbers");
    }
    for (int c = 0; c < 3; ++c) {
      if (!row[c].is_number()) {
        return f.Error(
            "camera.K[" + std::to_string(r) + "][" + std::to_string(c) + "]", "must be a number");
      }
      camera.K(r, c) = row[c].get<double>();
    }
  }
  const auto dist = j.find("dist");
  if (dist != j.end() && !dist->is_null()) {
    if (!dist->is_array()) {
      return f.Error("camera.dist", "must be an array of numbers (OpenCV's order)");
    }
    for (size_t k = 0; k < dist->size(); ++k) {
      if (!(*dist)[k].is_number()) {
        return f.Error("camera.dist[" + std::to_string(k) + "]", "must be a number");
      }
      camera.dist.push_back((*dist)[k].get<double>());
    }
  }
  const auto size = j.find("image_size");
  if (size != j.end() && !size->is_null()) {
    if (!size->is_array() || size->size() != 2) {
      return f.Error("camera.image_size", "must be [width, height] in pixels");
    }
    int wh[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      const json& v = (*size)[k];
      const bool positive = v.is_number_unsigned() && v.get<uint64_t>() >= 1 &&
                            v.get<uint64_t>() <= static_cast<uint64_t>(kMaxImageSide);
      if (!positive) {
        return f.Error("camera.image_size[" + std::to_string(k) + "]",
                                    "must be a positive integer (pixels)");
      }
      wh[k] = static_cast<int>(v.get<uint64_t>());
    }
    camera.width = wh[0];
    camera.height = wh[1];
  }
  const Check valid = CheckCameraWithoutSize(camera);
  if (!valid.ok()) return Fail(f.name() + ": " + valid.message);
  CameraModel out;
  out = camera;
  return out;
}

StatusOr<ImageDataset> ParseManifestDocument(const json& doc, const std::string& base_dir,
                                             const JsonFields& f) {
  if (!doc.is_object()) {
    return f.Error("manifest", "the top level must be a JSON object with \"setup\", "
                                             "\"target\" and \"stations\"");
  }
  ImageDataset dataset;
  const StatusOr<std::string> setup =
      f.String(doc, "setup", "", "\"eye-in-hand\" or \"eye-to-hand\"");
  if (!setup.ok()) return setup.check;
  const std::optional<CameraSetup> s = StringToSetup(setup.value);
  if (!s) {
    return f.Unsupported("setup", setup.value, "eye-in-hand, eye-to-hand");
  }
  dataset.setup = *s;

  const auto target = doc.find("target");
  if (target == doc.end()) {
    return f.Error("target", "missing (an object {\"type\": \"chessboard\", ...})");
  }
  const StatusOr<Target> t = ParseTargetJson(*target, f);
  if (!t.ok()) return t.check;
  dataset.target = t.value;

  const auto camera = doc.find("camera");
  if (camera != doc.end() && !camera->is_null()) {
    const StatusOr<CameraModel> c = ParseCameraJson(*camera, f);
    if (!c.ok()) return c.check;
    dataset.camera = c.value;
  }

  bool flange_from_base = false;
  const auto convention = doc.find("robot_convention");
  if (convention != doc.end() && !convention->is_null()) {
    const std::string known = "(known: base_from_flange, flange_from_base)";
    if (!convention->is_string()) {
      return f.Error("robot_convention", "must be a string " + known);
    }
    const std::string name = convention->get<std::string>();
    if (name == "flange_from_base") {
      flange_from_base = true;
    } else if (name != "base_from_flange") {
      return f.Unsupported("robot_convention", name,
                                         "base_from_flange, flange_from_base");
    }
  }

  const auto stations = doc.find("stations");
  if (stations == doc.end() || !stations->is_array() || stations->empty()) {
    return f.Error(
        "stations", std::string(stations == doc.end() ? "missing" : "must be a non-empty array") +
                        " ([{\"image\": path, \"robot\": 4x4}, ...])");
  }
  for (size_t i = 0; i < stations->size(); ++i) {
    const json& st = (*stations)[i];
    const std::string where = "stations[" + std::to_string(i) + "]";
    if (!st.is_object()) {
      return f.Error(where, "must be an object {\"image\": path, \"robot\": 4x4}");
    }
    const StatusOr<std::string> image = f.String(st, "image", where, "a path to an image");
    if (!image.ok()) return image.check;
    if (image.value.empty() || image.value.find('\0') != std::string::npos) {
      return f.Error(where + ".image", "must be a non-empty path");
    }
    const auto robot = st.find("robot");
    if (robot == st.end()) {
      return f.Error(where + ".robot", "missing (the flange pose, 4x4)");
    }
    const StatusOr<Eigen::Matrix4d> m = internal::ParseMatrix4Json(*robot, where + ".robot");
    if (!m.ok()) return Fail(f.name() + ": " + m.check.message);
    ImageStation station;
    station.image = image.value;
    station.path = Resolve(base_dir, image.value);
    station.base_from_flange = BaseFromFlange(m.value, flange_from_base);
    dataset.stations.push_back(std::move(station));
  }
  ImageDataset out;
  out = std::move(dataset);
  return out;
}

// ---------------------------------------------------------------- YAML ---

// Field access on a yaml-cpp map without its throwing conversions, so that
// every message says which key of which file.
class YamlFields {
 public:
  explicit YamlFields(std::string name) : name_(std::move(name)) {}

  Check Error(const std::string& where, const std::string& what) const {
    return Fail(name_ + ": " + (where.empty() ? "" : where + ": ") + what);
  }
  Check Unsupported(const std::string& where, const std::string& value,
                    const std::string& known) const {
    return Fail(name_ + ": " + where + " " + Quote(value) + " is not supported (known: " +
                   known + ")");
  }
  const std::string& name() const { return name_; }

  // `map[key]` as a scalar string; `what` describes the expected value.
  StatusOr<std::string> Scalar(const YAML::Node& map, const std::string& key,
                               const std::string& prefix, const std::string& what) const {
    const YAML::Node node = map[key];
    if (!node.IsDefined() || node.IsNull()) {
      return Fail(name_ + ": " + (prefix.empty() ? "" : prefix + ": ") +
                               "missing key '" + key + "' (" + what + ")");
    }
    if (!node.IsScalar()) return Error(Join(prefix, key), "must be " + what);
    std::string out;
    out = node.Scalar();
    return out;
  }

  StatusOr<double> Number(const YAML::Node& map, const std::string& key,
                          const std::string& prefix) const {
    const StatusOr<std::string> s = Scalar(map, key, prefix, "a number");
    if (!s.ok()) return s.check;
    const std::optional<double> v = ParseDouble(s.value);
    if (!v || !std::isfinite(*v)) {
      return Error(Join(prefix, key), "must be a finite number, got " + Quote(s.value));
    }
    double out;
    out = *v;
    return out;
  }

  StatusOr<long long> Integer(const YAML::Node& map, const std::string& key,
                              const std::string& prefix, long long lo, long long hi) const {
    const std::string range =
        "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
    const StatusOr<std::string> s = Scalar(map, key, prefix, range);
    if (!s.ok()) return s.check;
    const std::optional<long long> v = ParseInteger(s.value);
    if (!v || *v < lo || *v > hi) {
      return Error(Join(prefix, key), "must be " + range + ", got " + Quote(s.value));
    }
    long long out;
    out = *v;
    return out;
  }

  static std::string Join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }

 private:
  std::string name_;
};

StatusOr<YAML::Node> LoadYamlMap(const std::string& text, const YamlFields& f,
                                 const std::string& expected) {
  YAML::Node out;
  if (text.size() > kMaxDatasetFileBytes) {
    return f.Error("", "larger than the " + std::to_string(kMaxDatasetFileBytes) +
                                       " bytes a data set file may have");
  }
  try {
    out = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return f.Error("", std::string("malformed YAML: ") + e.what());
  }
  if (!out.IsMap()) return f.Error("", "the top level must be a map of " + expected);
  return out;
}

const char* const kKnownFinders = "CharucoGridTargetFinder, ModifiedCircleGridTargetFinder";

StatusOr<Target> ParseTargetFinderYaml(const YAML::Node& doc, const YamlFields& f) {
  const YAML::Node finder = doc["target_finder"];
  if (!finder.IsDefined() || finder.IsNull()) {
    return f.Error("", std::string("missing key 'target_finder' (a map with 'type': ") +
                                   kKnownFinders + ")");
  }
  if (!finder.IsMap()) return f.Error("target_finder", "must be a map with a 'type'");
  const StatusOr<std::string> type_name =
      f.Scalar(finder, "type", "target_finder", std::string("one of ") + kKnownFinders);
  if (!type_name.ok()) return type_name.check;
  std::string type = Trim(type_name.value);
  const std::string ns = "industrial_calibration::", plugin = "Plugin";
  if (type.rfind(ns, 0) == 0) type = type.substr(ns.size());
  if (type.size() > plugin.size() &&
      type.compare(type.size() - plugin.size(), plugin.size(), plugin) == 0) {
    type = type.substr(0, type.size() - plugin.size());
  }
  Target t;
  if (type == "CharucoGridTargetFinder") {
    t.type = TargetType::kCharuco;
    const StatusOr<long long> rows = f.Integer(finder, "rows", "target_finder", 1, kMaxGridSize);
    if (!rows.ok()) return rows.check;
    const StatusOr<long long> cols = f.Integer(finder, "cols", "target_finder", 1, kMaxGridSize);
    if (!cols.ok()) return cols.check;
    const StatusOr<double> square = f.Number(finder, "chessboard_dim", "target_finder");
    if (!square.ok()) return square.check;
    const StatusOr<double> marker = f.Number(finder, "aruco_marker_dim", "target_finder");
    if (!marker.ok()) return marker.check;
    const StatusOr<std::string> dictionary =
        f.Scalar(finder, "dictionary", "target_finder", "OpenCV's dictionary id, e.g. 10");
    if (!dictionary.ok()) return dictionary.check;
    const std::optional<long long> id = ParseInteger(dictionary.value);
    std::optional<std::string> name;
    if (id) {
      if (*id >= 0 && *id <= 1000) name = ArucoDictionaryName(static_cast<int>(*id));
    } else if (ArucoDictionaryId(Trim(dictionary.value))) {
      name = Trim(dictionary.value);
    }
    if (!name) {
      return f.Error("target_finder.dictionary",
                             Quote(dictionary.value) +
                                 " is not one of OpenCV's predefined dictionaries (0 = "
                                 "DICT_4X4_50 ... 10 = DICT_6X6_250 ... 20 = DICT_APRILTAG_36h11)");
    }
    t.squares_x = static_cast<int>(cols.value);  // CharucoBoard::create(cols, rows, ...)
    t.squares_y = static_cast<int>(rows.value);
    t.square = square.value;
    t.marker = marker.value;
    t.dictionary = *name;
  } else if (type == "ModifiedCircleGridTargetFinder") {
    t.type = TargetType::kCircleGrid;
    const StatusOr<long long> rows = f.Integer(finder, "rows", "target_finder", 1, kMaxGridSize);
    if (!rows.ok()) return rows.check;
    const StatusOr<long long> cols = f.Integer(finder, "cols", "target_finder", 1, kMaxGridSize);
    if (!cols.ok()) return cols.check;
    const StatusOr<double> spacing = f.Number(finder, "spacing", "target_finder");
    if (!spacing.ok()) return spacing.check;
    const YAML::Node asymmetric = finder["asymmetric"];
    if (asymmetric.IsDefined() && asymmetric.IsScalar()) {
      bool value = false;
      if (YAML::convert<bool>::decode(asymmetric, value) && value) {
        return f.Error("target_finder.asymmetric",
                               "an asymmetric modified circle grid is not supported (upstream's "
                               "ModifiedCircleGridTargetFinder is a symmetric grid)");
      }
    }
    t.cols = static_cast<int>(cols.value);
    t.rows = static_cast<int>(rows.value);
    t.square = spacing.value;
  } else {
    return f.Unsupported("target_finder.type", type_name.value, kKnownFinders);
  }
  std::string error;
  if (!t.IsValid(&error)) return f.Error("target_finder", error);
  Target out;
  out = t;
  return out;
}

StatusOr<ImageDataset> ParseCalData(const std::string& text, const std::string& base_dir,
                                    const YamlFields& f, const TextFileReader& read_pose_file) {
  const StatusOr<YAML::Node> loaded =
      LoadYamlMap(text, f, "data, target_finder, static_camera, ...");
  if (!loaded.ok()) return loaded.check;
  const YAML::Node& doc = loaded.value;
  ImageDataset dataset;

  const YAML::Node static_camera = doc["static_camera"];
  if (!static_camera.IsDefined() || static_camera.IsNull()) {
    return f.Error("", "missing key 'static_camera' (true: the camera is fixed, "
                                     "eye-to-hand; false: it is on the flange, eye-in-hand)");
  }
  bool is_static = false;
  if (!static_camera.IsScalar() || !YAML::convert<bool>::decode(static_camera, is_static)) {
    return f.Error("static_camera", "must be true or false");
  }
  dataset.setup = is_static ? CameraSetup::kEyeToHand : CameraSetup::kEyeInHand;

  const StatusOr<Target> target = ParseTargetFinderYaml(doc, f);
  if (!target.ok()) return target.check;
  dataset.target = target.value;

  const YAML::Node intrinsics = doc["intrinsics"];
  if (intrinsics.IsDefined() && !intrinsics.IsNull()) {
    if (!intrinsics.IsMap()) {
      return f.Error("intrinsics", "must be a map {fx, fy, cx, cy}");
    }
    double v[4];
    const char* keys[4] = {"fx", "fy", "cx", "cy"};
    for (int k = 0; k < 4; ++k) {
      const StatusOr<double> n = f.Number(intrinsics, keys[k], "intrinsics");
      if (!n.ok()) return n.check;
      v[k] = n.value;
    }
    CameraModel camera;
    camera.K << v[0], 0.0, v[2], 0.0, v[1], v[3], 0.0, 0.0, 1.0;
    const Check valid = CheckCameraWithoutSize(camera);
    if (!valid.ok()) return f.Error("intrinsics", valid.message);
    dataset.camera = camera;
  }

  const YAML::Node threshold = doc["homography_threshold"];
  if (threshold.IsDefined() && !threshold.IsNull()) {
    const StatusOr<double> t = f.Number(doc, "homography_threshold", "");
    if (!t.ok()) return t.check;
    if (!(t.value > 0.0)) {
      return f.Error("homography_threshold", "must be > 0 (pixels)");
    }
    dataset.homography_threshold_px = t.value;
  }

  const YAML::Node data = doc["data"];
  if (!data.IsDefined() || data.IsNull()) {
    return f.Error("", "missing key 'data' (a list of {image, pose})");
  }
  if (!data.IsSequence() || data.size() == 0) {
    return f.Error("data", "must be a non-empty list of {image, pose}");
  }
  size_t i = 0;
  for (const YAML::Node& entry : data) {
    const std::string where = "data[" + std::to_string(i) + "]";
    if (!entry.IsMap()) return f.Error(where, "must be a map {image, pose}");
    const StatusOr<std::string> image = f.Scalar(entry, "image", where, "a path to an image");
    if (!image.ok()) return image.check;
    const StatusOr<std::string> pose = f.Scalar(entry, "pose", where, "a path to a pose file");
    if (!pose.ok()) return pose.check;
    for (const auto* p : {&image, &pose}) {
      if (p->value.empty() || p->value.find('\0') != std::string::npos) {
        return f.Error(where + (p == &image ? ".image" : ".pose"),
                                     "must be a non-empty path");
      }
    }
    const std::string pose_path = Resolve(base_dir, pose.value);
    const StatusOr<std::string> pose_text = read_pose_file(pose_path);
    if (!pose_text.ok()) return f.Error(where + ".pose", pose_text.check.message);
    const StatusOr<Rigid3> base_from_flange = [&] {
      StatusOr<Rigid3> p = ParseIndustrialCalibrationPose(pose_text.value, pose.value);
      if (!p.ok()) p.check.message += " (" + where + ".pose of " + f.name() + ")";
      return p;
    }();
    if (!base_from_flange.ok()) return Fail(base_from_flange.check.message);
    ImageStation station;
    station.image = image.value;
    station.path = Resolve(base_dir, image.value);
    station.base_from_flange = base_from_flange.value;
    dataset.stations.push_back(std::move(station));
    ++i;
  }
  ImageDataset out;
  out = std::move(dataset);
  return out;
}

StatusOr<Rigid3> ParsePose(const std::string& text, const YamlFields& f) {
  const StatusOr<YAML::Node> loaded = LoadYamlMap(text, f, "x, y, z, qx, qy, qz, qw");
  if (!loaded.ok()) return loaded.check;
  double v[7];
  const char* keys[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
  for (int k = 0; k < 7; ++k) {
    const StatusOr<double> n = f.Number(loaded.value, keys[k], "");
    if (!n.ok()) return n.check;
    v[k] = n.value;
  }
  const double x = v[3], y = v[4], z = v[5], w = v[6];
  // A quaternion off unit norm is rejected past the rotation tolerance.
  const std::string where = f.name() + ": quaternion (qx, qy, qz, qw)";
  const StatusOr<Eigen::Matrix3d> R = QuaternionToRotation(w, x, y, z, where);
  if (!R.ok()) return Fail(R.check.message);
  Rigid3 out;
  out = Rigid3(R.value, Eigen::Vector3d(v[0], v[1], v[2]));
  const Check c = CheckRigid(out, where);
  if (!c.ok()) return Fail(c.message);
  return out;
}

// --------------------------------------------------------------- RWHEC ---

std::vector<std::string> Tokens(const std::string& text) {
  std::vector<std::string> tokens;
  std::istringstream in(text);
  std::string token;
  while (in >> token) tokens.push_back(token);
  return tokens;
}

// Their FindValueOfFieldInFile: the token after the first token equal to
// `tag`.
std::optional<std::string> TaggedValue(const std::vector<std::string>& tokens,
                                       const std::string& tag) {
  for (size_t k = 0; k < tokens.size(); ++k) {
    if (tokens[k] == tag) {
      if (k + 1 < tokens.size()) return tokens[k + 1];
      return std::nullopt;
    }
  }
  return std::nullopt;
}

// Their ReadDirectory order: shorter names first, then lexicographic.
bool RwhecOrder(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return a.size() < b.size();
  return a < b;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

StatusOr<ImageDataset> ReadRwhecDirectory(const std::string& dir) {
  const fs::path root(dir);
  const std::string object_file = (root / "calibration_object.txt").string();
  const std::string robot_file = (root / "robot_cali.txt").string();
  const StatusOr<std::string> object_text = ReadBoundedFile(object_file);
  if (!object_text.ok()) {
    return Fail(dir + ": RWHEC data set: " + object_text.check.message);
  }
  const StatusOr<Target> target = ParseRwhecCalibrationObject(object_text.value, object_file);
  if (!target.ok()) return target.check;
  const StatusOr<std::string> robot_text = ReadBoundedFile(robot_file);
  if (!robot_text.ok()) {
    return Fail(dir + ": RWHEC data set: " + robot_text.check.message);
  }
  const StatusOr<std::vector<Rigid3>> poses = ParseRwhecRobotPoses(robot_text.value, robot_file);
  if (!poses.ok()) return poses.check;

  const fs::path images = root / "images";
  std::error_code ec;
  std::vector<std::string> cameras;
  for (fs::directory_iterator it(images, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.' || name.back() == '~') continue;
    std::error_code type_ec;
    if (it->is_directory(type_ec)) cameras.push_back(name);
  }
  if (ec) {
    return Fail(images.string() + ": cannot list the folder of camera folders (" +
                              ec.message() + ")");
  }
  std::sort(cameras.begin(), cameras.end(), RwhecOrder);
  if (cameras.size() != 1) {
    std::string list;
    for (const std::string& c : cameras) list += (list.empty() ? "" : ", ") + Quote(c);
    return Fail(
        images.string() + ": " +
        (cameras.empty() ? std::string("no camera folder (images/camera0/ with the images)")
                         : std::to_string(cameras.size()) + " camera folders (" + list +
                               "); only data sets with one camera are supported"));
  }
  const fs::path camera_dir = images / cameras[0];
  std::vector<std::string> names;
  for (fs::directory_iterator it(camera_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.' || name.back() == '~' || EndsWith(name, "txt")) continue;
    std::error_code type_ec;
    if (it->is_directory(type_ec)) continue;
    names.push_back(name);
  }
  if (ec) {
    return Fail(camera_dir.string() + ": cannot list the images (" + ec.message() +
                              ")");
  }
  std::sort(names.begin(), names.end(), RwhecOrder);
  if (names.size() != poses.value.size()) {
    return Fail(robot_file + ": " + std::to_string(poses.value.size()) +
                              " robot poses, but " + camera_dir.string() + " holds " +
                              std::to_string(names.size()) + " images; they must match one to one");
  }
  ImageDataset dataset;
  dataset.setup = CameraSetup::kEyeInHand;
  dataset.target = target.value;
  for (size_t i = 0; i < names.size(); ++i) {
    ImageStation station;
    station.image = (fs::path("images") / cameras[0] / names[i]).string();
    station.path = (camera_dir / names[i]).string();
    station.base_from_flange = poses.value[i];
    dataset.stations.push_back(std::move(station));
  }
  ImageDataset out;
  out = std::move(dataset);
  return out;
}

// -------------------------------------------------------------- images ---

std::string StationName(const ImageDataset& dataset, size_t i) {
  return "stations[" + std::to_string(i) + "]: image " + Quote(dataset.stations[i].image);
}

// The first image whose size differs from images[0], as an error naming
// both; ok when all agree.
Check CheckSameSize(const std::vector<cv::Mat>& images,
                    const std::function<std::string(size_t)>& name) {
  for (size_t i = 1; i < images.size(); ++i) {
    if (images[i].size() != images[0].size()) {
      return Check::Fail(Status::kInvalidInput,
                         OneLine(name(i) + " is " + Dimensions(images[i].cols, images[i].rows) +
                                 " pixels, but " + name(0) + " is " +
                                 Dimensions(images[0].cols, images[0].rows) +
                                 "; all images must have the same size"));
    }
  }
  return Check::Ok();
}

Check CheckCameraSize(const CameraModel& camera, const cv::Mat& first, const std::string& name) {
  if ((camera.width != 0 || camera.height != 0) &&
      (camera.width != first.cols || camera.height != first.rows)) {
    return Check::Fail(Status::kInvalidInput,
                       OneLine("camera: image_size is " + Dimensions(camera.width, camera.height) +
                               ", but the images are " + Dimensions(first.cols, first.rows) +
                               " (" + name + ")"));
  }
  return Check::Ok();
}

}  // namespace

const char* ImageDatasetFormatToString(ImageDatasetFormat format) {
  switch (format) {
    case ImageDatasetFormat::kManifestJson:
      return "manifest-json";
    case ImageDatasetFormat::kIndustrialCalibration:
      return "industrial-calibration";
    case ImageDatasetFormat::kRwhec:
      return "rwhec";
  }
  return "";
}

ImageDatasetFormat DetectImageDatasetFormat(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return ImageDatasetFormat::kRwhec;
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".yaml" || extension == ".yml") return ImageDatasetFormat::kIndustrialCalibration;
  return ImageDatasetFormat::kManifestJson;
}

StatusOr<ImageDataset> ParseImageManifestJson(const std::string& text, const std::string& base_dir,
                                              const std::string& name) {
  const JsonFields f(name);
  if (text.size() > kMaxDatasetFileBytes) {
    return Fail(name + ": larger than the " + std::to_string(kMaxDatasetFileBytes) +
                              " bytes a data set file may have");
  }
  try {
    json doc;
    try {
      doc = json::parse(text);
    } catch (const json::exception& e) {
      return Fail(name + ": malformed JSON: " + internal::JsonErrorMessage(e));
    }
    return ParseManifestDocument(doc, base_dir, f);
  } catch (const std::exception& e) {
    return Fail(name + ": cannot read the manifest: " + e.what());
  }
}

StatusOr<ImageDataset> ParseIndustrialCalibrationYaml(const std::string& text,
                                                      const std::string& base_dir,
                                                      const std::string& name,
                                                      const TextFileReader& read_pose_file) {
  try {
    return ParseCalData(text, base_dir, YamlFields(name), read_pose_file);
  } catch (const std::exception& e) {
    return Fail(name + ": cannot read the file: " + e.what());
  }
}

StatusOr<Rigid3> ParseIndustrialCalibrationPose(const std::string& text, const std::string& name) {
  try {
    return ParsePose(text, YamlFields(name));
  } catch (const std::exception& e) {
    return Fail(name + ": cannot read the pose: " + e.what());
  }
}

StatusOr<Target> ParseRwhecCalibrationObject(const std::string& text, const std::string& name) {
  if (text.size() > kMaxDatasetFileBytes) return Fail(name + ": file too large");
  const std::vector<std::string> tokens = Tokens(text);
  double side[2] = {0.0, 0.0};
  long long count[2] = {0, 0};
  const char* side_tags[2] = {"chess_mm_height", "chess_mm_width"};
  const char* count_tags[2] = {"chess_height", "chess_width"};
  for (int k = 0; k < 2; ++k) {
    const std::optional<std::string> s = TaggedValue(tokens, side_tags[k]);
    if (!s) {
      return Fail(name + ": missing '" + side_tags[k] +
                          " <value>' (the side of a square, in the robot's length unit)");
    }
    const std::optional<double> v = ParseDouble(*s);
    if (!v || !std::isfinite(*v)) {
      return Fail(name + ": " + side_tags[k] + ": " + Quote(*s) + " is not a number");
    }
    side[k] = *v;
    const std::optional<std::string> c = TaggedValue(tokens, count_tags[k]);
    if (!c) {
      return Fail(name + ": missing '" + count_tags[k] +
                          " <value>' (inner corners per " +
                          (k == 0 ? "column" : "row") + ")");
    }
    const std::optional<long long> n = ParseInteger(*c);
    if (!n || *n < 1 || *n > kMaxGridSize) {
      return Fail(name + ": " + count_tags[k] + ": " + Quote(*c) +
                          " is not an integer from 1 to " + std::to_string(kMaxGridSize));
    }
    count[k] = *n;
  }
  if (std::abs(side[0] - side[1]) > 1e-9 * std::max(std::abs(side[0]), std::abs(side[1]))) {
    return Fail(name + ": chess_mm_height " + std::to_string(side[0]) +
                        " differs from chess_mm_width " + std::to_string(side[1]) +
                        "; only square chessboard squares are supported");
  }
  Target t;
  t.type = TargetType::kChessboard;
  t.cols = static_cast<int>(count[1]);  // findChessboardCorners patternSize (chess_width, chess_height)
  t.rows = static_cast<int>(count[0]);
  t.square = side[1];
  std::string error;
  if (!t.IsValid(&error)) return Fail(name + ": " + error);
  Target out;
  out = t;
  return out;
}

StatusOr<std::vector<Rigid3>> ParseRwhecRobotPoses(const std::string& text,
                                                   const std::string& name) {
  using Poses = std::vector<Rigid3>;
  if (text.size() > kMaxDatasetFileBytes) return Fail(name + ": file too large");
  const std::vector<std::string> tokens = Tokens(text);
  if (tokens.empty()) return Fail(name + ": empty (the count N, then N 4x4 matrices)");
  const std::optional<long long> n = ParseInteger(tokens[0]);
  if (!n || *n < 1 || *n > kMaxRwhecMatrices) {
    return Fail(name + ": the first number must be the count of matrices (1 to " +
                       std::to_string(kMaxRwhecMatrices) + "), got " + Quote(tokens[0]));
  }
  const size_t expected = 1 + 16 * static_cast<size_t>(*n);
  if (tokens.size() < expected) {
    return Fail(name + ": announces " + std::to_string(*n) + " matrices but ends in matrix[" +
                       std::to_string((tokens.size() - 1) / 16) + "] (" +
                       std::to_string(tokens.size() - 1) + " numbers, need " +
                       std::to_string(expected - 1) + ")");
  }
  if (tokens.size() > expected) {
    return Fail(name + ": announces " + std::to_string(*n) + " matrices but holds " +
                       std::to_string(tokens.size() - expected) +
                       " more numbers after them; is the count right?");
  }
  Poses out;
  out.reserve(static_cast<size_t>(*n));
  for (long long i = 0; i < *n; ++i) {
    const std::string where = name + ": matrix[" + std::to_string(i) + "]";
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        const std::string& token = tokens[1 + 16 * i + 4 * r + c];
        const std::optional<double> v = ParseDouble(token);
        if (!v) {
          return Fail(where + "[" + std::to_string(r) + "][" + std::to_string(c) + "]: " +
                             Quote(token) + " is not a number");
        }
        m(r, c) = *v;
      }
    }
    const Check valid = CheckHomogeneous(m, where);
    if (!valid.ok()) return Fail(valid.message);
    out.push_back(BaseFromFlange(m, /*flange_from_base=*/true));
  }
  return out;
}

StatusOr<ImageDataset> ReadImageDataset(const std::string& path) {
  try {
    switch (DetectImageDatasetFormat(path)) {
      case ImageDatasetFormat::kRwhec:
        return ReadRwhecDirectory(path);
      case ImageDatasetFormat::kIndustrialCalibration: {
        const StatusOr<std::string> text = ReadBoundedFile(path);
        if (!text.ok()) return Fail(text.check.message);
        const std::string base = fs::path(path).parent_path().string();
        return ParseIndustrialCalibrationYaml(text.value, base, path, ReadBoundedFile);
      }
      case ImageDatasetFormat::kManifestJson: {
        const StatusOr<std::string> text = ReadBoundedFile(path);
        if (!text.ok()) return Fail(text.check.message);
        const std::string base = path == "-" ? "" : fs::path(path).parent_path().string();
        return ParseImageManifestJson(text.value, base, path == "-" ? "<stdin>" : path);
      }
    }
  } catch (const std::exception& e) {
    return Fail(path + ": cannot read the data set: " + e.what());
  }
  return Fail(path + ": unknown format");
}

StatusOr<std::vector<cv::Mat>> LoadImages(const ImageDataset& dataset, int threads) {
  using Images = std::vector<cv::Mat>;
  const size_t n = dataset.stations.size();
  if (n == 0) return Fail("the data set has no stations");
  Images out;
  out.resize(n);
  std::vector<std::string> errors(n);
  const auto load = [&](size_t i) {
    const ImageStation& station = dataset.stations[i];
    const std::string where =
        StationName(dataset, i) +
        (station.path != station.image ? " (" + Quote(station.path) + ")" : std::string());
    std::error_code ec;
    const fs::file_status status = fs::status(station.path, ec);
    if (ec || !fs::exists(status)) {
      errors[i] = where + ": no such file";
      return;
    }
    if (!fs::is_regular_file(status)) {  // a directory, a FIFO that would block, ...
      errors[i] = where + (fs::is_directory(status) ? ": is a directory" : ": is not a regular file");
      return;
    }
    try {
      out[i] = cv::imread(station.path, cv::IMREAD_ANYCOLOR | cv::IMREAD_IGNORE_ORIENTATION);
    } catch (const std::exception&) {
      out[i] = cv::Mat();
    }
    if (out[i].empty()) {
      errors[i] = where + ": cannot be read as an image (unreadable, or not a format OpenCV decodes)";
    }
  };
  size_t workers = threads > 0 ? static_cast<size_t>(threads)
                               : std::max<size_t>(1, std::thread::hardware_concurrency());
  workers = std::min(workers, n);
  std::atomic<size_t> next{0};
  const auto work = [&] {
    for (size_t i = next++; i < n; i = next++) {
      try {
        load(i);
      } catch (const std::exception& e) {  // bad_alloc and the like: never out of a thread
        errors[i] = StationName(dataset, i) + ": " + e.what();
      }
    }
  };
  std::vector<std::thread> pool;
  for (size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();

  for (size_t i = 0; i < n; ++i) {
    if (!errors[i].empty()) return Fail(errors[i]);
  }
  const Check same = CheckSameSize(out, [&](size_t i) { return StationName(dataset, i); });
  if (!same.ok()) {
    return same;
  }
  if (dataset.camera) {
    const Check size = CheckCameraSize(*dataset.camera, out[0], StationName(dataset, 0));
    if (!size.ok()) {
      return size;
    }
  }
  return out;
}

StatusOr<CameraModel> CameraWithImageSize(const CameraModel& camera,
                                          const std::vector<cv::Mat>& images) {
  if (images.empty() || images[0].empty()) {
    return Fail("no images to take the camera's image size from");
  }
  const auto name = [](size_t i) { return "stations[" + std::to_string(i) + "]"; };
  if (const Check same = CheckSameSize(images, name); !same.ok()) return same;
  if (const Check size = CheckCameraSize(camera, images[0], name(0)); !size.ok()) return size;
  CameraModel out = camera;
  out.width = images[0].cols;
  out.height = images[0].rows;
  return out;
}

namespace internal {

StatusOr<Target> ParseTargetJson(const nlohmann::json& j, const std::string& file_name) {
  return axzb::ParseTargetJson(j, JsonFields(file_name));
}

StatusOr<CameraModel> ParseCameraJson(const nlohmann::json& j, const std::string& file_name) {
  return axzb::ParseCameraJson(j, JsonFields(file_name));
}

}  // namespace internal

}  // namespace axzb
