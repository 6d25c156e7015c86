#include "axzb/app/rwhec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <system_error>

#include <Eigen/Core>

#include "axzb/app/internal/image_json.h"
#include "axzb/app/internal/text.h"
#include "axzb/app/text_files.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"

namespace axzb {

namespace fs = std::filesystem;

namespace {

using internal::InvalidInput;
using internal::ParseDouble;
using internal::ParseInteger;
using internal::Quote;

constexpr long long kMaxRwhecMatrices = 1000000;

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

// The entries of `dir` their code lists (not '.'-files, not '~' backups)
// that are folders (`folders`) or files whose name does not end in "txt".
StatusOr<std::vector<std::string>> RwhecEntries(const fs::path& dir, bool folders,
                                                const std::string& what) {
  std::error_code ec;
  std::vector<std::string> names;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.' || name.back() == '~') continue;
    std::error_code type_ec;
    const bool is_folder = it->is_directory(type_ec);
    if (folders != is_folder || (!folders && internal::EndsWith(name, "txt"))) continue;
    names.push_back(name);
  }
  if (ec) return InvalidInput(dir.string() + ": cannot list " + what + " (" + ec.message() + ")");
  std::sort(names.begin(), names.end(), RwhecOrder);
  return names;
}

// The one camera folder under DIR/images.
StatusOr<std::string> RwhecCamera(const fs::path& images) {
  const StatusOr<std::vector<std::string>> cameras =
      RwhecEntries(images, /*folders=*/true, "the folder of camera folders");
  if (!cameras.ok()) return cameras.check;
  if (cameras.value.size() == 1) return cameras.value[0];
  std::string list;
  for (const std::string& c : cameras.value) list += (list.empty() ? "" : ", ") + Quote(c);
  return InvalidInput(
      images.string() + ": " +
      (cameras.value.empty() ? std::string("no camera folder (images/camera0/ with the images)")
                             : std::to_string(cameras.value.size()) + " camera folders (" + list +
                                   "); only data sets with one camera are supported"));
}

}  // namespace

StatusOr<Target> ParseRwhecCalibrationObject(const std::string& text, const std::string& name) {
  if (text.size() > kMaxDatasetFileBytes) return InvalidInput(name + ": file too large");
  const std::vector<std::string> tokens = internal::Tokens(text);
  double side[2] = {0.0, 0.0};
  long long count[2] = {0, 0};
  const char* side_tags[2] = {"chess_mm_height", "chess_mm_width"};
  const char* count_tags[2] = {"chess_height", "chess_width"};
  for (int k = 0; k < 2; ++k) {
    const std::optional<std::string> s = TaggedValue(tokens, side_tags[k]);
    if (!s) {
      return InvalidInput(name + ": missing '" + side_tags[k] +
                          " <value>' (the side of a square, in the robot's length unit)");
    }
    const std::optional<double> v = ParseDouble(*s);
    if (!v || !std::isfinite(*v)) {
      return InvalidInput(name + ": " + side_tags[k] + ": " + Quote(*s) + " is not a number");
    }
    side[k] = *v;
    const std::optional<std::string> c = TaggedValue(tokens, count_tags[k]);
    if (!c) {
      return InvalidInput(name + ": missing '" + count_tags[k] + " <value>' (inner corners per " +
                          (k == 0 ? "column" : "row") + ")");
    }
    const std::optional<long long> n = ParseInteger(*c);
    if (!n || *n < 1 || *n > internal::kMaxGridSize) {
      return InvalidInput(name + ": " + count_tags[k] + ": " + Quote(*c) +
                          " is not an integer from 1 to " + std::to_string(internal::kMaxGridSize));
    }
    count[k] = *n;
  }
  if (std::abs(side[0] - side[1]) > 1e-9 * std::max(std::abs(side[0]), std::abs(side[1]))) {
    return InvalidInput(name + ": chess_mm_height " + std::to_string(side[0]) +
                        " differs from chess_mm_width " + std::to_string(side[1]) +
                        "; only square chessboard squares are supported");
  }
  Target t;
  t.type = TargetType::kChessboard;
  t.cols = static_cast<int>(count[1]);  // findChessboardCorners patternSize (chess_width, chess_height)
  t.rows = static_cast<int>(count[0]);
  t.square = side[1];
  std::string error;
  if (!t.IsValid(&error)) return InvalidInput(name + ": " + error);
  return t;
}

StatusOr<std::vector<Rigid3>> ParseRwhecRobotPoses(const std::string& text,
                                                   const std::string& name) {
  if (text.size() > kMaxDatasetFileBytes) return InvalidInput(name + ": file too large");
  const std::vector<std::string> tokens = internal::Tokens(text);
  if (tokens.empty()) return InvalidInput(name + ": empty (the count N, then N 4x4 matrices)");
  const std::optional<long long> n = ParseInteger(tokens[0]);
  if (!n || *n < 1 || *n > kMaxRwhecMatrices) {
    return InvalidInput(name + ": the first number must be the count of matrices (1 to " +
                        std::to_string(kMaxRwhecMatrices) + "), got " + Quote(tokens[0]));
  }
  const size_t expected = 1 + 16 * static_cast<size_t>(*n);
  if (tokens.size() < expected) {
    return InvalidInput(name + ": announces " + std::to_string(*n) + " matrices but ends in matrix[" +
                        std::to_string((tokens.size() - 1) / 16) + "] (" +
                        std::to_string(tokens.size() - 1) + " numbers, need " +
                        std::to_string(expected - 1) + ")");
  }
  if (tokens.size() > expected) {
    return InvalidInput(name + ": announces " + std::to_string(*n) + " matrices but holds " +
                        std::to_string(tokens.size() - expected) +
                        " more numbers after them; is the count right?");
  }
  std::vector<Rigid3> out;
  out.reserve(static_cast<size_t>(*n));
  for (long long i = 0; i < *n; ++i) {
    const std::string where = name + ": matrix[" + std::to_string(i) + "]";
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        const std::string& token = tokens[1 + 16 * i + 4 * r + c];
        const std::optional<double> v = ParseDouble(token);
        if (!v) {
          return InvalidInput(where + "[" + std::to_string(r) + "][" + std::to_string(c) + "]: " +
                              Quote(token) + " is not a number");
        }
        m(r, c) = *v;
      }
    }
    const Check valid = CheckHomogeneous(m, where);
    if (!valid.ok()) return InvalidInput(valid.message);
    // flange_from_base, snapped onto SO(3), then inverted.
    out.push_back(Rigid3(ProjectToSO3(m.topLeftCorner<3, 3>()), m.topRightCorner<3, 1>()).Inverse());
  }
  return out;
}

StatusOr<ImageDataset> ReadRwhecDirectory(const std::string& dir) {
  const fs::path root(dir);
  const std::string object_file = (root / "calibration_object.txt").string();
  const std::string robot_file = (root / "robot_cali.txt").string();
  const StatusOr<std::string> object_text = ReadDatasetFile(object_file);
  if (!object_text.ok()) return InvalidInput(dir + ": RWHEC data set: " + object_text.check.message);
  const StatusOr<Target> target = ParseRwhecCalibrationObject(object_text.value, object_file);
  if (!target.ok()) return target.check;
  const StatusOr<std::string> robot_text = ReadDatasetFile(robot_file);
  if (!robot_text.ok()) return InvalidInput(dir + ": RWHEC data set: " + robot_text.check.message);
  const StatusOr<std::vector<Rigid3>> poses = ParseRwhecRobotPoses(robot_text.value, robot_file);
  if (!poses.ok()) return poses.check;

  const fs::path images = root / "images";
  const StatusOr<std::string> camera = RwhecCamera(images);
  if (!camera.ok()) return camera.check;
  const fs::path camera_dir = images / camera.value;
  const StatusOr<std::vector<std::string>> names =
      RwhecEntries(camera_dir, /*folders=*/false, "the images");
  if (!names.ok()) return names.check;
  if (names.value.size() != poses.value.size()) {
    return InvalidInput(robot_file + ": " + std::to_string(poses.value.size()) +
                        " robot poses, but " + camera_dir.string() + " holds " +
                        std::to_string(names.value.size()) + " images; they must match one to one");
  }
  ImageDataset dataset;
  dataset.setup = CameraSetup::kEyeInHand;
  dataset.target = target.value;
  for (size_t i = 0; i < names.value.size(); ++i) {
    ImageStation station;
    station.image = (fs::path("images") / camera.value / names.value[i]).string();
    station.path = (camera_dir / names.value[i]).string();
    station.base_from_flange = poses.value[i];
    dataset.stations.push_back(std::move(station));
  }
  return dataset;
}

}  // namespace axzb
