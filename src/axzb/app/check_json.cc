#include "axzb/app/check_json.h"

#include <nlohmann/json.hpp>

#include "axzb/app/calibration_file.h"
#include "axzb/app/internal/text.h"
#include "axzb/app/pose_json.h"

namespace axzb {

using nlohmann::json;

namespace {

// The top-level "units" string of a JSON document (simulate writes one);
// empty when there is none or the text is not JSON.
std::string UnitsOfJson(const std::string& text) {
  const json doc = json::parse(text, nullptr, false);
  if (doc.is_object() && doc.contains("units") && doc["units"].is_string()) {
    return doc["units"].get<std::string>();
  }
  return "";
}

json ChangeTestToJson(const ChangeTest& t) {
  json change = json::array();
  for (int k = 0; k < 6; ++k) change.push_back(t.change(k));
  return {{"changed", t.changed},         {"rotation_deg", t.rotation_deg},
          {"translation", t.translation}, {"change", change},
          {"statistic", t.statistic},     {"threshold", t.threshold},
          {"p_value", t.p_value}};
}

}  // namespace

StatusOr<CheckInput> ParseCheckInput(const std::string& calibration_text,
                                     const std::string& calibration_name,
                                     const std::string& data_text, const std::string& data_name,
                                     const DriftOptions& options) {
  const StatusOr<CalibrationFile> file = ParseCalibrationJson(calibration_text, calibration_name);
  if (!file.ok()) return file.check;
  StatusOr<Problem> data = ParseProblemJson(data_text);
  if (!data.ok()) return internal::WithPrefix(data_name, data.check);
  CheckInput out;
  out.calibration.X = file.value.X;
  out.calibration.Z = file.value.Z;
  out.calibration.covariance = file.value.covariance;
  if (data.value.noise) {
    out.calibration.noise = *data.value.noise;
  } else if (file.value.noise) {
    out.calibration.noise = *file.value.noise;
  } else {
    return internal::InvalidInput(data_name + ": noise: missing, and " + calibration_name +
                                  " has none (the check needs the noise model)");
  }
  if (!out.calibration.covariance) {
    out.warnings.push_back(calibration_name +
                           " has no uncertainty.covariance; the calibration is taken as exact");
  }
  out.pairs = std::move(data.value.pairs);
  out.options = options;
  out.options.length_unit = file.value.units.empty() ? UnitsOfJson(data_text) : file.value.units;
  return out;
}

std::string DriftReportToJson(const DriftReport& report) {
  json out;
  out["consistent"] = report.consistent;
  out["verdict"] = report.verdict;
  out["change_estimated"] = report.change_estimated;
  if (report.change_estimated) {
    out["X"] = ChangeTestToJson(report.X);
    out["Z"] = ChangeTestToJson(report.Z);
  }
  out["joint"] = {{"statistic", report.joint_statistic},
                  {"dof", 6 * report.stations.size()},
                  {"p_value", report.joint_p_value}};
  json stations = json::array();
  for (size_t i = 0; i < report.stations.size(); ++i) {
    const StationDrift& s = report.stations[i];
    stations.push_back({{"index", i},
                        {"consistent", s.consistent},
                        {"mahalanobis_squared", s.mahalanobis_squared},
                        {"p_value", s.p_value},
                        {"rotation_deg", s.rotation_deg},
                        {"translation", s.translation}});
  }
  out["stations"] = stations;
  return out.dump(2) + "\n";
}

}  // namespace axzb
