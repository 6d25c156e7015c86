#include "axzb/simulation/robot_errors.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "axzb/core/so3.h"

namespace axzb {

bool RobotErrorOptions::IsValid(std::string* error) const {
  for (double v : {joint_offset_sigma_deg, twist_sigma_deg, link_sigma, pose_rotation_sigma_deg,
                   pose_translation_sigma}) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      *error = "robot error options: every deviation must be a finite number >= 0";
      return false;
    }
  }
  return true;
}

Robot PerturbRobot(const Robot& nominal, const RobotErrorOptions& options) {
  Rng rng(DeriveSeed(options.seed, 0));
  Robot robot = nominal;
  robot.name = nominal.name + " (perturbed)";
  for (DhJoint& j : robot.joints) {
    j.theta_offset_rad += options.joint_offset_sigma_deg * kRadPerDeg * rng.Gaussian();
    j.alpha_rad += options.twist_sigma_deg * kRadPerDeg * rng.Gaussian();
    j.a += options.link_sigma * rng.Gaussian();
    j.d += options.link_sigma * rng.Gaussian();
  }
  return robot;
}

namespace {

// The pose error (Log(R_want^T R), (t - t_want) / length), 6 x 1.
Eigen::Matrix<double, 6, 1> PoseError(const Rigid3& pose, const Rigid3& want, double length) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = LogSO3(want.rotation.transpose() * pose.rotation);
  e.tail<3>() = (pose.translation - want.translation) / length;
  return e;
}

// q with every angle moved by whole turns into the joint limits, if it can be.
bool IntoLimits(const Robot& robot, Eigen::VectorXd& q) {
  for (int i = 0; i < q.size(); ++i) {
    const DhJoint& j = robot.joints[i];
    q(i) = std::remainder(q(i), 2.0 * kPi);
    while (q(i) < j.min_rad && q(i) + 2.0 * kPi <= j.max_rad) q(i) += 2.0 * kPi;
    while (q(i) > j.max_rad && q(i) - 2.0 * kPi >= j.min_rad) q(i) -= 2.0 * kPi;
    if (q(i) < j.min_rad || q(i) > j.max_rad) return false;
  }
  return true;
}

}  // namespace

std::optional<Eigen::VectorXd> InverseKinematics(const Robot& robot, const Rigid3& pose,
                                                 const std::optional<Eigen::VectorXd>& start,
                                                 Rng& rng, int attempts) {
  const int n = static_cast<int>(robot.joints.size());
  double length = 0.0;
  for (const DhJoint& j : robot.joints) length += std::abs(j.a) + std::abs(j.d);
  length = std::max(length / std::max(n, 1), 1e-9);
  for (int attempt = 0; attempt < attempts; ++attempt) {
    Eigen::VectorXd q(n);
    if (attempt == 0 && start && start->size() == n) {
      q = *start;
    } else {
      for (int i = 0; i < n; ++i) q(i) = rng.Uniform(robot.joints[i].min_rad, robot.joints[i].max_rad);
    }
    double lambda = 1e-3;
    Eigen::Matrix<double, 6, 1> e = PoseError(ForwardKinematics(robot, q), pose, length);
    for (int it = 0; it < 200 && e.norm() > 1e-13; ++it) {
      Eigen::MatrixXd J(6, n);
      for (int i = 0; i < n; ++i) {
        const double h = 1e-7;
        Eigen::VectorXd qp = q, qm = q;
        qp(i) += h;
        qm(i) -= h;
        J.col(i) = (PoseError(ForwardKinematics(robot, qp), pose, length) -
                    PoseError(ForwardKinematics(robot, qm), pose, length)) /
                   (2.0 * h);
      }
      const Eigen::MatrixXd H = J.transpose() * J;
      const Eigen::VectorXd g = J.transpose() * e;
      bool improved = false;
      for (int tries = 0; tries < 20 && !improved; ++tries) {
        const Eigen::MatrixXd damped =
            H + lambda * Eigen::MatrixXd(H.diagonal().cwiseMax(1e-12).asDiagonal());
        const Eigen::VectorXd step = -damped.ldlt().solve(g);
        const Eigen::VectorXd next = q + step;
        const Eigen::Matrix<double, 6, 1> e_next =
            PoseError(ForwardKinematics(robot, next), pose, length);
        if (e_next.norm() < e.norm()) {
          q = next;
          e = e_next;
          lambda = std::max(1e-9, lambda / 10.0);
          improved = true;
        } else {
          lambda *= 10.0;
        }
      }
      if (!improved) break;
    }
    if (e.head<3>().norm() < 1e-9 && e.tail<3>().norm() * length < 1e-9 * std::max(1.0, length) &&
        IntoLimits(robot, q)) {
      return q;
    }
  }
  return std::nullopt;
}

Rigid3 AddPoseNoise(const Rigid3& pose, const RobotErrorOptions& options, Rng& rng) {
  const double s_r = options.pose_rotation_sigma_deg * kRadPerDeg;
  const double s_t = options.pose_translation_sigma;
  const Eigen::Vector3d w(s_r * rng.Gaussian(), s_r * rng.Gaussian(), s_r * rng.Gaussian());
  const Eigen::Vector3d v(s_t * rng.Gaussian(), s_t * rng.Gaussian(), s_t * rng.Gaussian());
  return Rigid3(pose.rotation * ExpSO3(w), pose.translation + v);
}

}  // namespace axzb
