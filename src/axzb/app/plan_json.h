// The JSON of `axzb plan` (docs/formats.md): its input, read into a
// PlanRequest (candidates/plan_request.h), and its output, written from a
// PlanOutcome.
//
// Input:
//   {"X": 4x4, "Z": 4x4,                 the current estimate or a guess
//    "noise": {...},                     as calibrate's (pose_json.h), required,
//                                        at least one level above zero
//    "pairs": [...],                     as calibrate's, optional
//    "candidates": [4x4, ...],           base_from_flange; or, instead:
//    "robot": "puma560" | "ur5"          joint-space samples of a built-in
//           | {"name": "...", "dh": [{"alpha_deg", "a", "d",
//              "theta_offset_deg" (optional), "min_deg", "max_deg"}, ...]},
//    "samples": 10000, "seed": 1,        how many, and their seed
//    "setup", "camera", "target",        as in the image manifest
//                                        (image_manifest.h): keep only
//                                        candidates whose view is usable
//                                        (candidates/candidates.h); the
//                                        camera needs its image_size
//    "view": {"max_angle_deg", "min_distance", "max_distance",
//             "margin_px", "min_image_fraction"},   optional limits
//    "count": K}                         optional (a caller's count wins)
// Poses are checked (core/validate.h) and snapped onto SO(3). Other keys
// are ignored. Errors name the file and the key ("plan.json:
// candidates[3][1][2]: must be a number").
#ifndef AXZB_APP_PLAN_JSON_H_
#define AXZB_APP_PLAN_JSON_H_

#include <string>

#include "axzb/candidates/plan_request.h"
#include "axzb/core/status.h"
#include "axzb/planning/plan.h"

namespace axzb {

// The plan input in `text`; `name` (the file) starts every message.
StatusOr<PlanRequest> ParsePlanJson(const std::string& text, const std::string& name);

// {"criterion", "stations": [{"index" (into the candidates), "robot" (4x4),
// "joints_deg" (sampled candidates), "expected": {"X": {"rotation_deg",
// "translation"}, "Z": {...}}, or null while X and Z are not determined}]
// in the order to visit them, "candidates": {"total", "usable"},
// "normalized_trace", "greedy_normalized_trace", "exchanges",
// "guard_rounds", "random_median": the median expected errors of random
// sets of the same size, as "expected", when the guard ran}.
std::string PlanToJson(const PlanOutcome& outcome, const PlanOptions& options);

}  // namespace axzb

#endif  // AXZB_APP_PLAN_JSON_H_
