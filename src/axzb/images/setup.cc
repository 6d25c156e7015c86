#include "axzb/images/setup.h"

namespace axzb {

const char* SetupToString(CameraSetup setup) {
  return setup == CameraSetup::kEyeInHand ? "eye-in-hand" : "eye-to-hand";
}

std::optional<CameraSetup> StringToSetup(const std::string& name) {
  if (name == "eye-in-hand") return CameraSetup::kEyeInHand;
  if (name == "eye-to-hand") return CameraSetup::kEyeToHand;
  return std::nullopt;
}

Rigid3 CameraFromTarget(CameraSetup setup, const Rigid3& X, const Rigid3& Z,
                        const Rigid3& base_from_flange) {
  if (setup == CameraSetup::kEyeInHand) {
    // camera_from_flange * flange_from_base * base_from_target
    return X * base_from_flange.Inverse() * Z.Inverse();
  }
  // camera_from_base * base_from_flange * flange_from_target
  return Z * base_from_flange * X.Inverse();
}

Rigid3 PoseA(CameraSetup setup, const Rigid3& camera_from_target) {
  return setup == CameraSetup::kEyeInHand ? camera_from_target.Inverse() : camera_from_target;
}

PoseFrames SetupFrames(CameraSetup setup) {
  PoseFrames frames;
  frames.x_from = "flange";
  frames.z_from = "base";
  frames.x_to = setup == CameraSetup::kEyeInHand ? "camera" : "target";
  frames.z_to = setup == CameraSetup::kEyeInHand ? "target" : "camera";
  return frames;
}

}  // namespace axzb
