// The two camera setups and how each maps onto A_i X = Z B_i (problem.h),
// with B_i = base_from_flange, the robot's pose at station i (docs/formats.md,
// calibrate-images):
//  - eye-in-hand (camera on the flange, target fixed in the cell):
//      A_i = target_from_camera,  X = camera_from_flange,  Z = target_from_base,
//      camera_from_target = X inv(B_i) inv(Z);
//  - eye-to-hand (camera fixed in the cell, target on the flange):
//      A_i = camera_from_target,  X = target_from_flange,  Z = camera_from_base,
//      camera_from_target = Z B_i inv(X).
#ifndef AXZB_IMAGES_SETUP_H_
#define AXZB_IMAGES_SETUP_H_

#include <optional>
#include <string>

#include "axzb/core/rigid3.h"
#include "axzb/model/observability.h"

namespace axzb {

enum class CameraSetup { kEyeInHand, kEyeToHand };

// "eye-in-hand", "eye-to-hand".
const char* SetupToString(CameraSetup setup);
std::optional<CameraSetup> StringToSetup(const std::string& name);

// camera_from_target at a station predicted from the robot pose and X, Z.
Rigid3 CameraFromTarget(CameraSetup setup, const Rigid3& X, const Rigid3& Z,
                        const Rigid3& base_from_flange);

// A_i of equation (1) from the camera's view of the target (PnP).
Rigid3 PoseA(CameraSetup setup, const Rigid3& camera_from_target);

// The frames X and Z map between, for messages (model/observability.h):
// eye-in-hand X = camera_from_flange, Z = target_from_base; eye-to-hand
// X = target_from_flange, Z = camera_from_base.
PoseFrames SetupFrames(CameraSetup setup);

}  // namespace axzb

#endif  // AXZB_IMAGES_SETUP_H_
