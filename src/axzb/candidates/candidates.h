// Candidate stations for the planner (plan.h): flange poses a robot can
// reach, and the view constraint that keeps those from which the camera
// sees the whole target.
//
// Frames (setup.h): B = base_from_flange; the view of a candidate is
// predicted from the current X and Z as camera_from_target =
// CameraFromTarget(setup, X, Z, B):
//   eye-in-hand: X = camera_from_flange, Z = target_from_base,
//                camera_from_target = X inv(B) inv(Z);
//   eye-to-hand: X = target_from_flange, Z = camera_from_base,
//                camera_from_target = Z B inv(X).
#ifndef AXZB_CANDIDATES_CANDIDATES_H_
#define AXZB_CANDIDATES_CANDIDATES_H_

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/images/camera.h"
#include "axzb/images/setup.h"
#include "axzb/images/target.h"
#include "axzb/simulation/kinematics.h"

namespace axzb {

// `count` joint vectors uniform within the robot's joint limits (seeded,
// deterministic) and their flange poses (ForwardKinematics).
struct JointSamples {
  std::vector<Eigen::VectorXd> joints;  // radians
  std::vector<Rigid3> base_from_flange;
};
JointSamples SampleJointSpace(const Robot& robot, int count, uint64_t seed);

// When a predicted view is usable: every target point in front of the
// camera and inside the image (with a margin), the line of sight to the
// target's centre within max_view_angle_deg of the target's normal, the
// centre's distance within [min_distance, max_distance] (the data's unit),
// and the points' bounding box at least min_image_fraction of the image
// diagonal (a target too small to detect well).
struct ViewConstraint {
  CameraSetup setup = CameraSetup::kEyeInHand;
  CameraModel camera;
  Target target;
  double max_view_angle_deg = 60.0;
  double min_distance = 0.0;
  double max_distance = std::numeric_limits<double>::infinity();
  double margin_px = 0.0;
  double min_image_fraction = 0.1;

  // A valid camera (with its image size) and target; 0 < max_view_angle_deg
  // < 90; 0 <= min_distance < max_distance; margin_px >= 0;
  // 0 <= min_image_fraction < 1.
  bool IsValid(std::string* error) const;
};

struct ViewCheck {
  bool visible = false;
  std::string reason;       // why not, when not visible
  double distance = 0.0;    // camera to the target's centre
  double view_angle_deg = 0.0;
};
// Whether `camera_from_target` is a usable view (trusts a valid constraint).
ViewCheck CheckView(const ViewConstraint& constraint, const Rigid3& camera_from_target);

// The indices of the candidates whose predicted view is usable. Fails with
// kInvalidOptions on an invalid constraint, kInvalidInput on non-rigid X, Z.
StatusOr<std::vector<int>> VisibleCandidates(const std::vector<Rigid3>& base_from_flange,
                                             const Rigid3& X, const Rigid3& Z,
                                             const ViewConstraint& constraint);

// Flange poses that put the camera at a view of the target (for benchmarks
// and examples): distance uniform in [min_distance, max_distance], tilt from
// the target's normal uniform in [0, max_tilt_deg] (in angle, as SampleViews
// of render.h draws it), azimuth uniform, roll
// about the optical axis uniform in [-max_roll_deg, max_roll_deg]
// (ViewOfTarget, render.h), then B from camera_from_target and X, Z (the
// inverse of the frames above). Seeded, deterministic.
struct ViewPoseOptions {
  double min_distance = 400.0;
  double max_distance = 700.0;
  double max_tilt_deg = 50.0;
  double max_roll_deg = 180.0;
  bool IsValid(std::string* error) const;
};
std::vector<Rigid3> FlangePosesForViews(CameraSetup setup, const Target& target, const Rigid3& X,
                                        const Rigid3& Z, int count, uint64_t seed,
                                        const ViewPoseOptions& options = {});

}  // namespace axzb

#endif  // AXZB_CANDIDATES_CANDIDATES_H_
