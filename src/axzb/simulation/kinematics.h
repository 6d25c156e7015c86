// Serial-robot forward kinematics with standard Denavit-Hartenberg
// parameters, and the robot models the simulator uses.
//
// Standard (distal) DH: the transform from link i-1 to link i is
//     T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i),
// and base_from_flange = T_1 T_2 ... T_n. Angles in radians, lengths in mm.
#ifndef AXZB_SIMULATION_KINEMATICS_H_
#define AXZB_SIMULATION_KINEMATICS_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/rigid3.h"

namespace axzb {

struct DhJoint {
  double alpha_rad = 0.0;
  double a = 0.0;
  double d = 0.0;
  double theta_offset_rad = 0.0;  // added to the joint variable
  double min_rad = -3.14159265358979323846;  // joint limits
  double max_rad = 3.14159265358979323846;
};

struct Robot {
  std::string name;
  std::vector<DhJoint> joints;
};

// base_from_flange at joint vector q (one entry per joint, radians).
// q.size() must equal robot.joints.size().
Rigid3 ForwardKinematics(const Robot& robot, const Eigen::VectorXd& q);

// The PUMA 560 of the paper's Table 1 (docs/paper.md section 5) with its joint
// limits in degrees: [-160,160], [-45,225], [-225,45], [-110,170],
// [-100,100], [-266,266].
Robot Puma560();

// A second model for tests: the Universal Robots UR5 (standard DH, mm):
// d = (89.159, 0, 0, 109.15, 94.65, 82.3), a = (0, -425, -392.25, 0, 0, 0),
// alpha = (90, 0, 0, 90, -90, 0) degrees, joints within +-360 degrees.
Robot Ur5();

// The robots above by name ("puma560", "ur5"); std::nullopt for another
// name. RobotNames() lists them ("puma560, ur5") for messages.
std::optional<Robot> StringToRobot(const std::string& name);
std::string RobotNames();

}  // namespace axzb

#endif  // AXZB_SIMULATION_KINEMATICS_H_
