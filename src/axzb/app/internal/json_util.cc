#include "axzb/app/internal/json_util.h"

#include "axzb/core/validate.h"

namespace axzb::internal {

using nlohmann::json;

StatusOr<Eigen::Matrix4d> ParseMatrix4Json(const json& j, const std::string& where) {
  Eigen::Matrix4d out;
  const auto invalid = [](const std::string& m) { return Check::Fail(Status::kInvalidInput, m); };
  const std::string shape = where + ": must be a 4x4 array of numbers (row-major, [[r11, r12, r13, t1], ...])";
  if (!j.is_array() || j.size() != 4) {
    return invalid(shape + (j.is_array() ? ", got " + std::to_string(j.size()) + " rows" : ""));
  }
  for (int r = 0; r < 4; ++r) {
    const json& row = j[r];
    if (!row.is_array() || row.size() != 4) {
      return invalid(shape + ", row " + std::to_string(r) +
                          (row.is_array() ? " has " + std::to_string(row.size()) + " entries"
                                          : " is not an array"));
    }
    for (int c = 0; c < 4; ++c) {
      if (!row[c].is_number()) {
        return invalid(where + "[" + std::to_string(r) + "][" + std::to_string(c) +
                            "]: must be a number, got " + std::string(row[c].type_name()));
      }
      out(r, c) = row[c].get<double>();
    }
  }
  const Check homogeneous = CheckHomogeneous(out, where);
  if (!homogeneous.ok()) return homogeneous;
  return out;
}

std::string JsonErrorMessage(const json::exception& e) {
  std::string what = e.what();
  const size_t bracket = what.find("] ");
  if (what.rfind("[json.exception", 0) == 0 && bracket != std::string::npos) {
    what = what.substr(bracket + 2);
  }
  return what;
}

}  // namespace axzb::internal
