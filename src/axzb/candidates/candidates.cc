#include "axzb/candidates/candidates.h"

#include <algorithm>
#include <cmath>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/images/render.h"

namespace axzb {

JointSamples SampleJointSpace(const Robot& robot, int count, uint64_t seed) {
  JointSamples out;
  Rng rng(seed);
  for (int i = 0; i < count; ++i) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(robot.joints.size()));
    for (size_t j = 0; j < robot.joints.size(); ++j) {
      q(static_cast<Eigen::Index>(j)) = rng.Uniform(robot.joints[j].min_rad, robot.joints[j].max_rad);
    }
    out.base_from_flange.push_back(ForwardKinematics(robot, q));
    out.joints.push_back(q);
  }
  return out;
}

bool ViewConstraint::IsValid(std::string* error) const {
  std::string why;
  if (!camera.IsValid(&why)) {
    *error = "view constraint: camera: " + why;
    return false;
  }
  if (!target.IsValid(&why)) {
    *error = "view constraint: target: " + why;
    return false;
  }
  if (!(max_view_angle_deg > 0.0 && max_view_angle_deg < 90.0)) {
    *error = "view constraint: max_view_angle_deg must be in (0, 90)";
    return false;
  }
  if (!(min_distance >= 0.0 && min_distance < max_distance)) {
    *error = "view constraint: need 0 <= min_distance < max_distance";
    return false;
  }
  if (!(margin_px >= 0.0) || !(min_image_fraction >= 0.0 && min_image_fraction < 1.0)) {
    *error = "view constraint: need margin_px >= 0 and 0 <= min_image_fraction < 1";
    return false;
  }
  return true;
}

ViewCheck CheckView(const ViewConstraint& c, const Rigid3& camera_from_target) {
  ViewCheck out;
  const std::vector<Eigen::Vector3d> points = c.target.Points();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d in_camera = camera_from_target * p;
    if (!(in_camera.z() > 0.0)) {
      out.reason = "a target point is behind the camera";
      return out;
    }
    centre += in_camera;
  }
  centre /= static_cast<double>(points.size());
  out.distance = centre.norm();
  const Eigen::Vector3d normal = camera_from_target.rotation.col(2);
  out.view_angle_deg = kDegPerRad * std::acos(std::min(1.0, std::abs(normal.dot(centre)) / out.distance));
  if (out.view_angle_deg > c.max_view_angle_deg) {
    out.reason = "the target is seen at too oblique an angle";
    return out;
  }
  if (out.distance < c.min_distance || out.distance > c.max_distance) {
    out.reason = "the target is too near or too far";
    return out;
  }
  // Within the image, also without the distortion (a strong distortion can
  // fold points far outside back into the image).
  const std::vector<Eigen::Vector2d> pixels = ProjectPoints(c.camera, camera_from_target, points);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3d p = camera_from_target * points[k];
    const Eigen::Vector3d pinhole = c.camera.K * (p / p.z());
    for (const Eigen::Vector2d& u : {pixels[k], Eigen::Vector2d(pinhole.head<2>())}) {
      if (!u.allFinite() || u.x() < c.margin_px - 0.5 || u.y() < c.margin_px - 0.5 ||
          u.x() > c.camera.width - 0.5 - c.margin_px || u.y() > c.camera.height - 0.5 - c.margin_px) {
        out.reason = "the target is not wholly inside the image";
        return out;
      }
    }
    lo = lo.cwiseMin(pixels[k]);
    hi = hi.cwiseMax(pixels[k]);
  }
  const double diagonal = std::hypot(c.camera.width, c.camera.height);
  if ((hi - lo).norm() < c.min_image_fraction * diagonal) {
    out.reason = "the target is too small in the image";
    return out;
  }
  out.visible = true;
  return out;
}

StatusOr<std::vector<int>> VisibleCandidates(const std::vector<Rigid3>& base_from_flange,
                                             const Rigid3& X, const Rigid3& Z,
                                             const ViewConstraint& constraint) {
  std::string error;
  if (!constraint.IsValid(&error)) return Check::Fail(Status::kInvalidOptions, error);
  Check check = CheckRigid(X, "X");
  if (check.ok()) check = CheckRigid(Z, "Z");
  if (!check.ok()) return check;
  std::vector<int> out;
  for (size_t i = 0; i < base_from_flange.size(); ++i) {
    const Rigid3 camera_from_target = CameraFromTarget(constraint.setup, X, Z, base_from_flange[i]);
    if (CheckView(constraint, camera_from_target).visible) out.push_back(static_cast<int>(i));
  }
  return out;
}

bool ViewPoseOptions::IsValid(std::string* error) const {
  if (!(min_distance > 0.0 && min_distance <= max_distance && std::isfinite(max_distance))) {
    *error = "view pose options: need 0 < min_distance <= max_distance < inf";
    return false;
  }
  if (!(max_tilt_deg >= 0.0 && max_tilt_deg < 85.0 && max_roll_deg >= 0.0 && max_roll_deg <= 180.0)) {
    *error = "view pose options: need 0 <= max_tilt_deg < 85 and 0 <= max_roll_deg <= 180";
    return false;
  }
  return true;
}

std::vector<Rigid3> FlangePosesForViews(CameraSetup setup, const Target& target, const Rigid3& X,
                                        const Rigid3& Z, int count, uint64_t seed,
                                        const ViewPoseOptions& options) {
  std::vector<Rigid3> out;
  Rng rng(seed);
  const Rigid3 Z_inverse = Z.Inverse();
  for (int i = 0; i < count; ++i) {
    const double distance = rng.Uniform(options.min_distance, options.max_distance);
    // Uniform in angle, as render.h's SampleViews draws tilts.
    const double tilt = kRadPerDeg * rng.Uniform(0.0, options.max_tilt_deg);
    const double azimuth = rng.Uniform(0.0, 2.0 * kPi);
    const double roll = kRadPerDeg * rng.Uniform(-options.max_roll_deg, options.max_roll_deg);
    const Rigid3 camera_from_target = ViewOfTarget(target, distance, tilt, azimuth, roll);
    // Eye-in-hand: B = inv(Z) target_from_camera X; eye-to-hand: B = inv(Z)
    // camera_from_target X.
    const Rigid3 view = setup == CameraSetup::kEyeInHand ? camera_from_target.Inverse()
                                                          : camera_from_target;
    out.push_back(Z_inverse * view * X);
  }
  return out;
}

}  // namespace axzb
