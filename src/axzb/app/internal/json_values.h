// The JSON form of the pose-level values every format shares, one reader
// and one writer for each kind; internal, not installed. Readers' messages
// start with `where` (callers put the file in front: JsonFields::Wrap).
//
//   4x4 transform   [[r11, r12, r13, t1], ..., [0, 0, 0, 1]], row-major
//   noise level     {"rotation_deg": s, "translation": s}, per axis
//   noise model     {"A": level, "B": level}, a side left out is exact
//   uncertainty     {"X": level, "Z": level[, "covariance": 12x12]}
//   matrix          row-major nested arrays (any size)
#ifndef AXZB_APP_INTERNAL_JSON_VALUES_H_
#define AXZB_APP_INTERNAL_JSON_VALUES_H_

#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/model/uncertainty.h"

namespace axzb::internal {

// A 4x4 homogeneous matrix, checked by CheckHomogeneous (validate.h): "<where>:
// must be a 4x4 array of numbers ...", "<where>[1][2]: must be a number".
StatusOr<Eigen::Matrix4d> ParseMatrix4Json(const nlohmann::json& j, const std::string& where);

// A rigid transform: ParseMatrix4Json, its rotation then snapped onto SO(3)
// (ProjectToSO3), so that it is a proper rigid transform.
StatusOr<Rigid3> ParseRigidJson(const nlohmann::json& j, const std::string& where);

// A noise level {"rotation_deg", "translation"}, finite and >= 0:
// "<where>.translation: missing or not a number".
StatusOr<NoiseLevel> ParseNoiseLevelJson(const nlohmann::json& j, const std::string& where);

// The noise model, messages under "noise" ("noise.A.translation: ...").
StatusOr<NoiseModel> ParseNoiseModelJson(const nlohmann::json& j);

nlohmann::json MatrixToJson(const Eigen::MatrixXd& m);
nlohmann::json RigidToJson(const Rigid3& t);
nlohmann::json Vector3ToJson(const Eigen::Vector3d& v);
nlohmann::json NoiseLevelToJson(const NoiseLevel& level);
nlohmann::json NoiseModelToJson(const NoiseModel& noise);
// {"X": {"rotation_deg", "translation"}, "Z": {...}}: RMS errors of X and Z.
nlohmann::json ErrorLevelsToJson(double x_rotation_deg, double x_translation,
                                 double z_rotation_deg, double z_translation);
// The expected RMS errors of an uncertainty (uncertainty.h), as above.
nlohmann::json UncertaintyLevelsToJson(const Uncertainty& u);
// The levels and the 12 x 12 "covariance" (w_X, v_X, w_Z, v_Z).
nlohmann::json UncertaintyToJson(const Uncertainty& u);

}  // namespace axzb::internal

#endif  // AXZB_APP_INTERNAL_JSON_VALUES_H_
