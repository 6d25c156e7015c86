// A robot that is not quite the one its controller believes in: the error
// model of the simulated image data sets (images/synthetic.h), so that tests
// and benchmarks see what real robots give, pose errors that repeat with the
// joint configuration rather than only noise.
//
// The true robot is the nominal one (kinematics.h, standard DH) with each
// joint's parameters perturbed once (the systematic part, drawn from the
// seed): theta_offset += N(0, joint_offset_sigma), alpha += N(0,
// twist_sigma), a += N(0, link_sigma), d += N(0, link_sigma). At a station
// the robot is really at base_from_flange = FK(true robot, q) for the joint
// vector q that reaches the wanted pose (InverseKinematics on the true
// robot); the controller reports FK(nominal robot, q), and that report
// carries a random error besides (per station, independent):
//     B_reported = (R Exp(w), t + v),  w ~ N(0, pose_rotation_sigma^2 I),
//                                      v ~ N(0, pose_translation_sigma^2 I),
// the CONTRACT.md perturbation. Angles in degrees, lengths in the robot's
// unit (mm for the built-in robots).
//
// Typical industrial arms after a factory calibration: joint offsets of a
// few hundredths of a degree, link errors of a few tenths of a millimetre,
// repeatability (the random part) of a few hundredths of a millimetre; the
// defaults are of that order.
#ifndef AXZB_SIMULATION_ROBOT_ERRORS_H_
#define AXZB_SIMULATION_ROBOT_ERRORS_H_

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "axzb/core/random.h"
#include "axzb/core/rigid3.h"
#include "axzb/simulation/kinematics.h"

namespace axzb {

struct RobotErrorOptions {
  // The systematic part: per-joint DH perturbations (standard deviations).
  double joint_offset_sigma_deg = 0.03;
  double twist_sigma_deg = 0.02;
  double link_sigma = 0.3;
  // The random part: per station, on the reported pose, per axis.
  double pose_rotation_sigma_deg = 0.005;
  double pose_translation_sigma = 0.03;
  uint64_t seed = 1;

  // Every deviation finite and >= 0.
  bool IsValid(std::string* error) const;
};

// The nominal robot with its DH parameters perturbed (header), from
// Rng(DeriveSeed(options.seed, 0)).
Robot PerturbRobot(const Robot& nominal, const RobotErrorOptions& options);

// A joint vector q within the joint limits with FK(robot, q) = pose to
// 1e-9 (radians and the robot's length unit), by damped Gauss-Newton from
// `start` (when given and of the right size), then from random starts of
// `rng`, at most `attempts` starts; std::nullopt when the pose is out of
// reach.
std::optional<Eigen::VectorXd> InverseKinematics(const Robot& robot, const Rigid3& pose,
                                                 const std::optional<Eigen::VectorXd>& start,
                                                 Rng& rng, int attempts = 20);

// The random part of the header on a reported pose.
Rigid3 AddPoseNoise(const Rigid3& pose, const RobotErrorOptions& options, Rng& rng);

}  // namespace axzb

#endif  // AXZB_SIMULATION_ROBOT_ERRORS_H_
