// JSON helpers shared by the app layer's readers (json_io.cc,
// image_dataset_io.cc); internal, not installed.
#ifndef AXZB_APP_INTERNAL_JSON_UTIL_H_
#define AXZB_APP_INTERNAL_JSON_UTIL_H_

#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "axzb/core/status.h"

namespace axzb::internal {

// A 4x4 homogeneous matrix from a row-major nested array of numbers, checked
// by CheckHomogeneous (validate.h). Messages start with `where`
// ("pairs[2].B", "stations[4].robot").
StatusOr<Eigen::Matrix4d> ParseMatrix4Json(const nlohmann::json& j, const std::string& where);

// nlohmann's message without its "[json.exception.parse_error.101] " prefix.
std::string JsonErrorMessage(const nlohmann::json::exception& e);

}  // namespace axzb::internal

#endif  // AXZB_APP_INTERNAL_JSON_UTIL_H_
