#include "axzb/simulation/field.h"

#include <cmath>
#include <cstdlib>
#include <vector>

#include <Eigen/Geometry>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"

namespace axzb {

namespace {

bool NonNegativeFinite(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

bool FieldOptions::IsValid(std::string* error) const {
  if (num_stations < 1) {
    *error = "field simulation: the number of stations must be at least 1";
    return false;
  }
  if (!(NonNegativeFinite(rotation_spread_deg) && rotation_spread_deg <= 180.0 &&
        NonNegativeFinite(workspace) && workspace_center.allFinite() &&
        NonNegativeFinite(x_translation) && NonNegativeFinite(z_translation))) {
    *error = "field simulation: spreads and sizes must be finite and >= 0 (rotation spread <= 180 deg)";
    return false;
  }
  if (!(repeated_fraction >= 0.0 && repeated_fraction <= 1.0) || repeated_orientations < 1) {
    *error = "field simulation: repeated_fraction in [0, 1] and repeated_orientations >= 1";
    return false;
  }
  for (const NoiseLevel& l : {noise.A, noise.B}) {
    if (!(NonNegativeFinite(l.rotation_rad) && NonNegativeFinite(l.translation))) {
      *error = "field simulation: noise levels must be finite and >= 0";
      return false;
    }
  }
  return true;
}

Simulation SimulateField(const FieldOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) std::abort();
  Rng rng(DeriveSeed(options.seed, 10));
  Rng noise_a_rng(DeriveSeed(options.seed, 11));
  Rng noise_b_rng(DeriveSeed(options.seed, 12));
  const int n = options.num_stations;
  const double spread = options.rotation_spread_deg * kRadPerDeg;

  Simulation sim;
  sim.X_true = options.X ? *options.X
                         : Rigid3(UniformRotation(rng), options.x_translation * UniformUnitVector(rng));
  sim.Z_true = options.Z ? *options.Z
                         : Rigid3(UniformRotation(rng), options.z_translation * UniformUnitVector(rng));

  const Eigen::Matrix3d R0 = UniformRotation(rng);
  const Eigen::Vector3d single_axis = UniformUnitVector(rng);
  std::vector<Rigid3> flange(n);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d w = UniformInBall(spread, rng);
    if (options.motion == FieldMotion::kParallelAxes) w = rng.Uniform(-spread, spread) * single_axis;
    if (options.motion == FieldMotion::kPureTranslation) w.setZero();
    Eigen::Vector3d t;
    for (int k = 0; k < 3; ++k) t(k) = options.workspace * rng.Uniform(-0.5, 0.5);
    flange[i] = Rigid3(R0 * ExpSO3(w), options.workspace_center + t);
  }
  const int repeated = static_cast<int>(std::lround(options.repeated_fraction * n));
  const int sources = std::min(options.repeated_orientations, std::max(1, n - repeated));
  for (int i = 0; i < repeated && i < n; ++i) {
    const int source = std::min(n - 1, repeated + (i % sources));
    if (source != i) flange[i].rotation = flange[source].rotation;
  }

  const Rigid3 flange_from_x = sim.X_true.Inverse();
  for (const Rigid3& base_from_flange : flange) {
    const Rigid3 a = sim.Z_true * base_from_flange * flange_from_x;
    PosePair pair;
    pair.A = Perturb(a, options.noise.A, NoiseDistribution::kGaussian, noise_a_rng);
    pair.B = Perturb(base_from_flange, options.noise.B, NoiseDistribution::kGaussian, noise_b_rng);
    sim.problem.pairs.push_back(pair);
  }
  if (options.attach_noise_model) sim.problem.noise = options.noise;
  return sim;
}

}  // namespace axzb
