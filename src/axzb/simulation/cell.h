// A simulated cell of several cameras and several targets
// (core/labelled_problem.h), shared by the tests, the benchmarks, the CLI
// (`axzb simulate --cameras K --targets T`) and the bindings. Lengths in
// metres.
//
// Setups, on A_m X_{x(m)} = Z_{z(m)} B_m with B_m = base_from_flange:
//  - kEyeToHand: fixed cameras watch targets carried on the flange. One
//    X = target_from_flange per target (labels "tag_0", "tag_1", ...), one
//    Z = camera_from_base per camera ("cam_0", ...), A_m = camera_from_target.
//  - kEyeInHand: a rig of cameras on the flange watches targets fixed in the
//    cell. One X = camera_from_flange per camera ("cam_c"), one
//    Z = target_from_base per target ("tag_t"), A_m = target_from_camera.
// The unknowns: rotations uniform on SO(3); the flange-side ones (X)
// translated by `x_translation` in a random direction, the cell-side ones
// (Z) by `z_translation`.
//
// Stations: flange orientation R0 Exp(w_i) (R0 random, w_i uniform in the
// ball of radius rotation_spread_deg), position uniform in the cube of side
// `workspace` about `workspace_center`. A random round(weak_station_fraction
// * num_stations) of them are narrow: w_i within weak_spread_deg instead.
//
// Visibility (which camera sees which target at which station): a backbone
// of camera-target pairs that connects every unknown (camera c with target
// c mod T, target t >= K with camera t mod K, camera c with target c + 1 for
// c + 1 < min(K, T)); every other pair is linked with probability
// `pair_fraction`, and a linked pair off the backbone is weak with
// probability `weak_pair_fraction` (when 3 stations or more are narrow). A strong pair is seen at each station
// with probability `visibility`, a weak one at each narrow station with that
// probability (so its own measurements span only a few degrees of rotation:
// weak alone); each linked pair is seen at 3 stations or more (its first
// candidates are added when the draw gives fewer).
//
// Each visible (camera, target, station) is one measurement, in station
// order, then camera, then target. A^_m = Z_p B^_m X_p^-1 with the pair's
// own X_p = X (+) dX_p and Z_p = Z (+) dZ_p: dX_p, dZ_p Gaussian with the
// per-axis deviations of `nonrigid` (zero: a rigid cell), one draw per
// camera-target pair, for the partial-pooling model (calibration/labelled.h).
// Then noise (problem.h perturbation, `distribution`): on A_m with noise.A,
// camera c's level scaled by camera_noise_ratio^(c / (K - 1)) (a geometric
// ramp from 1 to the ratio: sensors of different quality); on B_m with
// noise.B, drawn per measurement (the model of `ml`: each measurement's
// flange pose carries its own error). The problem carries that noise model
// (the default, and per camera label when the ratio is not 1) unless
// `attach_noise_model` is false. Deterministic in `seed`.
#ifndef AXZB_SIMULATION_CELL_H_
#define AXZB_SIMULATION_CELL_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/labelled_problem.h"
#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/simulation/simulator.h"

namespace axzb {

enum class CellSetup { kEyeToHand, kEyeInHand };

const char* CellSetupToString(CellSetup setup);  // "eye-to-hand", "eye-in-hand"
std::optional<CellSetup> StringToCellSetup(const std::string& s);

struct CellOptions {
  int num_cameras = 3;
  int num_targets = 4;
  CellSetup setup = CellSetup::kEyeToHand;
  int num_stations = 40;
  double rotation_spread_deg = 30.0;
  Eigen::Vector3d workspace_center = Eigen::Vector3d(0.5, 0.0, 0.6);
  double workspace = 0.4;
  double x_translation = 0.1;
  double z_translation = 1.5;
  double pair_fraction = 0.5;
  double visibility = 0.7;
  double weak_pair_fraction = 0.3;
  double weak_station_fraction = 0.25;
  double weak_spread_deg = 3.0;
  // Standard deviations per axis: 0.1 deg and 1 mm on A, 0.02 deg and
  // 0.2 mm on B.
  NoiseModel noise{{0.1 * 0.017453292519943295, 0.001}, {0.02 * 0.017453292519943295, 0.0002}};
  double camera_noise_ratio = 1.0;
  NoiseDistribution distribution = NoiseDistribution::kGaussian;
  bool attach_noise_model = true;
  NoiseLevel nonrigid{0.0, 0.0};
  uint64_t seed = 1;

  bool IsValid(std::string* error) const;
};

struct CellSimulation {
  LabelledProblem problem;
  // The truth, by label index of problem.x_labels and problem.z_labels.
  std::vector<Rigid3> X_true, Z_true;
  // Per measurement, in problem.pairs order: the measurement before noise
  // (A^_m, B^_m: what the Cramer-Rao bound is evaluated on), its station,
  // and whether it belongs to a weak pair.
  std::vector<LabelledPair> noise_free;
  std::vector<int> station;
  std::vector<bool> weak;
  // Per camera-target pair (x, z) that was linked: weak or not.
  struct Link {
    int x = 0;
    int z = 0;
    bool weak = false;
  };
  std::vector<Link> links;
};

// Requires options.IsValid(); aborts otherwise (a programmer error).
CellSimulation SimulateCell(const CellOptions& options);

// The same simulation in another length unit: every translation (the
// measurements, the truth, the noise model's levels) times `scale` (1000:
// metres to millimetres).
CellSimulation ScaleLengths(CellSimulation simulation, double scale);

}  // namespace axzb

#endif  // AXZB_SIMULATION_CELL_H_
