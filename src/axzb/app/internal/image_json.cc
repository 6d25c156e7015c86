#include "axzb/app/internal/image_json.h"

#include <cstdint>
#include <optional>
#include <string>

#include "axzb/app/internal/json_values.h"
#include "axzb/app/internal/text.h"

namespace axzb::internal {

using nlohmann::json;

namespace {

// The ChArUco board's dictionary: OpenCV's name, or its integer id.
StatusOr<std::string> ParseDictionaryJson(const json& j, const JsonFields& f) {
  const auto d = j.find("dictionary");
  if (d == j.end()) {
    return f.Error("target.dictionary", "missing (OpenCV's name, e.g. \"DICT_6X6_250\")");
  }
  if (d->is_string()) return d->get<std::string>();
  if (!d->is_number_integer()) {
    return f.Error("target.dictionary", "must be OpenCV's dictionary name (\"DICT_6X6_250\") or id");
  }
  std::optional<std::string> name;
  if (d->is_number_unsigned() && d->get<uint64_t>() <= 1000) {
    name = ArucoDictionaryName(static_cast<int>(d->get<uint64_t>()));
  }
  if (!name) {
    return f.Error("target.dictionary",
                   "not one of OpenCV's predefined dictionary ids (0 = DICT_4X4_50 "
                   "... 20 = DICT_APRILTAG_36h11)");
  }
  return *name;
}

}  // namespace

StatusOr<Target> ParseTargetJson(const json& j, const JsonFields& f) {
  if (!j.is_object()) return f.Error("target", "must be an object {\"type\": \"chessboard\", ...}");
  const StatusOr<std::string> type_name =
      f.String(j, "type", "target", "a string: chessboard, charuco, circles or acircles");
  if (!type_name.ok()) return type_name.check;
  const std::optional<TargetType> type = StringToTargetType(type_name.value);
  if (!type) return f.Unsupported("target.type", type_name.value, "chessboard, charuco, circles, acircles");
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
    const StatusOr<std::string> dictionary = ParseDictionaryJson(j, f);
    if (!dictionary.ok()) return dictionary.check;
    t.squares_x = static_cast<int>(sx.value);
    t.squares_y = static_cast<int>(sy.value);
    t.marker = marker.value;
    t.dictionary = dictionary.value;
  } else {
    const StatusOr<long long> cols = f.Integer(j, "cols", "target", 1, kMaxGridSize);
    if (!cols.ok()) return cols.check;
    const StatusOr<long long> rows = f.Integer(j, "rows", "target", 1, kMaxGridSize);
    if (!rows.ok()) return rows.check;
    t.cols = static_cast<int>(cols.value);
    t.rows = static_cast<int>(rows.value);
  }
  std::string error;
  if (!t.IsValid(&error)) return f.Error("", error);
  return t;
}

Check CheckCameraWithoutSize(const CameraModel& camera) {
  CameraModel c = camera;
  if (c.width == 0 && c.height == 0) c.width = c.height = 1;
  std::string error;
  if (!c.IsValid(&error)) return InvalidInput(error);
  return Check::Ok();
}

StatusOr<CameraModel> ParseCameraJson(const json& j, const JsonFields& f) {
  if (!j.is_object()) {
    return f.Error("camera", "must be an object {\"K\": 3x3, \"dist\": [...], \"image_size\": [w, h]}");
  }
  CameraModel camera;
  const auto K = j.find("K");
  if (K == j.end()) return f.Error("camera.K", "missing (3x3 array of numbers)");
  if (!K->is_array() || K->size() != 3) return f.Error("camera.K", "must be a 3x3 array of numbers");
  for (int r = 0; r < 3; ++r) {
    const json& row = (*K)[r];
    const std::string at = "camera.K[" + std::to_string(r) + "]";
    if (!row.is_array() || row.size() != 3) return f.Error(at, "must be an array of 3 numbers");
    for (int c = 0; c < 3; ++c) {
      if (!row[c].is_number()) return f.Error(at + "[" + std::to_string(c) + "]", "must be a number");
      camera.K(r, c) = row[c].get<double>();
    }
  }
  const auto dist = j.find("dist");
  if (dist != j.end() && !dist->is_null()) {
    if (!dist->is_array()) return f.Error("camera.dist", "must be an array of numbers (OpenCV's order)");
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
  if (!valid.ok()) return f.Wrap(valid);
  return camera;
}

json TargetToJson(const Target& t) {
  json out = {{"type", TargetTypeToString(t.type)}, {"square", t.square}};
  if (t.type == TargetType::kCharuco) {
    out["squares_x"] = t.squares_x;
    out["squares_y"] = t.squares_y;
    out["marker"] = t.marker;
    out["dictionary"] = t.dictionary;
  } else {
    out["cols"] = t.cols;
    out["rows"] = t.rows;
  }
  return out;
}

json CameraToJson(const CameraModel& camera) {
  return {{"K", MatrixToJson(camera.K)}, {"dist", camera.dist}, {"image_size", {camera.width, camera.height}}};
}

}  // namespace axzb::internal
