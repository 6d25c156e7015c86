#include "axzb/app/plan_json.h"

#include <optional>

#include <nlohmann/json.hpp>

#include "axzb/app/internal/image_json.h"
#include "axzb/app/internal/json_fields.h"
#include "axzb/app/internal/json_values.h"
#include "axzb/app/pose_json.h"
#include "axzb/core/so3.h"
#include "axzb/images/setup.h"
#include "axzb/model/noise.h"
#include "axzb/simulation/kinematics.h"

namespace axzb {

using nlohmann::json;
using internal::JsonFields;

namespace {

// The pairs and noise, through calibrate's own reader.
StatusOr<Problem> ParsePairsAndNoise(const json& doc, const JsonFields& f) {
  json sub;
  const auto pairs = doc.find("pairs");
  sub["pairs"] = (pairs == doc.end() || pairs->is_null()) ? json::array() : *pairs;
  const auto noise = doc.find("noise");
  if (noise != doc.end()) sub["noise"] = *noise;
  StatusOr<Problem> problem = ParseProblemJson(sub.dump());
  if (!problem.ok()) return f.Wrap(problem.check);
  return problem;
}

StatusOr<DhJoint> ParseDhJoint(const json& joint, const std::string& where, const JsonFields& f) {
  if (!joint.is_object()) return f.Error(where, "must be an object");
  DhJoint dj;
  double* fields[] = {&dj.alpha_rad, &dj.a, &dj.d, &dj.theta_offset_rad, &dj.min_rad, &dj.max_rad};
  const char* keys[] = {"alpha_deg", "a", "d", "theta_offset_deg", "min_deg", "max_deg"};
  for (int k = 0; k < 6; ++k) {
    const bool optional = k == 3;
    if (optional && joint.find(keys[k]) == joint.end()) continue;
    const StatusOr<double> v = f.Number(joint, keys[k], where);
    if (!v.ok()) return v.check;
    const bool angle = k == 0 || k >= 3;
    *fields[k] = angle ? v.value * kRadPerDeg : v.value;
  }
  if (!(dj.min_rad <= dj.max_rad)) return f.Error(where, "min_deg must be <= max_deg");
  return dj;
}

StatusOr<Robot> ParseRobotJson(const json& j, const JsonFields& f) {
  if (j.is_string()) {
    std::optional<Robot> robot = StringToRobot(j.get<std::string>());
    if (!robot) {
      return f.Error("robot", "'" + j.get<std::string>() + "' is not a built-in robot (known: " +
                                  RobotNames() + "; or give {\"dh\": [...]})");
    }
    return *robot;
  }
  if (!j.is_object()) return f.Error("robot", "must be a name or {\"dh\": [...]}");
  Robot robot;
  robot.name = j.value("name", std::string("dh"));
  const auto dh = j.find("dh");
  if (dh == j.end() || !dh->is_array() || dh->empty()) {
    return f.Error("robot.dh", "must be a non-empty array of joints");
  }
  for (size_t k = 0; k < dh->size(); ++k) {
    const StatusOr<DhJoint> joint = ParseDhJoint((*dh)[k], "robot.dh[" + std::to_string(k) + "]", f);
    if (!joint.ok()) return joint.check;
    robot.joints.push_back(joint.value);
  }
  return robot;
}

StatusOr<std::vector<Rigid3>> ParseCandidatesJson(const json& candidates, const JsonFields& f) {
  if (!candidates.is_array()) return f.Error("candidates", "must be an array of 4x4 flange poses");
  std::vector<Rigid3> out;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const StatusOr<Rigid3> pose =
        internal::ParseRigidJson(candidates[i], "candidates[" + std::to_string(i) + "]");
    if (!pose.ok()) return f.Wrap(pose.check);
    out.push_back(pose.value);
  }
  return out;
}

// "setup", "camera", "target" and the optional "view" limits.
StatusOr<ViewConstraint> ParseViewJson(const json& doc, const JsonFields& f) {
  ViewConstraint view;
  const json& setup = doc["setup"];
  const std::optional<CameraSetup> s =
      setup.is_string() ? StringToSetup(setup.get<std::string>()) : std::nullopt;
  if (!s) return f.Error("setup", "must be \"eye-in-hand\" or \"eye-to-hand\"");
  view.setup = *s;
  for (const char* key : {"camera", "target"}) {
    if (doc.find(key) == doc.end()) {
      return f.Error(key, "missing (a \"setup\" needs a camera and a target, as in a "
                          "calibrate-images manifest)");
    }
  }
  const StatusOr<CameraModel> camera = internal::ParseCameraJson(doc["camera"], f);
  if (!camera.ok()) return camera.check;
  if (camera.value.width <= 0) return f.Error("camera.image_size", "missing (the view check needs it)");
  const StatusOr<Target> target = internal::ParseTargetJson(doc["target"], f);
  if (!target.ok()) return target.check;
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
      const StatusOr<double> v = f.Number(*limits, key, "view");
      if (!v.ok()) return v.check;
      *field = v.value;
    }
  }
  std::string error;
  if (!view.IsValid(&error)) return f.Error("", error);
  return view;
}

StatusOr<PlanRequest> ParsePlanDocument(const json& doc, const JsonFields& f) {
  if (!doc.is_object()) {
    return f.Error("", "the top level must be a JSON object with \"X\", \"Z\", \"noise\" and \"candidates\"");
  }
  PlanRequest r;
  for (const char* key : {"X", "Z"}) {
    if (doc.find(key) == doc.end()) return f.Error(key, "missing (a 4x4 rigid transform)");
    const StatusOr<Rigid3> t = internal::ParseRigidJson(doc[key], key);
    if (!t.ok()) return f.Wrap(t.check);
    (key[0] == 'X' ? r.X : r.Z) = t.value;
  }
  if (doc.find("noise") == doc.end() || doc["noise"].is_null()) {
    return f.Error("noise", "missing (the planner needs the noise model, as calibrate's "
                            "{\"A\": {...}, \"B\": {...}})");
  }
  const StatusOr<Problem> problem = ParsePairsAndNoise(doc, f);
  if (!problem.ok()) return problem.check;
  r.pairs = problem.value.pairs;
  r.noise = *problem.value.noise;
  if (!HasNoiseScale(r.noise)) return f.Error("noise", "at least one level must be above zero");
  const auto candidates = doc.find("candidates");
  if (candidates != doc.end() && !candidates->is_null()) {
    StatusOr<std::vector<Rigid3>> poses = ParseCandidatesJson(*candidates, f);
    if (!poses.ok()) return poses.check;
    r.candidates = std::move(poses.value);
  }
  const auto robot = doc.find("robot");
  if (robot != doc.end() && !robot->is_null()) {
    StatusOr<Robot> parsed = ParseRobotJson(*robot, f);
    if (!parsed.ok()) return parsed.check;
    r.robot = std::move(parsed.value);
  }
  if (r.candidates.empty() && !r.robot) {
    return f.Error("candidates", "missing or empty (give flange poses, or \"robot\" to sample them)");
  }
  if (doc.find("samples") != doc.end()) {
    const StatusOr<long long> v = f.Integer(doc, "samples", "", 1, 10000000);
    if (!v.ok()) return v.check;
    r.samples = static_cast<int>(v.value);
  }
  if (doc.find("seed") != doc.end()) {
    const StatusOr<long long> v = f.Integer(doc, "seed", "", 0, 1ll << 62);
    if (!v.ok()) return v.check;
    r.seed = static_cast<uint64_t>(v.value);
  }
  if (doc.find("count") != doc.end()) {
    const StatusOr<long long> v = f.Integer(doc, "count", "", 1, 1000000);
    if (!v.ok()) return v.check;
    r.count = static_cast<int>(v.value);
  }
  const auto setup = doc.find("setup");
  if (setup != doc.end() && !setup->is_null()) {
    StatusOr<ViewConstraint> view = ParseViewJson(doc, f);
    if (!view.ok()) return view.check;
    r.view = std::move(view.value);
  }
  return r;
}

json PlannedStationToJson(const PlannedStation& s, const PlanOutcome& outcome) {
  json st;
  st["index"] = s.index;
  st["robot"] = internal::RigidToJson(s.base_from_flange);
  if (!outcome.joints.empty()) {
    json q = json::array();
    const Eigen::VectorXd& joints = outcome.joints[s.index];
    for (Eigen::Index k = 0; k < joints.size(); ++k) q.push_back(joints(k) * kDegPerRad);
    st["joints_deg"] = q;
  }
  st["expected"] = s.expected ? internal::UncertaintyLevelsToJson(*s.expected) : json(nullptr);
  return st;
}

}  // namespace

StatusOr<PlanRequest> ParsePlanJson(const std::string& text, const std::string& name) {
  const JsonFields f(name);
  const StatusOr<json> doc = f.Parse(text);
  if (!doc.ok()) return doc.check;
  return ParsePlanDocument(doc.value, f);
}

std::string PlanToJson(const PlanOutcome& outcome, const PlanOptions& options) {
  json out;
  out["criterion"] = PlanCriterionToString(options.criterion);
  json stations = json::array();
  for (const PlannedStation& s : outcome.plan.stations) stations.push_back(PlannedStationToJson(s, outcome));
  out["stations"] = stations;
  out["candidates"] = {{"total", outcome.candidates.size()}, {"usable", outcome.usable}};
  out["normalized_trace"] = outcome.plan.normalized_trace;
  out["greedy_normalized_trace"] = outcome.plan.greedy_normalized_trace;
  out["exchanges"] = outcome.plan.exchanges;
  out["guard_rounds"] = outcome.plan.guard_rounds;
  if (outcome.plan.random_median_rms) {
    const Eigen::Vector4d& r = *outcome.plan.random_median_rms;
    out["random_median"] = internal::ErrorLevelsToJson(r(0), r(1), r(2), r(3));
  }
  return out.dump(2) + "\n";
}

}  // namespace axzb
