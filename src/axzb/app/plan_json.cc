#include "axzb/app/plan_io.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "axzb/app/internal/json_util.h"
#include "axzb/app/internal/manifest_json.h"
#include "axzb/app/json_io.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/numerics/information.h"

namespace axzb {

using nlohmann::json;

namespace {

Check Fail(const std::string& message) { return Check::Fail(Status::kInvalidInput, message); }

json MatrixJson(const Eigen::Matrix4d& m) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

// A required or optional 4x4 rigid transform under `key`.
StatusOr<Rigid3> RigidAt(const json& doc, const char* key, const std::string& name) {
  const auto it = doc.find(key);
  if (it == doc.end()) return Fail(name + ": " + key + ": missing (a 4x4 rigid transform)");
  const StatusOr<Eigen::Matrix4d> m = internal::ParseMatrix4Json(*it, key);
  if (!m.ok()) return Fail(name + ": " + m.check.message);
  Rigid3 out = Rigid3::FromMatrix(m.value);
  const Check rigid = CheckRigid(out, key);
  if (!rigid.ok()) return Check::Fail(rigid.status, name + ": " + rigid.message);
  out.rotation = ProjectToSO3(out.rotation);
  return out;
}

// The pairs and noise, through calibrate's own reader.
StatusOr<Problem> PairsAndNoise(const json& doc, const std::string& name) {
  json sub;
  const auto pairs = doc.find("pairs");
  sub["pairs"] = (pairs == doc.end() || pairs->is_null()) ? json::array() : *pairs;
  const auto noise = doc.find("noise");
  if (noise != doc.end()) sub["noise"] = *noise;
  StatusOr<Problem> problem = ParseProblemJson(sub.dump());
  if (!problem.ok()) problem.check.message = name + ": " + problem.check.message;
  return problem;
}

StatusOr<double> NumberAt(const json& object, const char* key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number() || !std::isfinite(it->get<double>())) {
    return Fail(where + "." + key + ": missing or not a finite number");
  }
  double out;
  out = it->get<double>();
  return out;
}

StatusOr<Robot> ParseRobot(const json& j, const std::string& name) {
  if (j.is_string()) {
    const std::optional<Robot> robot = BuiltInRobot(j.get<std::string>());
    if (!robot) {
      return Fail(name + ": robot: '" + j.get<std::string>() +
                         "' is not a built-in robot (known: puma560, ur5; or give {\"dh\": [...]})");
    }
    Robot out;
    out = *robot;
    return out;
  }
  if (!j.is_object()) return Fail(name + ": robot: must be a name or {\"dh\": [...]}");
  Robot robot;
  robot.name = j.value("name", std::string("dh"));
  const auto dh = j.find("dh");
  if (dh == j.end() || !dh->is_array() || dh->empty()) {
    return Fail(name + ": robot.dh: must be a non-empty array of joints");
  }
  for (size_t k = 0; k < dh->size(); ++k) {
    const std::string where = name + ": robot.dh[" + std::to_string(k) + "]";
    const json& joint = (*dh)[k];
    if (!joint.is_object()) return Fail(where + ": must be an object");
    DhJoint dj;
    double* fields[] = {&dj.alpha_rad, &dj.a, &dj.d, &dj.theta_offset_rad, &dj.min_rad, &dj.max_rad};
    const char* keys[] = {"alpha_deg", "a", "d", "theta_offset_deg", "min_deg", "max_deg"};
    for (int f = 0; f < 6; ++f) {
      const bool optional = f == 3;
      if (optional && joint.find(keys[f]) == joint.end()) continue;
      const StatusOr<double> v = NumberAt(joint, keys[f], where);
      if (!v.ok()) return Fail(v.check.message);
      const bool angle = f == 0 || f >= 3;
      *fields[f] = angle ? v.value * kRadPerDeg : v.value;
    }
    if (!(dj.min_rad <= dj.max_rad)) return Fail(where + ": min_deg must be <= max_deg");
    robot.joints.push_back(dj);
  }
  Robot out;
  out = robot;
  return out;
}

StatusOr<long long> IntegerAt(const json& doc, const char* key, const std::string& name,
                              long long lo, long long hi) {
  const auto it = doc.find(key);
  if (!it->is_number_integer() || it->get<long long>() < lo || it->get<long long>() > hi) {
    return Fail(name + ": " + key + ": must be an integer from " + std::to_string(lo) +
                           " to " + std::to_string(hi));
  }
  long long out;
  out = it->get<long long>();
  return out;
}

json UncertaintyBrief(const Uncertainty& u) {
  return {{"X", {{"rotation_deg", u.x_rotation_deg()}, {"translation", u.x_translation()}}},
          {"Z", {{"rotation_deg", u.z_rotation_deg()}, {"translation", u.z_translation()}}}};
}

json ChangeJson(const ChangeTest& t) {
  json change = json::array();
  for (int k = 0; k < 6; ++k) change.push_back(t.change(k));
  return {{"changed", t.changed},     {"rotation_deg", t.rotation_deg},
          {"translation", t.translation}, {"change", change},
          {"statistic", t.statistic},  {"threshold", t.threshold},
          {"p_value", t.p_value}};
}

}  // namespace

std::optional<Robot> BuiltInRobot(const std::string& name) {
  if (name == "puma560") return Puma560();
  if (name == "ur5") return Ur5();
  return std::nullopt;
}

StatusOr<PlanRequest> ParsePlanJson(const std::string& text, const std::string& name) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    return Fail(name + ": malformed JSON: " + internal::JsonErrorMessage(e));
  }
  if (!doc.is_object()) {
    return Fail(name + ": the top level must be a JSON object with \"X\", \"Z\", "
                                    "\"noise\" and \"candidates\"");
  }
  PlanRequest out;
  PlanRequest& r = out;
  for (const char* key : {"X", "Z"}) {
    const StatusOr<Rigid3> t = RigidAt(doc, key, name);
    if (!t.ok()) return Fail(t.check.message);
    (key[0] == 'X' ? r.X : r.Z) = t.value;
  }
  if (doc.find("noise") == doc.end() || doc["noise"].is_null()) {
    return Fail(name + ": noise: missing (the planner needs the noise model, as "
                                    "calibrate's {\"A\": {...}, \"B\": {...}})");
  }
  const StatusOr<Problem> problem = PairsAndNoise(doc, name);
  if (!problem.ok()) return Fail(problem.check.message);
  r.pairs = problem.value.pairs;
  r.noise = *problem.value.noise;
  if (!(r.noise.A.rotation_rad > 0.0 || r.noise.A.translation > 0.0 ||
        r.noise.B.rotation_rad > 0.0 || r.noise.B.translation > 0.0)) {
    return Fail(name + ": noise: at least one level must be above zero");
  }
  const auto candidates = doc.find("candidates");
  const auto robot = doc.find("robot");
  if (candidates != doc.end() && !candidates->is_null()) {
    if (!candidates->is_array()) {
      return Fail(name + ": candidates: must be an array of 4x4 flange poses");
    }
    for (size_t i = 0; i < candidates->size(); ++i) {
      const std::string where = "candidates[" + std::to_string(i) + "]";
      const StatusOr<Eigen::Matrix4d> m = internal::ParseMatrix4Json((*candidates)[i], where);
      if (!m.ok()) return Fail(name + ": " + m.check.message);
      Rigid3 pose = Rigid3::FromMatrix(m.value);
      const Check rigid = CheckRigid(pose, where);
      if (!rigid.ok()) return Fail(name + ": " + rigid.message);
      pose.rotation = ProjectToSO3(pose.rotation);
      r.candidates.push_back(pose);
    }
  }
  if (robot != doc.end() && !robot->is_null()) {
    const StatusOr<Robot> parsed = ParseRobot(*robot, name);
    if (!parsed.ok()) return Fail(parsed.check.message);
    r.robot = parsed.value;
  }
  if (r.candidates.empty() && !r.robot) {
    return Fail(name + ": candidates: missing or empty (give flange poses, or "
                                    "\"robot\" to sample them)");
  }
  if (doc.find("samples") != doc.end()) {
    const StatusOr<long long> v = IntegerAt(doc, "samples", name, 1, 10000000);
    if (!v.ok()) return Fail(v.check.message);
    r.samples = static_cast<int>(v.value);
  }
  if (doc.find("seed") != doc.end()) {
    const StatusOr<long long> v = IntegerAt(doc, "seed", name, 0, (1ll << 62));
    if (!v.ok()) return Fail(v.check.message);
    r.seed = static_cast<uint64_t>(v.value);
  }
  if (doc.find("count") != doc.end()) {
    const StatusOr<long long> v = IntegerAt(doc, "count", name, 1, 1000000);
    if (!v.ok()) return Fail(v.check.message);
    r.count = static_cast<int>(v.value);
  }
  const auto setup = doc.find("setup");
  if (setup != doc.end() && !setup->is_null()) {
    ViewConstraint view;
    if (!setup->is_string() || !StringToSetup(setup->get<std::string>())) {
      return Fail(name + ": setup: must be \"eye-in-hand\" or \"eye-to-hand\"");
    }
    view.setup = *StringToSetup(setup->get<std::string>());
    for (const char* key : {"camera", "target"}) {
      if (doc.find(key) == doc.end()) {
        return Fail(name + ": " + key + ": missing (a \"setup\" needs a camera and "
                                                      "a target, as in a calibrate-images manifest)");
      }
    }
    const StatusOr<CameraModel> camera = internal::ParseCameraJson(doc["camera"], name);
    if (!camera.ok()) return Fail(camera.check.message);
    if (camera.value.width <= 0) {
      return Fail(name + ": camera.image_size: missing (the view check needs it)");
    }
    const StatusOr<Target> target = internal::ParseTargetJson(doc["target"], name);
    if (!target.ok()) return Fail(target.check.message);
    view.camera = camera.value;
    view.target = target.value;
    const auto limits = doc.find("view");
    if (limits != doc.end() && limits->is_object()) {
      const std::pair<const char*, double*> fields[] = {
          {"max_angle_deg", &view.max_view_angle_deg}, {"min_distance", &view.min_distance},
          {"max_distance", &view.max_distance},        {"margin_px", &view.margin_px},
          {"min_image_fraction", &view.min_image_fraction}};
      for (const auto& [key, field] : fields) {
        if (limits->find(key) == limits->end()) continue;
        const StatusOr<double> v = NumberAt(*limits, key, name + ": view");
        if (!v.ok()) return Fail(v.check.message);
        *field = v.value;
      }
    }
    std::string error;
    if (!view.IsValid(&error)) return Fail(name + ": " + error);
    r.view = view;
  }
  return out;
}

StatusOr<PlanOutcome> RunPlan(const PlanRequest& request, const PlanOptions& options) {
  PlanOutcome out;
  PlanOutcome& o = out;
  o.candidates = request.candidates;
  if (o.candidates.empty() && request.robot) {
    const JointSamples samples = SampleJointSpace(*request.robot, request.samples, request.seed);
    o.candidates = samples.base_from_flange;
    o.joints = samples.joints;
  }
  std::vector<int> usable(o.candidates.size());
  for (size_t i = 0; i < usable.size(); ++i) usable[i] = static_cast<int>(i);
  if (request.view) {
    const StatusOr<std::vector<int>> visible =
        VisibleCandidates(o.candidates, request.X, request.Z, *request.view);
    if (!visible.ok()) {
      return visible.check;
    }
    usable = visible.value;
  }
  o.usable = static_cast<int>(usable.size());
  PlanInput input;
  input.X = request.X;
  input.Z = request.Z;
  input.noise = request.noise;
  input.pairs = request.pairs;
  for (int i : usable) input.candidates.push_back(o.candidates[i]);
  if (static_cast<int>(input.candidates.size()) < options.count) {
    return Check::Fail(
        Status::kInvalidInput,
        "candidates: only " + std::to_string(input.candidates.size()) + " of " +
            std::to_string(o.candidates.size()) + " candidates" +
            (request.view ? " have a usable view of the target" : "") + ", fewer than the " +
            std::to_string(options.count) + " stations asked for");
  }
  StatusOr<Plan> plan = PlanStations(input, options);
  if (!plan.ok()) {
    return plan.check;
  }
  for (PlannedStation& s : plan.value.stations) s.index = usable[s.index];
  o.plan = plan.value;
  return out;
}

std::string PlanToJson(const PlanOutcome& outcome, const PlanOptions& options) {
  json out;
  out["criterion"] = PlanCriterionToString(options.criterion);
  json stations = json::array();
  for (const PlannedStation& s : outcome.plan.stations) {
    json st;
    st["index"] = s.index;
    st["robot"] = MatrixJson(s.base_from_flange.ToMatrix());
    if (!outcome.joints.empty()) {
      json q = json::array();
      const Eigen::VectorXd& joints = outcome.joints[s.index];
      for (Eigen::Index k = 0; k < joints.size(); ++k) q.push_back(joints(k) * kDegPerRad);
      st["joints_deg"] = q;
    }
    st["expected"] = s.expected ? UncertaintyBrief(*s.expected) : json(nullptr);
    stations.push_back(st);
  }
  out["stations"] = stations;
  out["candidates"] = {{"total", outcome.candidates.size()}, {"usable", outcome.usable}};
  out["normalized_trace"] = outcome.plan.normalized_trace;
  out["greedy_normalized_trace"] = outcome.plan.greedy_normalized_trace;
  out["exchanges"] = outcome.plan.exchanges;
  out["guard_rounds"] = outcome.plan.guard_rounds;
  if (outcome.plan.random_median_rms) {
    const Eigen::Vector4d& r = *outcome.plan.random_median_rms;
    out["random_median"] = {{"X", {{"rotation_deg", r(0)}, {"translation", r(1)}}},
                            {"Z", {{"rotation_deg", r(2)}, {"translation", r(3)}}}};
  }
  return out.dump(2) + "\n";
}

StatusOr<CalibrationFile> ParseCalibrationJson(const std::string& text, const std::string& name) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    return Fail(name + ": malformed JSON: " + internal::JsonErrorMessage(e));
  }
  if (!doc.is_object()) {
    return Fail(name + ": the top level must be a JSON object (calibrate's output)");
  }
  CalibrationFile out;
  CalibrationFile& c = out;
  for (const char* key : {"X", "Z"}) {
    const StatusOr<Rigid3> t = RigidAt(doc, key, name);
    if (!t.ok()) return Fail(t.check.message);
    (key[0] == 'X' ? c.X : c.Z) = t.value;
  }
  // The noise: top-level "noise" (an input file), else the diagnostics'.
  json noise;
  if (doc.contains("noise") && !doc["noise"].is_null()) {
    noise = doc["noise"];
  } else if (doc.contains("diagnostics") && doc["diagnostics"].is_object() &&
             doc["diagnostics"].contains("noise")) {
    noise = doc["diagnostics"]["noise"];
    if (noise.is_object()) noise.erase("estimated");
  }
  if (!noise.is_null()) {
    json sub = {{"pairs", json::array()}, {"noise", noise}};
    const StatusOr<Problem> p = ParseProblemJson(sub.dump());
    if (!p.ok()) return Fail(name + ": " + p.check.message);
    c.noise = p.value.noise;
  }
  if (doc.contains("uncertainty") && doc["uncertainty"].is_object() &&
      doc["uncertainty"].contains("covariance")) {
    const json& cov = doc["uncertainty"]["covariance"];
    const std::string where = name + ": uncertainty.covariance";
    if (!cov.is_array() || cov.size() != 12) return Fail(where + ": must be 12 x 12");
    Eigen::Matrix<double, 12, 12> C;
    for (int i = 0; i < 12; ++i) {
      if (!cov[i].is_array() || cov[i].size() != 12) {
        return Fail(where + "[" + std::to_string(i) + "]: must have 12 numbers");
      }
      for (int j = 0; j < 12; ++j) {
        if (!cov[i][j].is_number() || !std::isfinite(cov[i][j].get<double>())) {
          return Fail(where + "[" + std::to_string(i) + "][" + std::to_string(j) +
                                       "]: must be a finite number");
        }
        C(i, j) = cov[i][j].get<double>();
      }
    }
    c.covariance = C;
  }
  if (doc.contains("units") && doc["units"].is_string()) c.units = doc["units"].get<std::string>();
  return out;
}

StatusOr<IncrementalCalibration> CalibrationStateFromFile(const CalibrationFile& file,
                                                          const std::string& name) {
  if (!file.noise) return Fail(name + ": noise: missing (no noise model)");
  if (!file.covariance) {
    return Fail(name + ": uncertainty.covariance: missing (calibrate with "
                                               "--method ml writes it)");
  }
  const InformationInverse<12> information = InvertInformation<12>(*file.covariance);
  if (information.singular) {
    return Fail(name + ": uncertainty.covariance: singular");
  }
  StatusOr<IncrementalCalibration> out =
      IncrementalCalibration::FromCalibration(file.X, file.Z, *file.noise, information.covariance);
  if (!out.ok()) out.check.message = name + ": " + out.check.message;
  return out;
}

std::string IncrementalToJson(const IncrementalCalibration& state, int stations_added) {
  json out;
  out["method"] = "incremental";
  out["X"] = MatrixJson(state.X().ToMatrix());
  out["Z"] = MatrixJson(state.Z().ToMatrix());
  const auto level = [](const NoiseLevel& l) {
    return json{{"rotation_deg", l.rotation_rad * kDegPerRad}, {"translation", l.translation}};
  };
  out["noise"] = {{"A", level(state.noise().A)}, {"B", level(state.noise().B)}};
  const StatusOr<Uncertainty> u = state.uncertainty();
  if (u.ok()) {
    json cov = json::array();
    for (int i = 0; i < 12; ++i) {
      json row = json::array();
      for (int j = 0; j < 12; ++j) row.push_back(u.value.covariance(i, j));
      cov.push_back(row);
    }
    out["uncertainty"] = UncertaintyBrief(u.value);
    out["uncertainty"]["covariance"] = cov;
  }
  out["stations_added"] = stations_added;
  out["gauss_newton_steps"] = state.gauss_newton_steps();
  return out.dump(2) + "\n";
}

std::string UnitsOfJson(const std::string& text) {
  const json doc = json::parse(text, nullptr, false);
  if (doc.is_object() && doc.contains("units") && doc["units"].is_string()) {
    return doc["units"].get<std::string>();
  }
  return "";
}

std::string DriftReportToJson(const DriftReport& report) {
  json out;
  out["consistent"] = report.consistent;
  out["verdict"] = report.verdict;
  out["change_estimated"] = report.change_estimated;
  if (report.change_estimated) {
    out["X"] = ChangeJson(report.X);
    out["Z"] = ChangeJson(report.Z);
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

StatusOr<CheckOutcome> RunCheck(const std::string& calibration_text, const std::string& calibration_name,
                                const std::string& data_text, const std::string& data_name,
                                DriftOptions options) {
  const StatusOr<CalibrationFile> calibration = ParseCalibrationJson(calibration_text, calibration_name);
  if (!calibration.ok()) return calibration.check;
  const StatusOr<Problem> data = ParseProblemJson(data_text);
  if (!data.ok()) return Check::Fail(data.check.status, data_name + ": " + data.check.message);
  CheckOutcome out;
  CalibrationEstimate estimate;
  estimate.X = calibration.value.X;
  estimate.Z = calibration.value.Z;
  estimate.covariance = calibration.value.covariance;
  if (data.value.noise) {
    estimate.noise = *data.value.noise;
  } else if (calibration.value.noise) {
    estimate.noise = *calibration.value.noise;
  } else {
    return Check::Fail(Status::kInvalidInput, data_name + ": noise: missing, and " + calibration_name +
                                                   " has none (the check needs the noise model)");
  }
  if (!estimate.covariance) {
    out.warnings.push_back(calibration_name +
                           " has no uncertainty.covariance; the calibration is taken as exact");
  }
  options.length_unit = calibration.value.units.empty() ? UnitsOfJson(data_text) : calibration.value.units;
  const StatusOr<DriftReport> report = CheckDrift(estimate, data.value.pairs, options);
  if (!report.ok()) return Check::Fail(report.check.status, data_name + ": " + report.check.message);
  out.report = report.value;
  return out;
}

StatusOr<UpdateOutcome> RunUpdate(const std::string& calibration_text, const std::string& calibration_name,
                                  const std::string& data_text, const std::string& data_name) {
  const StatusOr<CalibrationFile> calibration = ParseCalibrationJson(calibration_text, calibration_name);
  if (!calibration.ok()) return calibration.check;
  const StatusOr<Problem> data = ParseProblemJson(data_text);
  if (!data.ok()) return Check::Fail(data.check.status, data_name + ": " + data.check.message);
  StatusOr<IncrementalCalibration> state = CalibrationStateFromFile(calibration.value, calibration_name);
  if (!state.ok()) return state.check;
  const Check added = state.value.Add(data.value.pairs);
  if (!added.ok()) return Check::Fail(added.status, data_name + ": " + added.message);
  return UpdateOutcome{state.value, static_cast<int>(data.value.pairs.size())};
}

}  // namespace axzb
