#include "axzb/app/internal/json_values.h"

#include <cmath>

#include "axzb/app/internal/json_fields.h"
#include "axzb/app/internal/text.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"

namespace axzb::internal {

using nlohmann::json;

StatusOr<Eigen::Matrix4d> ParseMatrix4Json(const json& j, const std::string& where) {
  Eigen::Matrix4d out;
  const std::string shape =
      where + ": must be a 4x4 array of numbers (row-major, [[r11, r12, r13, t1], ...])";
  if (!j.is_array() || j.size() != 4) {
    return InvalidInput(shape + (j.is_array() ? ", got " + std::to_string(j.size()) + " rows" : ""));
  }
  for (int r = 0; r < 4; ++r) {
    const json& row = j[r];
    if (!row.is_array() || row.size() != 4) {
      return InvalidInput(shape + ", row " + std::to_string(r) +
                          (row.is_array() ? " has " + std::to_string(row.size()) + " entries"
                                          : " is not an array"));
    }
    for (int c = 0; c < 4; ++c) {
      if (!row[c].is_number()) {
        return InvalidInput(where + "[" + std::to_string(r) + "][" + std::to_string(c) +
                            "]: must be a number, got " + std::string(row[c].type_name()));
      }
      out(r, c) = row[c].get<double>();
    }
  }
  const Check homogeneous = CheckHomogeneous(out, where);
  if (!homogeneous.ok()) return homogeneous;
  return out;
}

StatusOr<Rigid3> ParseRigidJson(const json& j, const std::string& where) {
  const StatusOr<Eigen::Matrix4d> m = ParseMatrix4Json(j, where);
  if (!m.ok()) return m.check;
  return Rigid3(ProjectToSO3(m.value.topLeftCorner<3, 3>()), m.value.topRightCorner<3, 1>());
}

StatusOr<NoiseLevel> ParseNoiseLevelJson(const json& j, const std::string& where) {
  const JsonFields f("");
  if (!j.is_object()) {
    return f.Error(where, "must be an object {\"rotation_deg\": s, \"translation\": s}");
  }
  double values[2] = {0.0, 0.0};
  const char* keys[2] = {"rotation_deg", "translation"};
  for (int k = 0; k < 2; ++k) {
    const std::string at = JsonFields::Path(where, keys[k]);
    const auto it = j.find(keys[k]);
    if (it == j.end() || !it->is_number()) return f.Error(at, "missing or not a number");
    values[k] = it->get<double>();
    if (!std::isfinite(values[k]) || values[k] < 0.0) {
      return f.Error(at, "must be a finite number >= 0");
    }
  }
  NoiseLevel out;
  out.rotation_rad = values[0] * kRadPerDeg;
  out.translation = values[1];
  return out;
}

StatusOr<NoiseModel> ParseNoiseModelJson(const json& noise) {
  if (!noise.is_object()) {
    return InvalidInput("noise: must be an object {\"A\": {...}, \"B\": {...}}");
  }
  NoiseModel out;
  for (const char* side : {"A", "B"}) {
    const auto s = noise.find(side);
    if (s == noise.end()) continue;  // a side left out is exact
    const StatusOr<NoiseLevel> level = ParseNoiseLevelJson(*s, std::string("noise.") + side);
    if (!level.ok()) return level.check;
    (side[0] == 'A' ? out.A : out.B) = level.value;
  }
  return out;
}

json MatrixToJson(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

json RigidToJson(const Rigid3& t) { return MatrixToJson(t.ToMatrix()); }

json Vector3ToJson(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json NoiseLevelToJson(const NoiseLevel& level) {
  return {{"rotation_deg", level.rotation_rad * kDegPerRad}, {"translation", level.translation}};
}

json NoiseModelToJson(const NoiseModel& noise) {
  return {{"A", NoiseLevelToJson(noise.A)}, {"B", NoiseLevelToJson(noise.B)}};
}

json ErrorLevelsToJson(double x_rotation_deg, double x_translation, double z_rotation_deg,
                       double z_translation) {
  return {{"X", {{"rotation_deg", x_rotation_deg}, {"translation", x_translation}}},
          {"Z", {{"rotation_deg", z_rotation_deg}, {"translation", z_translation}}}};
}

json UncertaintyLevelsToJson(const Uncertainty& u) {
  return ErrorLevelsToJson(u.x_rotation_deg(), u.x_translation(), u.z_rotation_deg(), u.z_translation());
}

json UncertaintyToJson(const Uncertainty& u) {
  json out = UncertaintyLevelsToJson(u);
  out["covariance"] = MatrixToJson(u.covariance);
  return out;
}

}  // namespace axzb::internal
