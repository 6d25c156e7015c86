// The JSON form of the image-level values the manifest (image_manifest.h)
// and the planner's input (plan_json.h) share: the target and the camera,
// one reader and one writer each; internal, not installed. No OpenCV.
//
//   target  {"type": "chessboard" | "circles" | "acircles", "cols": C,
//            "rows": R, "square": S}
//         | {"type": "charuco", "squares_x": SX, "squares_y": SY,
//            "square": S, "marker": M, "dictionary": "DICT_6X6_250" or id}
//   camera  {"K": 3x3, "dist": [...], "image_size": [w, h]}; dist and
//           image_size may be absent (width = height = 0: not given)
#ifndef AXZB_APP_INTERNAL_IMAGE_JSON_H_
#define AXZB_APP_INTERNAL_IMAGE_JSON_H_

#include <nlohmann/json.hpp>

#include "axzb/app/internal/json_fields.h"
#include "axzb/core/status.h"
#include "axzb/images/camera.h"
#include "axzb/images/target.h"

namespace axzb::internal {

// Grid dimensions beyond this are refused before Target sees them (its
// point count is an int product); likewise image sides.
constexpr long long kMaxGridSize = 1000;
constexpr long long kMaxImageSide = 1 << 20;

// Messages "<file>: target.cols: ...", then Target::IsValid's.
StatusOr<Target> ParseTargetJson(const nlohmann::json& j, const JsonFields& f);
// Messages "<file>: camera.K[1]: ...", then CameraModel::IsValid's (a size
// left at 0 does not count against it: CheckCameraWithoutSize).
StatusOr<CameraModel> ParseCameraJson(const nlohmann::json& j, const JsonFields& f);

// CameraModel::IsValid for K and dist when the image size is not given
// (width = height = 0); the message is IsValid's.
Check CheckCameraWithoutSize(const CameraModel& camera);

nlohmann::json TargetToJson(const Target& target);
nlohmann::json CameraToJson(const CameraModel& camera);

}  // namespace axzb::internal

#endif  // AXZB_APP_INTERNAL_IMAGE_JSON_H_
