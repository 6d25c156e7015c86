#include "axzb/app/calibration_file.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "axzb/app/internal/json_fields.h"
#include "axzb/app/internal/json_values.h"
#include "axzb/app/internal/text.h"
#include "axzb/app/pose_json.h"

namespace axzb {

using nlohmann::json;
using internal::JsonFields;

namespace {

using Matrix12d = Eigen::Matrix<double, 12, 12>;

// The noise: a top-level "noise" (an input file), else the diagnostics'.
StatusOr<std::optional<NoiseModel>> ParseFileNoise(const json& doc, const JsonFields& f) {
  json noise;
  if (doc.contains("noise") && !doc["noise"].is_null()) {
    noise = doc["noise"];
  } else if (doc.contains("diagnostics") && doc["diagnostics"].is_object() &&
             doc["diagnostics"].contains("noise")) {
    noise = doc["diagnostics"]["noise"];
    if (noise.is_object()) noise.erase("estimated");
  }
  if (noise.is_null()) return std::optional<NoiseModel>();
  const StatusOr<NoiseModel> model = internal::ParseNoiseModelJson(noise);
  if (!model.ok()) return f.Wrap(model.check);
  return std::optional<NoiseModel>(model.value);
}

StatusOr<Matrix12d> ParseCovarianceJson(const json& cov, const JsonFields& f) {
  const std::string where = "uncertainty.covariance";
  if (!cov.is_array() || cov.size() != 12) return f.Error(where, "must be 12 x 12");
  Matrix12d C;
  for (int i = 0; i < 12; ++i) {
    const std::string row = where + "[" + std::to_string(i) + "]";
    if (!cov[i].is_array() || cov[i].size() != 12) return f.Error(row, "must have 12 numbers");
    for (int j = 0; j < 12; ++j) {
      if (!cov[i][j].is_number() || !std::isfinite(cov[i][j].get<double>())) {
        return f.Error(row + "[" + std::to_string(j) + "]", "must be a finite number");
      }
      C(i, j) = cov[i][j].get<double>();
    }
  }
  return C;
}

StatusOr<CalibrationFile> ParseCalibrationDocument(const json& doc, const JsonFields& f) {
  if (!doc.is_object()) return f.Error("", "the top level must be a JSON object (calibrate's output)");
  CalibrationFile c;
  for (const char* key : {"X", "Z"}) {
    if (doc.find(key) == doc.end()) return f.Error(key, "missing (a 4x4 rigid transform)");
    const StatusOr<Rigid3> t = internal::ParseRigidJson(doc[key], key);
    if (!t.ok()) return f.Wrap(t.check);
    (key[0] == 'X' ? c.X : c.Z) = t.value;
  }
  const StatusOr<std::optional<NoiseModel>> noise = ParseFileNoise(doc, f);
  if (!noise.ok()) return noise.check;
  c.noise = noise.value;
  if (doc.contains("uncertainty") && doc["uncertainty"].is_object() &&
      doc["uncertainty"].contains("covariance")) {
    const StatusOr<Matrix12d> C = ParseCovarianceJson(doc["uncertainty"]["covariance"], f);
    if (!C.ok()) return C.check;
    c.covariance = C.value;
  }
  if (doc.contains("units") && doc["units"].is_string()) c.units = doc["units"].get<std::string>();
  return c;
}

}  // namespace

StatusOr<CalibrationFile> ParseCalibrationJson(const std::string& text, const std::string& name) {
  const JsonFields f(name);
  const StatusOr<json> doc = f.Parse(text);
  if (!doc.ok()) return doc.check;
  return ParseCalibrationDocument(doc.value, f);
}

StatusOr<UpdateInput> ParseUpdateInput(const std::string& calibration_text,
                                       const std::string& calibration_name,
                                       const std::string& data_text, const std::string& data_name) {
  const StatusOr<CalibrationFile> file = ParseCalibrationJson(calibration_text, calibration_name);
  if (!file.ok()) return file.check;
  const JsonFields f(calibration_name);
  if (!file.value.noise) return f.Error("noise", "missing (no noise model)");
  if (!file.value.covariance) {
    return f.Error("uncertainty.covariance", "missing (calibrate with --method ml writes it)");
  }
  StatusOr<IncrementalCalibration> state = IncrementalCalibration::FromCovariance(
      file.value.X, file.value.Z, *file.value.noise, *file.value.covariance);
  if (!state.ok()) return f.Wrap(state.check);
  StatusOr<Problem> data = ParseProblemJson(data_text);
  if (!data.ok()) return internal::WithPrefix(data_name, data.check);
  return UpdateInput{std::move(state.value), std::move(data.value.pairs)};
}

std::string IncrementalToJson(const IncrementalCalibration& state, int stations_added) {
  json out;
  out["method"] = "incremental";
  out["X"] = internal::RigidToJson(state.X());
  out["Z"] = internal::RigidToJson(state.Z());
  out["noise"] = internal::NoiseModelToJson(state.noise());
  const StatusOr<Uncertainty> u = state.uncertainty();
  if (u.ok()) out["uncertainty"] = internal::UncertaintyToJson(u.value);
  out["stations_added"] = stations_added;
  out["gauss_newton_steps"] = state.gauss_newton_steps();
  return out.dump(2) + "\n";
}

}  // namespace axzb
