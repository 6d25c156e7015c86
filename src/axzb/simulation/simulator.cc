#include "axzb/simulation/simulator.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include <Eigen/Geometry>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"

namespace axzb {

const char* NoiseDistributionToString(NoiseDistribution d) {
  return d == NoiseDistribution::kUniform ? "uniform" : "gaussian";
}

std::optional<NoiseDistribution> StringToNoiseDistribution(const std::string& s) {
  if (s == "uniform") return NoiseDistribution::kUniform;
  if (s == "gaussian") return NoiseDistribution::kGaussian;
  return std::nullopt;
}

Rigid3 PaperX() {
  Eigen::Matrix3d r;
  r << -0.97651, -0.09468, -0.19356,  //
      0.06362, -0.98493, 0.16082,     //
      -0.20587, 0.14473, 0.96782;
  return Rigid3(ProjectToSO3(r), Eigen::Vector3d(9.190, 5.397, 62.648));
}

Rigid3 PaperZ() {
  Eigen::Matrix3d r;
  r << -0.99908, -0.03266, 0.02786,  //
      0.02737, 0.01553, 0.99950,     //
      -0.03308, 0.99935, -0.01462;
  return Rigid3(ProjectToSO3(r), Eigen::Vector3d(164.226, 301.638, -962.841));
}

bool SimulationOptions::IsValid(std::string* error) const {
  if (num_stations < 1) {
    *error = "simulation: the number of stations must be at least 1";
    return false;
  }
  if (robot.joints.empty()) {
    *error = "simulation: the robot has no joints";
    return false;
  }
  for (const DhJoint& j : robot.joints) {
    if (!(std::isfinite(j.alpha_rad) && std::isfinite(j.a) && std::isfinite(j.d) &&
          std::isfinite(j.theta_offset_rad) && std::isfinite(j.min_rad) && std::isfinite(j.max_rad))) {
      *error = "simulation: a joint has a non-finite parameter or limit";
      return false;
    }
    if (!(j.min_rad <= j.max_rad)) {
      *error = "simulation: a joint has min > max";
      return false;
    }
  }
  for (const auto& [name, pose] : {std::pair<const char*, const Rigid3*>{"simulation: X", &X},
                                   std::pair<const char*, const Rigid3*>{"simulation: Z", &Z}}) {
    const Check check = CheckRigid(*pose, name);
    if (!check.ok()) {
      *error = check.message;
      return false;
    }
  }
  if (!(rotation_sigma_deg >= 0.0 && std::isfinite(rotation_sigma_deg) &&
        translation_sigma >= 0.0 && std::isfinite(translation_sigma))) {
    *error = "simulation: noise levels must be finite and >= 0";
    return false;
  }
  const int c = static_cast<int>(noise_case);
  if (c < 1 || c > 4) {
    *error = "simulation: the noise case must be 1, 2, 3 or 4";
    return false;
  }
  return true;
}

namespace {
double Sample(double sigma, NoiseDistribution distribution, Rng& rng) {
  if (distribution == NoiseDistribution::kGaussian) return sigma * rng.Gaussian();
  const double h = std::sqrt(3.0) * sigma;
  return rng.Uniform(-h, h);
}
}  // namespace

Rigid3 Perturb(const Rigid3& pose, const NoiseLevel& sigma,
               NoiseDistribution distribution, Rng& rng) {
  Eigen::Vector3d w, v;
  for (int k = 0; k < 3; ++k) w(k) = Sample(sigma.rotation_rad, distribution, rng);
  for (int k = 0; k < 3; ++k) v(k) = Sample(sigma.translation, distribution, rng);
  return Rigid3(pose.rotation * ExpSO3(w), pose.translation + v);
}

Simulation Simulate(const SimulationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) std::abort();
  Rng station_rng(DeriveSeed(options.seed, 0));
  std::vector<Rigid3> flange_poses;
  std::vector<Eigen::VectorXd> joints;
  const size_t dof = options.robot.joints.size();
  for (int i = 0; i < options.num_stations; ++i) {
    Eigen::VectorXd q(dof);
    for (size_t j = 0; j < dof; ++j) {
      q(j) = station_rng.Uniform(options.robot.joints[j].min_rad,
                                 options.robot.joints[j].max_rad);
    }
    flange_poses.push_back(ForwardKinematics(options.robot, q));
    joints.push_back(q);
  }
  Simulation sim = SimulateStations(flange_poses, options);
  sim.joints = joints;
  return sim;
}

Simulation SimulateStations(const std::vector<Rigid3>& base_from_flange_poses,
                            const SimulationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) std::abort();
  Rng noise_a_rng(DeriveSeed(options.seed, 1));
  Rng noise_b_rng(DeriveSeed(options.seed, 2));

  const NoiseLevel sigma{options.rotation_sigma_deg * kRadPerDeg,
                         options.translation_sigma};
  const bool noisy_a = options.noise_case == NoiseCase::kOnA ||
                       options.noise_case == NoiseCase::kOnBoth;
  const bool noisy_b = options.noise_case == NoiseCase::kOnB ||
                       options.noise_case == NoiseCase::kOnBoth;

  Simulation sim;
  sim.X_true = options.X;
  sim.Z_true = options.Z;
  const Rigid3 flange_from_camera = options.X.Inverse();
  for (const Rigid3& base_from_flange : base_from_flange_poses) {
    const Rigid3 world_from_camera = options.Z * base_from_flange * flange_from_camera;
    // Draw the noise even when it is not applied, so that each stream's
    // position depends only on the station index.
    const Rigid3 noisy_a_pose = Perturb(world_from_camera, sigma, options.distribution, noise_a_rng);
    const Rigid3 noisy_b_pose = Perturb(base_from_flange, sigma, options.distribution, noise_b_rng);
    PosePair pair;
    pair.A = noisy_a ? noisy_a_pose : world_from_camera;
    pair.B = noisy_b ? noisy_b_pose : base_from_flange;
    sim.problem.pairs.push_back(pair);
  }
  NoiseModel noise;
  if (noisy_a) noise.A = sigma;
  if (noisy_b) noise.B = sigma;
  sim.problem.noise = noise;
  return sim;
}

std::vector<Rigid3> RandomFlangePoses(int count, uint64_t seed, const Eigen::Vector3d& lo,
                                      const Eigen::Vector3d& hi, double max_angle_rad) {
  Rng rng(seed);
  std::vector<Rigid3> poses;
  for (int i = 0; i < count; ++i) {
    // A uniform rotation (a normalized Gaussian quaternion), kept when within
    // max_angle_rad of the identity.
    Eigen::Quaterniond q;
    do {
      q = Eigen::Quaterniond(rng.Gaussian(), rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    } while (q.norm() < 1e-6 ||
             2.0 * std::acos(std::min(1.0, std::abs(q.normalized().w()))) > max_angle_rad);
    Eigen::Vector3d t;
    for (int k = 0; k < 3; ++k) t(k) = rng.Uniform(lo(k), hi(k));
    poses.emplace_back(q.normalized().toRotationMatrix(), t);
  }
  return poses;
}

Problem SimulateHardInstance(uint64_t seed, uint64_t seed_base) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  SimulationOptions o;
  o.num_stations = 3 + static_cast<int>(seed % 10);
  o.noise_case = seed % 4 == 0 ? NoiseCase::kOnBoth : NoiseCase::kOnA;
  o.distribution = NoiseDistribution::kGaussian;
  o.rotation_sigma_deg = std::uniform_real_distribution<double>(1.0, 40.0)(rng);
  o.translation_sigma = 1.0;
  o.seed = seed_base + seed;
  Problem problem = Simulate(o).problem;
  if (seed % 3 == 2) {
    problem.pairs = ScaleTranslations(problem.pairs, 1e-3);
    problem.noise->A.translation *= 1e-3;
    problem.noise->B.translation *= 1e-3;
  }
  return problem;
}

}  // namespace axzb
