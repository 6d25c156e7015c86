#include "axzb/app/pose_json.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "axzb/app/internal/json_fields.h"
#include "axzb/app/internal/json_values.h"
#include "axzb/app/internal/text.h"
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

// The keys of docs/formats.md ("The certificate"): the verdict, then what
// the certificate did.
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

namespace {

// The pairs' poses and the default noise model of a parsed document.
StatusOr<Problem> ProblemFromDoc(const json& doc) {
  const JsonFields f("");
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

// "per_label" of a noise object, its levels checked; labels not checked.
StatusOr<std::map<std::string, LabelNoise>> PerLabelFromJson(const json& per_label) {
  const JsonFields f("");
  if (!per_label.is_object()) {
    return f.Error("noise.per_label", "must be an object {\"label\": {\"A\": level, \"B\": level}}");
  }
  std::map<std::string, LabelNoise> out;
  for (const auto& [label, entry] : per_label.items()) {
    const std::string where = "noise.per_label." + label;
    if (!entry.is_object()) return f.Error(where, "must be an object {\"A\": level, \"B\": level}");
    LabelNoise levels;
    for (const auto& [key, value] : entry.items()) {
      if (key != "A" && key != "B") {
        return f.Error(where, "unknown key " + internal::Quote(key) + " (known: A, B)");
      }
      const StatusOr<NoiseLevel> level = internal::ParseNoiseLevelJson(value, where + "." + key);
      if (!level.ok()) return level.check;
      (key == "A" ? levels.A : levels.B) = level.value;
    }
    out[label] = levels;
  }
  return out;
}

// Whether any pair carries "x" or "z".
bool HasLabels(const json& doc) {
  if (!doc.is_object()) return false;
  const auto pairs = doc.find("pairs");
  if (pairs == doc.end() || !pairs->is_array()) return false;
  for (const json& p : *pairs) {
    if (p.is_object() && (p.contains("x") || p.contains("z"))) return true;
  }
  return false;
}

std::string LabelWhat(const char* side) {
  return std::string("must be a non-empty string (the label of the pair's ") + (side[0] == 'x' ? "X" : "Z") + ")";
}

}  // namespace

StatusOr<Problem> ParseProblemJson(const std::string& text) {
  const StatusOr<json> parsed = JsonFields("").Parse(text);
  if (!parsed.ok()) return parsed.check;
  return ProblemFromDoc(parsed.value);
}

StatusOr<LabelledProblem> LabelPairs(const std::vector<PosePair>& pairs, const std::vector<std::string>& x,
                                     const std::vector<std::string>& z) {
  const JsonFields f("");
  for (const auto& [labels, side] : {std::pair{&x, "x"}, std::pair{&z, "z"}}) {
    if (!labels->empty() && labels->size() != pairs.size()) {
      return f.Error("", std::string(side) + " has " + std::to_string(labels->size()) + " labels for " +
                             std::to_string(pairs.size()) + " pairs (one per pair)");
    }
  }
  LabelledProblem out;
  // Label -> (index, first pair), per side.
  std::map<std::string, std::pair<int, size_t>> x_index, z_index;
  for (size_t m = 0; m < pairs.size(); ++m) {
    const std::string where = "pairs[" + std::to_string(m) + "]";
    const std::string& xl = x.empty() ? std::string(kDefaultXLabel) : x[m];
    const std::string& zl = z.empty() ? std::string(kDefaultZLabel) : z[m];
    LabelledPair pair{pairs[m].A, pairs[m].B, 0, 0};
    for (const auto& [label, side] : {std::pair{&xl, "x"}, std::pair{&zl, "z"}}) {
      const bool is_x = side[0] == 'x';
      if (label->empty()) return f.Error(where + "." + side, LabelWhat(side));
      const auto& other = is_x ? z_index : x_index;
      if (const auto it = other.find(*label); it != other.end()) {
        const std::string first = "pairs[" + std::to_string(it->second.second) + "]";
        return f.Error(where + "." + side,
                       internal::Quote(*label) + " is the " + (is_x ? "Z" : "X") + " of " + first + " (" +
                           first + "." + (is_x ? "z" : "x") + "); a label names one unknown, an X or a Z");
      }
      auto& index = is_x ? x_index : z_index;
      auto& names = is_x ? out.x_labels : out.z_labels;
      const auto [it, inserted] = index.insert({*label, {static_cast<int>(names.size()), m}});
      if (inserted) names.push_back(*label);
      (is_x ? pair.x : pair.z) = it->second.first;
    }
    out.pairs.push_back(pair);
  }
  return out;
}

StatusOr<LabelledNoise> ParseLabelledNoiseJson(const std::string& text) {
  const StatusOr<json> doc = JsonFields("noise").Parse(text);
  if (!doc.ok()) return doc.check;
  LabelledNoise out;
  if (doc.value.is_null()) return out;
  const StatusOr<NoiseModel> model = internal::ParseNoiseModelJson(doc.value);
  if (!model.ok()) return model.check;
  // Only per_label given: no default model.
  if (doc.value.contains("A") || doc.value.contains("B")) out.noise = model.value;
  if (const auto per_label = doc.value.find("per_label"); per_label != doc.value.end()) {
    const StatusOr<std::map<std::string, LabelNoise>> levels = PerLabelFromJson(*per_label);
    if (!levels.ok()) return levels.check;
    out.per_label = levels.value;
  }
  return out;
}

StatusOr<PoseInput> ParsePoseInputJson(const std::string& text) {
  const JsonFields f("");
  const StatusOr<json> parsed = f.Parse(text);
  if (!parsed.ok()) return parsed.check;
  const json& doc = parsed.value;
  const StatusOr<Problem> poses = ProblemFromDoc(doc);
  if (!poses.ok()) return poses.check;
  const json* per_label = nullptr;
  if (const auto noise = doc.find("noise"); noise != doc.end() && noise->is_object()) {
    if (const auto it = noise->find("per_label"); it != noise->end()) per_label = &*it;
  }
  if (!HasLabels(doc)) {
    if (per_label) {
      return f.Error("noise.per_label",
                     "per-label noise needs labelled pairs (\"x\", \"z\" in pairs); give the levels "
                     "as noise.A and noise.B");
    }
    return PoseInput(poses.value);
  }
  const json& pairs = doc["pairs"];
  std::vector<std::string> x(pairs.size(), kDefaultXLabel), z(pairs.size(), kDefaultZLabel);
  for (size_t m = 0; m < pairs.size(); ++m) {
    const std::string where = "pairs[" + std::to_string(m) + "]";
    for (const char* side : {"x", "z"}) {
      const auto it = pairs[m].find(side);
      if (it == pairs[m].end()) continue;
      if (!it->is_string() || it->get<std::string>().empty()) {
        return f.Error(where + "." + side,
                       LabelWhat(side) + (it->is_string() ? "" : ", got " + std::string(it->type_name())));
      }
      (side[0] == 'x' ? x : z)[m] = it->get<std::string>();
    }
  }
  StatusOr<LabelledProblem> labelled = LabelPairs(poses.value.pairs, x, z);
  if (!labelled.ok()) return labelled.check;
  labelled.value.noise = poses.value.noise;
  if (per_label) {
    const StatusOr<std::map<std::string, LabelNoise>> levels = PerLabelFromJson(*per_label);
    if (!levels.ok()) return levels.check;
    for (const auto& [label, entry] : levels.value) {
      const auto& xs = labelled.value.x_labels;
      const auto& zs = labelled.value.z_labels;
      if (std::find(xs.begin(), xs.end(), label) == xs.end() &&
          std::find(zs.begin(), zs.end(), label) == zs.end()) {
        return f.Error("noise.per_label." + label, "not the label of any pair");
      }
    }
    labelled.value.per_label = levels.value;
  }
  return PoseInput(std::move(labelled.value));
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

std::string LabelledReportToJson(const LabelledCalibrationReport& report, const LabelledProblem& problem) {
  const auto& xl = problem.x_labels;
  const auto& zl = problem.z_labels;
  json out;
  out["method"] = MethodToString(report.method);
  out["status"] = StatusToString(report.status);
  out["X"] = json::object();
  out["Z"] = json::object();
  for (size_t k = 0; k < report.X.size(); ++k) out["X"][xl[k]] = RigidToJson(report.X[k]);
  for (size_t k = 0; k < report.Z.size(); ++k) out["Z"][zl[k]] = RigidToJson(report.Z[k]);
  out["solve_seconds"] = report.solve_seconds;
  const PairResidual rms = RmsResidual(report.residuals);
  json per_pair = json::array();
  for (const PairResidual& p : report.residuals) {
    per_pair.push_back({{"rotation_deg", p.rotation_deg}, {"translation", p.translation}});
  }
  out["residuals"] = {{"rms_rotation_deg", rms.rotation_deg},
                      {"rms_translation", rms.translation},
                      {"pairs", per_pair}};
  json edges = json::array();
  for (const GraphEdge& e : report.graph.edges) {
    edges.push_back({{"x", xl[e.x]}, {"z", zl[e.z]}, {"measurements", e.measurements}});
  }
  json components = json::array();
  for (int c = 0; c < report.graph.components; ++c) {
    json component = {{"X", json::array()}, {"Z", json::array()}};
    for (size_t k = 0; k < report.graph.x_component.size(); ++k) {
      if (report.graph.x_component[k] == c) component["X"].push_back(xl[k]);
    }
    for (size_t k = 0; k < report.graph.z_component.size(); ++k) {
      if (report.graph.z_component[k] == c) component["Z"].push_back(zl[k]);
    }
    components.push_back(component);
  }
  out["graph"] = {{"edges", edges}, {"components", components}};
  out["pooling"] = {{"rigid_cell", report.rigid_cell},
                    {"rotation_deg", report.pooling_rotation_deg},
                    {"translation", report.pooling_translation}};
  if (!report.rigid_cell) {
    json own = json::array();
    for (const PairUnknowns& p : report.pair_unknowns) {
      own.push_back({{"x", xl[p.x]},
                     {"z", zl[p.z]},
                     {"X", RigidToJson(p.X)},
                     {"Z", RigidToJson(p.Z)},
                     {"uncertainty",
                      {{"X", {{"rotation_deg", p.X_uncertainty.rotation_deg}, {"translation", p.X_uncertainty.translation}}},
                       {"Z", {{"rotation_deg", p.Z_uncertainty.rotation_deg}, {"translation", p.Z_uncertainty.translation}}}}}});
    }
    out["pooling"]["rounds"] = report.pooling_rounds;
    out["pooling"]["pairs"] = own;
  }
  out["warnings"] = report.warnings;
  if (report.inliers) out["inliers"] = *report.inliers;
  if (report.X_uncertainty.size() == report.X.size() && report.Z_uncertainty.size() == report.Z.size() &&
      !report.X.empty()) {
    json u = {{"X", json::object()}, {"Z", json::object()}};
    json blocks = json::array();
    for (size_t k = 0; k < report.X.size(); ++k) {
      u["X"][xl[k]] = {{"rotation_deg", report.X_uncertainty[k].rotation_deg},
                       {"translation", report.X_uncertainty[k].translation}};
      blocks.push_back(json::array({"X", xl[k]}));
    }
    for (size_t k = 0; k < report.Z.size(); ++k) {
      u["Z"][zl[k]] = {{"rotation_deg", report.Z_uncertainty[k].rotation_deg},
                       {"translation", report.Z_uncertainty[k].translation}};
      blocks.push_back(json::array({"Z", zl[k]}));
    }
    if (report.covariance.size() > 0) {
      u["covariance"] = MatrixToJson(report.covariance);
      u["covariance_blocks"] = blocks;
    }
    out["uncertainty"] = u;
  }
  return out.dump(2) + "\n";
}

std::string CellSimulationToJson(const CellSimulation& simulation, const CellOptions& options,
                                 double unit_scale, const std::string& unit_name) {
  const CellSimulation scaled = ScaleLengths(simulation, unit_scale);
  const LabelledProblem& problem = scaled.problem;
  json pairs = json::array();
  for (size_t m = 0; m < problem.pairs.size(); ++m) {
    const LabelledPair& p = problem.pairs[m];
    pairs.push_back({{"A", RigidToJson(p.A)},
                     {"B", RigidToJson(p.B)},
                     {"x", problem.x_labels[p.x]},
                     {"z", problem.z_labels[p.z]},
                     {"station", scaled.station[m]}});
  }
  json out;
  out["pairs"] = pairs;
  if (problem.noise) {
    out["noise"] = NoiseModelToJson(*problem.noise);
    if (!problem.per_label.empty()) {
      json per_label = json::object();
      for (const auto& [label, levels] : problem.per_label) {
        json entry = json::object();
        if (levels.A) entry["A"] = internal::NoiseLevelToJson(*levels.A);
        if (levels.B) entry["B"] = internal::NoiseLevelToJson(*levels.B);
        per_label[label] = entry;
      }
      out["noise"]["per_label"] = per_label;
    }
  }
  json truth = {{"X", json::object()}, {"Z", json::object()}};
  for (size_t k = 0; k < scaled.X_true.size(); ++k) truth["X"][problem.x_labels[k]] = RigidToJson(scaled.X_true[k]);
  for (size_t k = 0; k < scaled.Z_true.size(); ++k) truth["Z"][problem.z_labels[k]] = RigidToJson(scaled.Z_true[k]);
  out["truth"] = truth;
  out["units"] = unit_name;
  json links = json::array();
  for (const CellSimulation::Link& l : scaled.links) {
    links.push_back({{"x", problem.x_labels[l.x]}, {"z", problem.z_labels[l.z]}, {"weak", l.weak}});
  }
  NoiseLevel nonrigid = options.nonrigid;
  nonrigid.translation *= unit_scale;
  out["simulation"] = {{"setup", CellSetupToString(options.setup)},
                       {"cameras", options.num_cameras},
                       {"targets", options.num_targets},
                       {"stations", options.num_stations},
                       {"seed", options.seed},
                       {"distribution", NoiseDistributionToString(options.distribution)},
                       {"nonrigid", internal::NoiseLevelToJson(nonrigid)},
                       {"links", links}};
  return out.dump(2) + "\n";
}

}  // namespace axzb
