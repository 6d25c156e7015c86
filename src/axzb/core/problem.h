// The problem the library solves, and its frame convention, stated once.
//
//     A_i X = Z B_i,        i = 1..n                    (1) of the paper
//
// Eye-in-hand, as in the paper (Zhang, Li, Ma, Hu; docs/paper.md section 1):
//   A_i = world_from_camera   the camera's pose in the world (calibration
//                             target) frame at station i: it maps camera
//                             coordinates into world coordinates;
//   B_i = base_from_flange    the flange (end effector) pose in the robot
//                             base frame, from forward kinematics;
//   X   = camera_from_flange  the hand-eye transform (unknown);
//   Z   = world_from_base     the robot-world transform (unknown).
// Both sides of (1) are then world_from_flange.
//
// Other conventions map onto (1) by inverting inputs:
//  - OpenCV's calibrateRobotWorldHandEye takes camera_from_world ("world2cam")
//    and flange_from_base ("base2gripper"): invert both to get A_i and B_i.
//    Its outputs base2world and gripper2cam are our Z and X.
//  - PnP (solvePnP) gives camera_from_target = camera_from_world: invert it.
//  - Eye-to-hand (camera fixed, target on the flange): with
//    A_i = camera_from_target and B_i = base_from_flange, (1) holds with
//    X = target_from_flange and Z = camera_from_base.
//
// Units: rotations are dimensionless; translations are in one length unit of
// the user's choice, the same for every A_i and B_i, and the results carry it.
#ifndef AXZB_CORE_PROBLEM_H_
#define AXZB_CORE_PROBLEM_H_

#include <optional>
#include <vector>

#include "axzb/core/rigid3.h"

namespace axzb {

// One station of the robot: the two measured poses of equation (1).
struct PosePair {
  Rigid3 A;  // world_from_camera
  Rigid3 B;  // base_from_flange
};

// Standard deviation of the measurement noise of one pose, per axis:
// the measured pose is R Exp(w), t + v with the true R, t and w, v zero-mean
// with covariance rotation_rad^2 I and translation^2 I (docs/formats.md).
// Zero means exact.
struct NoiseLevel {
  double rotation_rad = 0.0;
  double translation = 0.0;  // in the data's length unit
};

// Noise on A_i and on B_i, the same for every station.
struct NoiseModel {
  NoiseLevel A;
  NoiseLevel B;
};

// The data of one calibration: the pairs and, optionally, their noise model.
// Without a noise model, solvers that need a weighting choose their own.
struct Problem {
  std::vector<PosePair> pairs;
  std::optional<NoiseModel> noise;
};

// A copy of `pairs` with every translation multiplied by `factor`
// (a change of length unit); rotations are unchanged.
std::vector<PosePair> ScaleTranslations(const std::vector<PosePair>& pairs,
                                        double factor);

// A characteristic length of the data: the root mean square of the norms of
// all translations of A_i and B_i; 1 when they are all zero. Unit-invariant
// methods divide translations by it before solving and multiply after.
double CharacteristicLength(const std::vector<PosePair>& pairs);

}  // namespace axzb

#endif  // AXZB_CORE_PROBLEM_H_
