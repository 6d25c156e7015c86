// Station sets that look like the field's data rather than the paper's
// simulation, shared by the tests and benchmarks that hold the solvers to
// real conditions: metres or millimetres, a few degrees of rotation spread,
// noise on the robot side (B), repeated orientations, pure translations,
// rotations about parallel axes.
//
// Stations: the flange orientation of station i is R0 Exp(w_i) with R0 a
// random base orientation and w_i uniform in the ball of radius
// rotation_spread_deg (a hand-collected set: the robot points the tool at
// the target and tilts it a little); its position is uniform in a cube of
// side `workspace` centred at `workspace_center`. Then, in order:
//  - repeated orientations: the first round(repeated_fraction * n) stations
//    take, in turn, the orientations of `repeated_orientations` of the
//    others (the robot only translated between them);
//  - kParallelAxes: every w_i about one random axis (a single joint turning);
//  - kPureTranslation: every station at R0.
// X and Z: random rotations, translations of norms x_translation and
// z_translation in random directions (or as given). A_i = Z B_i X^-1, then
// Gaussian noise on A and on B per `noise` (problem.h perturbation); the
// problem carries that noise model unless `attach_noise_model` is false.
// Deterministic in `seed`.
#ifndef AXZB_SIMULATION_FIELD_H_
#define AXZB_SIMULATION_FIELD_H_

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/simulation/simulator.h"

namespace axzb {

enum class FieldMotion { kSpread, kParallelAxes, kPureTranslation };

struct FieldOptions {
  int num_stations = 20;
  FieldMotion motion = FieldMotion::kSpread;
  double rotation_spread_deg = 10.0;
  Eigen::Vector3d workspace_center = Eigen::Vector3d(0.6, 0.0, 0.5);
  double workspace = 0.6;  // side of the cube of flange positions
  double repeated_fraction = 0.0;
  int repeated_orientations = 1;
  // Magnitudes of the unknowns' translations, or the unknowns themselves.
  double x_translation = 0.1;
  double z_translation = 2.0;
  std::optional<Rigid3> X, Z;
  NoiseModel noise{{0.0, 0.0}, {1.0 * 0.017453292519943295, 0.01}};  // 1 deg, 10 mm on B
  bool attach_noise_model = true;
  uint64_t seed = 1;

  bool IsValid(std::string* error) const;
};

// Requires options.IsValid(); aborts otherwise (a programmer error).
Simulation SimulateField(const FieldOptions& options);

}  // namespace axzb

#endif  // AXZB_SIMULATION_FIELD_H_
