#include "axzb/app/image_calibration_json.h"

#include <nlohmann/json.hpp>

#include "axzb/app/internal/image_json.h"
#include "axzb/app/internal/json_values.h"
#include "axzb/core/so3.h"

namespace axzb {

using nlohmann::json;
using internal::RigidToJson;

namespace {

json StationToJson(const ImageStationReport& s, bool holdout) {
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
  if (holdout) station["holdout_rms_px"] = s.holdout_rms_px;
  return station;
}

json HoldoutToJson(const CrossValidationResult& holdout) {
  json folds = json::array();
  for (const CrossValidationFold& f : holdout.folds) {
    folds.push_back({{"held_out", f.held_out}, {"ok", f.ok}, {"num_points", f.num_points}, {"rms_px", f.rms_px}});
  }
  return {{"folds", holdout.folds.size()},
          {"rms_px", holdout.rms_px},
          {"num_points", holdout.num_points},
          {"per_fold", folds}};
}

json PoseStartToJson(const PoseStart& s) {
  json start = {{"method", s.method}, {"ok", s.ok}};
  if (!s.ok) {
    start["message"] = s.message;
    return start;
  }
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
  return start;
}

json IntrinsicsChoiceToJson(const ImageCalibrationResult& r) {
  json intrinsics = {{"refinement", CameraRefinementToString(r.camera_refinement)},
                     {"chosen_by", r.camera_choice ? (r.camera_choice->cross_validated ? "cross-validation" : "fallback")
                                                   : "option"}};
  if (!r.camera_choice) return intrinsics;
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
  return intrinsics;
}

}  // namespace

std::string ImageCalibrationToJson(const ImageCalibrationResult& r) {
  json out;
  out["setup"] = SetupToString(r.setup);
  out["X"] = RigidToJson(r.X);
  out["Z"] = RigidToJson(r.Z);
  out["camera"] = internal::CameraToJson(r.camera);
  out["camera_calibrated"] = r.camera_calibrated;
  out["camera_refined"] = r.camera_refined;
  out["reprojection_rms_px"] = r.reprojection_rms_px;
  out["pixel_sigma"] = r.pixel_sigma;
  out["used_stations"] = r.used_stations;
  out["used_points"] = r.used_points;
  json stations = json::array();
  for (const ImageStationReport& s : r.stations) stations.push_back(StationToJson(s, r.holdout.has_value()));
  out["stations"] = stations;
  if (r.uncertainty) {
    out["uncertainty"] = internal::UncertaintyToJson(*r.uncertainty);
    if (r.camera_covariance.size() > 0) {
      out["uncertainty"]["camera_covariance"] = internal::MatrixToJson(r.camera_covariance);
    }
  }
  out["start"] = {{"method", r.start_method},
                  {"X", RigidToJson(r.start_X)},
                  {"Z", RigidToJson(r.start_Z)},
                  {"rms_rotation_deg", r.start_rms_rotation_deg},
                  {"rms_translation", r.start_rms_translation}};
  json starts = json::array();
  for (const PoseStart& s : r.starts) starts.push_back(PoseStartToJson(s));
  out["starts"] = starts;
  out["intrinsics"] = IntrinsicsChoiceToJson(r);
  out["pnp_median_rms_px"] = r.pnp_median_rms_px;
  out["refinement"] = {{"iterations", r.refine_iterations},
                       {"rounds", r.refine_rounds},
                       {"scene_length", r.scene_length},
                       {"worst_sigma", {r.observability.worst_sigma(0) * kDegPerRad, r.observability.worst_sigma(1),
                                        r.observability.worst_sigma(2) * kDegPerRad, r.observability.worst_sigma(3)}}};
  if (r.holdout) out["holdout"] = HoldoutToJson(*r.holdout);
  out["warnings"] = r.warnings;
  out["timings"] = {{"detect_seconds", r.detect_seconds},
                    {"calibrate_seconds", r.calibrate_seconds},
                    {"holdout_seconds", r.holdout_seconds}};
  return out.dump(2) + "\n";
}

}  // namespace axzb
