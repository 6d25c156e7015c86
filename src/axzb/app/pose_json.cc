#include "axzb/app/pose_json.h"

#include <nlohmann/json.hpp>

#include "axzb/app/internal/json_fields.h"
#include "axzb/app/internal/json_values.h"
#include "axzb/core/so3.h"
#include "axzb/model/metrics.h"

namespace axzb {

using nlohmann::json;
using internal::JsonFields;
using internal::MatrixToJson;
using internal::NoiseModelToJson;
using internal::RigidToJson;
using internal::Vector3ToJson;

namespace {

// CONTRACT.md's keys, then what the certificate did.
json CertificateToJson(const Certificate& c) {
  const CertificateDetails& d = c.details;
  return {{"certified", c.certified},
          {"objective", c.objective},
          {"lower_bound", c.lower_bound},
          {"X", MatrixToJson(c.X.ToMatrix())},
          {"Z", MatrixToJson(c.Z.ToMatrix())},
          {"seconds", c.seconds},
          {"gap", c.gap()},
          {"source", CertificateSourceToString(d.source)},
          {"fast_path_certified", d.fast_certified},
          {"relaxation_solved", d.relaxation_solved},
          {"candidate_objective", d.candidate_objective},
          {"rotation_weight", c.rotation_weight},
          {"translation_weight", c.translation_weight},
          {"noise_estimated", c.noise_estimated}};
}

json RotationDeterminationToJson(const RotationDetermination& r) {
  json out;
  out["worst_sigma_deg"] = r.worst_sigma_deg;
  out["best_sigma_deg"] = r.best_sigma_deg;
  out["worst_axis"] = Vector3ToJson(r.worst_axis);
  out["ratio"] = r.ratio;
  return out;
}

// Infinite values (a singular information matrix) are written as null.
json DiagnosticsToJson(const Diagnostics& d) {
  json out;
  out["num_pairs"] = d.num_pairs;
  out["num_used"] = d.num_used;
  out["max_relative_rotation_deg"] = d.max_relative_rotation_deg;
  out["min_relative_rotation_deg"] = d.min_relative_rotation_deg;
  out["rotation_spread_deg"] = Vector3ToJson(d.rotation_spread_deg);
  out["axis_spread_deg"] = d.axis_spread_deg;
  out["dominant_axis"] = Vector3ToJson(d.dominant_axis);
  out["information_condition"] = d.information_condition;
  out["X"] = RotationDeterminationToJson(d.X);
  out["Z"] = RotationDeterminationToJson(d.Z);
  out["noise"] = NoiseModelToJson(d.noise);
  out["noise"]["estimated"] = d.noise_estimated;
  out["rms_rotation_deg"] = d.rms.rotation_deg;
  out["rms_translation"] = d.rms.translation;
  out["whitened_residuals"] = d.whitened;
  out["median_whitened_residual"] = d.median_whitened;
  out["noise_model_ratio"] = d.noise_model_ratio;
  out["convention"] = {{"as_given", d.convention.as_given},
                       {"invert_A", d.convention.invert_A},
                       {"invert_B", d.convention.invert_B}};
  return out;
}

}  // namespace

StatusOr<Problem> ParseProblemJson(const std::string& text) {
  const JsonFields f("");
  const StatusOr<json> parsed = f.Parse(text);
  if (!parsed.ok()) return parsed.check;
  const json& doc = parsed.value;
  if (!doc.is_object()) {
    return f.Error("input", "the top level must be a JSON object with a \"pairs\" array");
  }
  const auto pairs = doc.find("pairs");
  if (pairs == doc.end() || !pairs->is_array()) {
    return f.Error("input", "missing \"pairs\": an array of {\"A\": 4x4, \"B\": 4x4}");
  }
  Problem out;
  for (size_t i = 0; i < pairs->size(); ++i) {
    const json& p = (*pairs)[i];
    const std::string where = "pairs[" + std::to_string(i) + "]";
    if (!p.is_object()) return f.Error(where, "must be an object {\"A\": 4x4, \"B\": 4x4}");
    PosePair pair;
    for (const char* key : {"A", "B"}) {
      const auto m = p.find(key);
      if (m == p.end()) return f.Error(where, std::string("missing \"") + key + "\"");
      // As given (Calibrate snaps the rotations onto SO(3) itself).
      const StatusOr<Eigen::Matrix4d> matrix = internal::ParseMatrix4Json(*m, where + "." + key);
      if (!matrix.ok()) return matrix.check;
      (key[0] == 'A' ? pair.A : pair.B) = Rigid3::FromMatrix(matrix.value);
    }
    out.pairs.push_back(pair);
  }
  const auto noise = doc.find("noise");
  if (noise != doc.end() && !noise->is_null()) {
    const StatusOr<NoiseModel> model = internal::ParseNoiseModelJson(*noise);
    if (!model.ok()) return model.check;
    out.noise = model.value;
  }
  return out;
}

StatusOr<NoiseModel> ParseNoiseJson(const std::string& text) {
  const StatusOr<json> doc = JsonFields("noise").Parse(text);
  if (!doc.ok()) return doc.check;
  return internal::ParseNoiseModelJson(doc.value);
}

std::string ReportToJson(const CalibrationReport& report, Method method) {
  const CalibrationResult& r = report.result;
  json out;
  out["method"] = MethodToString(method);
  out["status"] = StatusToString(r.status);
  out["X"] = RigidToJson(r.X);
  out["Z"] = RigidToJson(r.Z);
  out["solve_seconds"] = report.solve_seconds;
  const PairResidual rms = RmsResidual(r.residuals);
  json per_pair = json::array();
  for (const PairResidual& p : r.residuals) {
    per_pair.push_back({{"rotation_deg", p.rotation_deg}, {"translation", p.translation}});
  }
  out["residuals"] = {{"rms_rotation_deg", rms.rotation_deg},
                      {"rms_translation", rms.translation},
                      {"pairs", per_pair}};
  out["info"] = json::object();
  for (const SummaryField& field : SummaryFields(r.summary)) out["info"][field.name] = field.value;
  if (r.robust) {
    for (const SummaryField& field : r.robust->Fields()) out["info"][field.name] = field.value;
  }
  out["warnings"] = r.warnings;
  out["diagnostics"] = DiagnosticsToJson(report.diagnostics);
  if (r.inliers) out["inliers"] = *r.inliers;
  if (r.uncertainty) out["uncertainty"] = internal::UncertaintyToJson(*r.uncertainty);
  if (report.certificate) out["certificate"] = CertificateToJson(*report.certificate);
  return out.dump(2) + "\n";
}

std::string SimulationToJson(const Simulation& simulation, const SimulationOptions& options,
                             double unit_scale, const std::string& unit_name,
                             const std::vector<bool>& outliers) {
  json pairs = json::array();
  for (const PosePair& pair : ScaleTranslations(simulation.problem.pairs, unit_scale)) {
    pairs.push_back({{"A", RigidToJson(pair.A)}, {"B", RigidToJson(pair.B)}});
  }
  const auto scaled = [unit_scale](Rigid3 t) {
    t.translation *= unit_scale;
    return t;
  };
  json out;
  out["pairs"] = pairs;
  if (simulation.problem.noise) {
    NoiseModel noise = *simulation.problem.noise;
    noise.A.translation *= unit_scale;
    noise.B.translation *= unit_scale;
    out["noise"] = NoiseModelToJson(noise);
  }
  out["truth"] = {{"X", RigidToJson(scaled(simulation.X_true))},
                  {"Z", RigidToJson(scaled(simulation.Z_true))}};
  if (!outliers.empty()) out["truth"]["outliers"] = outliers;
  out["units"] = unit_name;
  json joints = json::array();
  for (const Eigen::VectorXd& q : simulation.joints) {
    json row = json::array();
    for (int k = 0; k < q.size(); ++k) row.push_back(q(k) * kDegPerRad);
    joints.push_back(row);
  }
  out["simulation"] = {{"robot", options.robot.name},
                       {"case", static_cast<int>(options.noise_case)},
                       {"seed", options.seed},
                       {"distribution", NoiseDistributionToString(options.distribution)},
                       {"joints_deg", joints}};
  return out.dump(2) + "\n";
}

}  // namespace axzb
