#include "axzb/simulation/named_options.h"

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

}  // namespace axzb
