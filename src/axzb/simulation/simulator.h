// The paper's simulation (docs/paper.md section 5), shared by the tests, the
// benchmarks, the study and the CLI.
//
// For station i: a joint vector q_i uniform within the robot's joint limits,
// B_i = base_from_flange = ForwardKinematics(q_i), and
// A_i = world_from_camera = Z B_i X^-1 (so A_i X = Z B_i holds exactly);
// then noise on A_i and/or B_i per the noise case. A noisy pose is
// (R Exp(w), t + v), w and v with independent components per axis (the
// docs/formats.md perturbation), either uniform on (-h, h) with h = sqrt(3) sigma
// (the paper's noise: sigma = 0.5 / sqrt(3) degrees and 1 / sqrt(3) mm are
// its (-0.5, 0.5) degrees and (-1, 1) mm) or Gaussian with deviation sigma.
//
// Deterministic: the same options give the same stations and noise, bit for
// bit, on every platform (random.h). The stations depend only on the seed
// and the count, and the noise of A (of B) only on the seed, so the four
// noise cases of one seed share their stations, and cases 2 and 4 share the
// noise of A.
#ifndef AXZB_SIMULATION_SIMULATOR_H_
#define AXZB_SIMULATION_SIMULATOR_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"
#include "axzb/core/random.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/so3.h"
#include "axzb/simulation/kinematics.h"

namespace axzb {

// The paper's four noise cases, numbered as in the paper.
enum class NoiseCase { kNone = 1, kOnA = 2, kOnB = 3, kOnBoth = 4 };
enum class NoiseDistribution { kUniform, kGaussian };

const char* NoiseDistributionToString(NoiseDistribution d);
std::optional<NoiseDistribution> StringToNoiseDistribution(const std::string& s);

// Ground truth of the paper, equations (17a) and (17b), orthonormalized
// (ProjectToSO3) because they are printed with 5 digits. The printed X has
// X(1,3) = 0.19356, which makes it far from a rotation (||X^T X - I|| =
// 0.54); with -0.19356 it is orthonormal to 2e-5 and its third column is the
// cross product of the first two, so we read a lost minus sign.
Rigid3 PaperX();  // camera_from_flange
Rigid3 PaperZ();  // world_from_base

struct SimulationOptions {
  Robot robot = Puma560();
  Rigid3 X = PaperX();
  Rigid3 Z = PaperZ();
  int num_stations = 10;
  NoiseCase noise_case = NoiseCase::kOnBoth;
  NoiseDistribution distribution = NoiseDistribution::kUniform;
  // Standard deviation per axis; the defaults are the paper's uniform noise.
  double rotation_sigma_deg = 0.5 / 1.7320508075688772;
  double translation_sigma = 1.0 / 1.7320508075688772;  // mm
  uint64_t seed = 1;

  bool IsValid(std::string* error) const;
};

struct Simulation {
  // The pairs, and the noise model that generated them (standard deviations;
  // zero on a side without noise).
  Problem problem;
  Rigid3 X_true;
  Rigid3 Z_true;
  std::vector<Eigen::VectorXd> joints;  // q_i, radians
};

// Requires options.IsValid(); aborts otherwise (a programmer error).
Simulation Simulate(const SimulationOptions& options);

// A hard instance for the certificate's tests and benchmark: the paper's
// robot, 3 + seed % 10 stations, Gaussian rotation noise of a deviation
// drawn uniformly in [1, 40] deg (on A; on A and B for every fourth seed),
// 1 mm translation noise; every third seed in metres instead of
// millimetres. Simulate's seed is seed_base + seed (the benchmark uses other
// instances than the tests).
Problem SimulateHardInstance(uint64_t seed, uint64_t seed_base);

// The same for given flange poses instead of joint samples (other robots,
// planned stations, random poses): B_i = base_from_flange[i] before noise,
// A_i = Z B_i X^-1, then the noise of options (its robot, num_stations are
// not used; joints stays empty). The noise streams are those of Simulate,
// so the same seed and poses give the same noise.
Simulation SimulateStations(const std::vector<Rigid3>& base_from_flange,
                            const SimulationOptions& options);

// `count` flange poses with rotations uniform on SO(3) (or, with
// max_angle_rad < pi, within that angle of the identity) and translations
// uniform in the box [lo, hi] (the data's unit), seeded.
std::vector<Rigid3> RandomFlangePoses(int count, uint64_t seed, const Eigen::Vector3d& lo,
                                      const Eigen::Vector3d& hi, double max_angle_rad = kPi);

// A noisy copy of `pose` per the docs/formats.md perturbation.
Rigid3 Perturb(const Rigid3& pose, const NoiseLevel& sigma,
               NoiseDistribution distribution, Rng& rng);

}  // namespace axzb

#endif  // AXZB_SIMULATION_SIMULATOR_H_
