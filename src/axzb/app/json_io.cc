#include "axzb/app/json_io.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "axzb/app/internal/json_util.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/metrics.h"

namespace axzb {

using nlohmann::json;

namespace {

Check Invalid(const std::string& message) {
  return Check::Fail(Status::kInvalidInput, message);
}

StatusOr<NoiseLevel> ParseNoiseLevel(const json& j, const std::string& where) {
  NoiseLevel out;
  if (!j.is_object()) {
    return Invalid(where + ": must be an object {\"rotation_deg\": s, \"translation\": s}");
  }
  double values[2] = {0.0, 0.0};
  const char* keys[2] = {"rotation_deg", "translation"};
  for (int k = 0; k < 2; ++k) {
    const auto it = j.find(keys[k]);
    if (it == j.end() || !it->is_number()) {
      return Invalid(where + "." + keys[k] + ": missing or not a number");
    }
    values[k] = it->get<double>();
    if (!std::isfinite(values[k]) || values[k] < 0.0) {
      return Invalid(where + "." + keys[k] + ": must be a finite number >= 0");
    }
  }
  out.rotation_rad = values[0] * kRadPerDeg;
  out.translation = values[1];
  return out;
}

StatusOr<NoiseModel> ParseNoiseModel(const json& noise) {
  NoiseModel out;
  if (!noise.is_object()) {
    return Invalid("noise: must be an object {\"A\": {...}, \"B\": {...}}");
  }
  for (const char* side : {"A", "B"}) {
    const auto s = noise.find(side);
    if (s == noise.end()) continue;  // a side left out is exact
    const StatusOr<NoiseLevel> level = ParseNoiseLevel(*s, std::string("noise.") + side);
    if (!level.ok()) {
      return level.check;
    }
    (side[0] == 'A' ? out.A : out.B) = level.value;
  }
  return out;
}

json MatrixToJson(const Eigen::Matrix4d& m) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) {
    json row = json::array();
    for (int c = 0; c < 4; ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

json UncertaintyToJson(const Uncertainty& u) {
  json cov = json::array();
  for (int i = 0; i < 12; ++i) {
    json row = json::array();
    for (int j = 0; j < 12; ++j) row.push_back(u.covariance(i, j));
    cov.push_back(row);
  }
  return {{"X", {{"rotation_deg", u.x_rotation_deg()}, {"translation", u.x_translation()}}},
          {"Z", {{"rotation_deg", u.z_rotation_deg()}, {"translation", u.z_translation()}}},
          {"covariance", cov}};
}

json CameraToJson(const CameraModel& camera) {
  json K = json::array();
  for (int r = 0; r < 3; ++r) K.push_back({camera.K(r, 0), camera.K(r, 1), camera.K(r, 2)});
  return {{"K", K}, {"dist", camera.dist}, {"image_size", {camera.width, camera.height}}};
}

json NoiseLevelToJson(const NoiseLevel& level) {
  return {{"rotation_deg", level.rotation_rad * kDegPerRad},
          {"translation", level.translation}};
}

json Vector3ToJson(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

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
  out["noise"] = {{"estimated", d.noise_estimated},
                  {"A", NoiseLevelToJson(d.noise.A)},
                  {"B", NoiseLevelToJson(d.noise.B)}};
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
  Problem out;
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    return Invalid("malformed JSON: " + internal::JsonErrorMessage(e));
  }
  if (!doc.is_object()) {
    return Invalid("input: the top level must be a JSON object with a \"pairs\" array");
  }
  const auto pairs = doc.find("pairs");
  if (pairs == doc.end() || !pairs->is_array()) {
    return Invalid("input: missing \"pairs\": an array of {\"A\": 4x4, \"B\": 4x4}");
  }
  for (size_t i = 0; i < pairs->size(); ++i) {
    const json& p = (*pairs)[i];
    const std::string where = "pairs[" + std::to_string(i) + "]";
    if (!p.is_object()) {
      return Invalid(where + ": must be an object {\"A\": 4x4, \"B\": 4x4}");
    }
    PosePair pair;
    for (const char* key : {"A", "B"}) {
      const auto m = p.find(key);
      if (m == p.end()) {
        return Invalid(where + ": missing \"" + key + "\"");
      }
      const StatusOr<Eigen::Matrix4d> matrix = internal::ParseMatrix4Json(*m, where + "." + key);
      if (!matrix.ok()) {
        return matrix.check;
      }
      (key[0] == 'A' ? pair.A : pair.B) = Rigid3::FromMatrix(matrix.value);
    }
    out.pairs.push_back(pair);
  }
  const auto noise = doc.find("noise");
  if (noise != doc.end() && !noise->is_null()) {
    const StatusOr<NoiseModel> model = ParseNoiseModel(*noise);
    if (!model.ok()) {
      return model.check;
    }
    out.noise = model.value;
  }
  return out;
}

StatusOr<NoiseModel> ParseNoiseJson(const std::string& text) {
  NoiseModel out;
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    return Invalid("noise: malformed JSON: " + internal::JsonErrorMessage(e));
  }
  return ParseNoiseModel(doc);
}

StatusOr<std::string> ReadTextFile(const std::string& path) {
  std::string out;
  if (path == "-") {
    out.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
    return out;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Invalid("cannot read '" + path + "': " + std::strerror(errno));
  }
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) {
    return Invalid("cannot read '" + path + "': read error");
  }
  out = s.str();
  return out;
}

Check WriteTextFile(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    std::cout.flush();
    return std::cout ? Check::Ok() : Invalid("cannot write to standard output");
  }
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) return Invalid("cannot write '" + path + "': " + std::strerror(errno));
  return Check::Ok();
}

std::string ReportToJson(const CalibrationReport& report, Method method) {
  const CalibrationResult& r = report.result;
  json out;
  out["method"] = MethodToString(method);
  out["status"] = StatusToString(r.status);
  out["X"] = MatrixToJson(r.X.ToMatrix());
  out["Z"] = MatrixToJson(r.Z.ToMatrix());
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
  if (r.uncertainty) out["uncertainty"] = UncertaintyToJson(*r.uncertainty);
  return out.dump(2) + "\n";
}

std::string ImageCalibrationToJson(const ImageCalibrationResult& r) {
  json out;
  out["setup"] = SetupToString(r.setup);
  out["X"] = MatrixToJson(r.X.ToMatrix());
  out["Z"] = MatrixToJson(r.Z.ToMatrix());
  out["camera"] = CameraToJson(r.camera);
  out["camera_calibrated"] = r.camera_calibrated;
  out["camera_refined"] = r.camera_refined;
  out["reprojection_rms_px"] = r.reprojection_rms_px;
  out["pixel_sigma"] = r.pixel_sigma;
  out["used_stations"] = r.used_stations;
  out["used_points"] = r.used_points;
  json stations = json::array();
  for (const ImageStationReport& s : r.stations) {
    json station = {{"image", s.image},
                    {"detected", s.detected},
                    {"used", s.used},
                    {"num_points", s.num_points},
                    {"reprojection_rms_px", s.reprojection_rms_px}};
    if (!s.reason.empty()) station["reason"] = s.reason;
    if (s.homography.valid) {
      station["homography_rms_px"] = s.homography.rms_px;
      station["homography_max_px"] = s.homography.max_px;
    }
    if (s.detected && s.pnp_rms_px > 0.0) station["pnp_rms_px"] = s.pnp_rms_px;
    if (r.holdout) station["holdout_rms_px"] = s.holdout_rms_px;
    stations.push_back(station);
  }
  out["stations"] = stations;
  if (r.uncertainty) {
    out["uncertainty"] = UncertaintyToJson(*r.uncertainty);
    if (r.camera_covariance.size() > 0) {
      json cov = json::array();
      for (Eigen::Index i = 0; i < r.camera_covariance.rows(); ++i) {
        json row = json::array();
        for (Eigen::Index j = 0; j < r.camera_covariance.cols(); ++j) row.push_back(r.camera_covariance(i, j));
        cov.push_back(row);
      }
      out["uncertainty"]["camera_covariance"] = cov;
    }
  }
  out["start"] = {{"method", r.start_method},
                  {"X", MatrixToJson(r.start_X.ToMatrix())},
                  {"Z", MatrixToJson(r.start_Z.ToMatrix())},
                  {"rms_rotation_deg", r.start_rms_rotation_deg},
                  {"rms_translation", r.start_rms_translation}};
  json starts = json::array();
  for (const PoseStart& s : r.starts) {
    json start = {{"method", s.method}, {"ok", s.ok}};
    if (!s.ok) {
      start["message"] = s.message;
    } else {
      start["rms_rotation_deg"] = s.rms_rotation_deg;
      start["rms_translation"] = s.rms_translation;
      start["image_cost"] = s.image_cost;
      start["image_rms_px"] = s.image_rms_px;
      start["refined"] = s.refined;
      if (s.refined) {
        start["refined_cost"] = s.refined_cost;
        if (!s.refine_message.empty()) start["refine_message"] = s.refine_message;
      }
      start["chosen"] = s.chosen;
    }
    starts.push_back(start);
  }
  out["starts"] = starts;
  json intrinsics = {{"refinement", CameraRefinementToString(r.camera_refinement)},
                     {"chosen_by", r.camera_choice ? (r.camera_choice->cross_validated ? "cross-validation" : "fallback")
                                                   : "option"}};
  if (r.camera_choice) {
    intrinsics["reason"] = r.camera_choice->reason;
    intrinsics["folds"] = r.camera_choice->folds;
    json candidates = json::array();
    for (const CameraRefinementCandidate& c : r.camera_choice->candidates) {
      json candidate = {{"refinement", CameraRefinementToString(c.refinement)},
                        {"ok", c.ok},
                        {"holdout_rms_px", c.holdout_rms_px},
                        {"num_points", c.num_points}};
      if (!c.message.empty()) candidate["message"] = c.message;
      candidates.push_back(candidate);
    }
    intrinsics["candidates"] = candidates;
  }
  out["intrinsics"] = intrinsics;
  out["pnp_median_rms_px"] = r.pnp_median_rms_px;
  out["refinement"] = {{"iterations", r.refine_iterations},
                       {"rounds", r.refine_rounds},
                       {"scene_length", r.scene_length},
                       {"worst_sigma", {r.observability.worst_sigma(0) * kDegPerRad, r.observability.worst_sigma(1),
                                        r.observability.worst_sigma(2) * kDegPerRad, r.observability.worst_sigma(3)}}};
  if (r.holdout) {
    json folds = json::array();
    for (const CrossValidationFold& f : r.holdout->folds) {
      folds.push_back({{"held_out", f.held_out}, {"ok", f.ok}, {"num_points", f.num_points},
                       {"rms_px", f.rms_px}});
    }
    out["holdout"] = {{"folds", r.holdout->folds.size()},
                      {"rms_px", r.holdout->rms_px},
                      {"num_points", r.holdout->num_points},
                      {"per_fold", folds}};
  }
  out["warnings"] = r.warnings;
  out["timings"] = {{"detect_seconds", r.detect_seconds},
                    {"calibrate_seconds", r.calibrate_seconds},
                    {"holdout_seconds", r.holdout_seconds}};
  return out.dump(2) + "\n";
}

std::string ImageDatasetToManifestJson(const ImageDataset& dataset, const SyntheticImages* truth) {
  json out;
  if (truth) {
    out["truth"] = {{"X", MatrixToJson(truth->X.ToMatrix())},
                    {"Z", MatrixToJson(truth->Z.ToMatrix())},
                    {"camera", CameraToJson(truth->camera)}};
  }
  out["setup"] = SetupToString(dataset.setup);
  const Target& t = dataset.target;
  json target = {{"type", TargetTypeToString(t.type)}, {"square", t.square}};
  if (t.type == TargetType::kCharuco) {
    target["squares_x"] = t.squares_x;
    target["squares_y"] = t.squares_y;
    target["marker"] = t.marker;
    target["dictionary"] = t.dictionary;
  } else {
    target["cols"] = t.cols;
    target["rows"] = t.rows;
  }
  out["target"] = target;
  if (dataset.camera) out["camera"] = CameraToJson(*dataset.camera);
  json stations = json::array();
  for (const ImageStation& s : dataset.stations) {
    stations.push_back({{"image", s.image}, {"robot", MatrixToJson(s.base_from_flange.ToMatrix())}});
  }
  out["stations"] = stations;
  return out.dump(2) + "\n";
}

std::string SimulationToJson(const Simulation& simulation,
                             const SimulationOptions& options, double unit_scale,
                             const std::string& unit_name, const std::vector<bool>& outliers) {
  json pairs = json::array();
  for (const PosePair& pair : ScaleTranslations(simulation.problem.pairs, unit_scale)) {
    pairs.push_back({{"A", MatrixToJson(pair.A.ToMatrix())},
                     {"B", MatrixToJson(pair.B.ToMatrix())}});
  }
  auto scaled = [unit_scale](Rigid3 t) {
    t.translation *= unit_scale;
    return t;
  };
  json out;
  out["pairs"] = pairs;
  if (simulation.problem.noise) {
    NoiseModel noise = *simulation.problem.noise;
    noise.A.translation *= unit_scale;
    noise.B.translation *= unit_scale;
    out["noise"] = {{"A", NoiseLevelToJson(noise.A)}, {"B", NoiseLevelToJson(noise.B)}};
  }
  out["truth"] = {{"X", MatrixToJson(scaled(simulation.X_true).ToMatrix())},
                  {"Z", MatrixToJson(scaled(simulation.Z_true).ToMatrix())}};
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
