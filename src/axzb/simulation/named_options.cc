#include "axzb/simulation/named_options.h"

#include <algorithm>
#include <optional>

#include "axzb/simulation/kinematics.h"

namespace axzb {

StatusOr<SimulationOptions> ToSimulationOptions(const NamedSimulationOptions& named) {
  SimulationOptions out;
  auto fail = [](const std::string& message) {
    return Check::Fail(Status::kInvalidOptions, message);
  };
  const std::optional<Robot> robot = StringToRobot(named.robot);
  if (!robot) return fail("unknown robot '" + named.robot + "' (known: " + RobotNames() + ")");
  const std::optional<NoiseDistribution> distribution = StringToNoiseDistribution(named.distribution);
  if (!distribution) {
    return fail("unknown noise distribution '" + named.distribution + "' (known: uniform, gaussian)");
  }
  SimulationOptions& o = out;
  o.robot = *robot;
  o.distribution = *distribution;
  o.noise_case = static_cast<NoiseCase>(named.noise_case);
  o.num_stations = named.stations;
  o.seed = named.seed;
  o.rotation_sigma_deg = named.rotation_sigma_deg;
  o.translation_sigma = named.translation_sigma;
  std::string error;
  if (!o.IsValid(&error)) return fail(error);
  return out;
}

bool IsCellSimulation(const NamedSimulationOptions& named) {
  return named.cameras > 0 || named.targets > 0;
}

StatusOr<CellOptions> ToCellOptions(const NamedSimulationOptions& named) {
  auto fail = [](const std::string& message) {
    return Check::Fail(Status::kInvalidOptions, message);
  };
  const std::optional<CellSetup> setup = StringToCellSetup(named.setup);
  if (!setup) return fail("unknown setup '" + named.setup + "' (known: eye-to-hand, eye-in-hand)");
  const std::optional<NoiseDistribution> distribution = StringToNoiseDistribution(named.distribution);
  if (!distribution) {
    return fail("unknown noise distribution '" + named.distribution + "' (known: uniform, gaussian)");
  }
  if (named.noise_case < 1 || named.noise_case > 4) {
    return fail("the noise case must be 1 (none), 2 (on A), 3 (on B) or 4 (on A and B)");
  }
  if (named.cameras < 0 || named.targets < 0) return fail("cameras and targets must be >= 0");
  constexpr double kMetresPerMm = 1e-3;
  CellOptions o;
  o.num_cameras = std::max(1, named.cameras);
  o.num_targets = std::max(1, named.targets);
  o.setup = *setup;
  o.num_stations = named.stations;
  o.seed = named.seed;
  o.distribution = *distribution;
  const NoiseLevel level{named.rotation_sigma_deg * kRadPerDeg, named.translation_sigma * kMetresPerMm};
  const NoiseCase noise_case = static_cast<NoiseCase>(named.noise_case);
  o.noise.A = noise_case == NoiseCase::kOnA || noise_case == NoiseCase::kOnBoth ? level : NoiseLevel{};
  o.noise.B = noise_case == NoiseCase::kOnB || noise_case == NoiseCase::kOnBoth ? level : NoiseLevel{};
  o.pair_fraction = named.pair_fraction;
  o.visibility = named.visibility;
  o.weak_pair_fraction = named.weak_pairs;
  o.weak_station_fraction = named.weak_stations;
  o.weak_spread_deg = named.weak_spread_deg;
  o.camera_noise_ratio = named.camera_noise_ratio;
  o.nonrigid = NoiseLevel{named.nonrigid_deg * kRadPerDeg, named.nonrigid_translation * kMetresPerMm};
  std::string error;
  if (!o.IsValid(&error)) return fail(error);
  return o;
}

}  // namespace axzb
