// The simulator's options as a user names them (the CLI's flags, the
// Python keywords): the robot and the noise distribution by name, the noise
// case by number. One mapping onto SimulationOptions, for both; with
// cameras or targets, one onto CellOptions (cell.h): a cell of several
// cameras and targets instead of the paper's experiment.
#ifndef AXZB_SIMULATION_NAMED_OPTIONS_H_
#define AXZB_SIMULATION_NAMED_OPTIONS_H_

#include <cstdint>
#include <string>

#include "axzb/core/status.h"
#include "axzb/simulation/cell.h"
#include "axzb/simulation/simulator.h"

namespace axzb {

struct NamedSimulationOptions {
  int noise_case = 4;  // 1 none, 2 on A, 3 on B, 4 on A and B
  int stations = 10;
  uint64_t seed = 1;
  std::string distribution = "uniform";  // or "gaussian"
  double rotation_sigma_deg = SimulationOptions().rotation_sigma_deg;
  double translation_sigma = SimulationOptions().translation_sigma;
  std::string robot = "puma560";         // StringToRobot (kinematics.h)

  // A cell (cell.h) when cameras or targets is > 0 (the other then counts
  // 1 when left at 0). The stations, seed, distribution and the noise case
  // and levels above apply to it too: the case says which of A and B are
  // noisy, rotation_sigma_deg and translation_sigma (mm, as for the paper)
  // are their levels. `robot` is not used.
  int cameras = 0;
  int targets = 0;
  std::string setup = "eye-to-hand";  // or "eye-in-hand"
  double pair_fraction = CellOptions().pair_fraction;
  double visibility = CellOptions().visibility;
  double weak_pairs = CellOptions().weak_pair_fraction;
  double weak_stations = CellOptions().weak_station_fraction;
  double weak_spread_deg = CellOptions().weak_spread_deg;
  double camera_noise_ratio = CellOptions().camera_noise_ratio;
  double nonrigid_deg = 0.0;          // per-axis deviation of each pair's own X, Z
  double nonrigid_translation = 0.0;  // mm
};

// The SimulationOptions they name; kInvalidOptions with a one-line message
// for an unknown robot or distribution, or options that are not IsValid.
StatusOr<SimulationOptions> ToSimulationOptions(const NamedSimulationOptions& named);

// Whether the options name a cell (cameras or targets given).
bool IsCellSimulation(const NamedSimulationOptions& named);

// The CellOptions they name, in metres; kInvalidOptions with a one-line
// message for an unknown setup or distribution, a bad noise case, or options
// that are not IsValid.
StatusOr<CellOptions> ToCellOptions(const NamedSimulationOptions& named);

}  // namespace axzb

#endif  // AXZB_SIMULATION_NAMED_OPTIONS_H_
