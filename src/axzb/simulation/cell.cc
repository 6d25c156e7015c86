#include "axzb/simulation/cell.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <set>

#include <Eigen/Geometry>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"

namespace axzb {

namespace {

bool CellNonNegativeFinite(double v) { return std::isfinite(v) && v >= 0.0; }
bool Fraction(double v) { return v >= 0.0 && v <= 1.0; }

}  // namespace

const char* CellSetupToString(CellSetup setup) {
  return setup == CellSetup::kEyeToHand ? "eye-to-hand" : "eye-in-hand";
}

std::optional<CellSetup> StringToCellSetup(const std::string& s) {
  if (s == "eye-to-hand") return CellSetup::kEyeToHand;
  if (s == "eye-in-hand") return CellSetup::kEyeInHand;
  return std::nullopt;
}

bool CellOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& message) {
    *error = "cell simulation: " + message;
    return false;
  };
  if (num_cameras < 1 || num_targets < 1) return fail("at least one camera and one target");
  if (num_cameras > 1000 || num_targets > 1000) return fail("at most 1000 cameras and 1000 targets");
  if (num_stations < 3 || num_stations > 1000000) return fail("the number of stations must be from 3 to 1000000");
  if (!(CellNonNegativeFinite(rotation_spread_deg) && rotation_spread_deg <= 180.0 &&
        CellNonNegativeFinite(weak_spread_deg) && weak_spread_deg <= 180.0)) {
    return fail("rotation spreads must be from 0 to 180 deg");
  }
  if (!(CellNonNegativeFinite(workspace) && workspace_center.allFinite() &&
        CellNonNegativeFinite(x_translation) && CellNonNegativeFinite(z_translation))) {
    return fail("sizes must be finite and >= 0");
  }
  if (!(Fraction(pair_fraction) && Fraction(visibility) && Fraction(weak_pair_fraction) &&
        Fraction(weak_station_fraction))) {
    return fail("pair_fraction, visibility, weak_pair_fraction and weak_station_fraction must be in [0, 1]");
  }
  if (visibility == 0.0) return fail("visibility must be > 0");
  for (const NoiseLevel& l : {noise.A, noise.B, nonrigid}) {
    if (!(CellNonNegativeFinite(l.rotation_rad) && CellNonNegativeFinite(l.translation))) {
      return fail("noise and non-rigidity levels must be finite and >= 0");
    }
  }
  if (!(std::isfinite(camera_noise_ratio) && camera_noise_ratio > 0.0)) {
    return fail("camera_noise_ratio must be finite and > 0");
  }
  return true;
}

CellSimulation SimulateCell(const CellOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) std::abort();
  Rng rng(DeriveSeed(options.seed, 20));
  Rng visibility_rng(DeriveSeed(options.seed, 21));
  Rng nonrigid_rng(DeriveSeed(options.seed, 22));
  Rng noise_a_rng(DeriveSeed(options.seed, 23));
  Rng noise_b_rng(DeriveSeed(options.seed, 24));
  const int K = options.num_cameras, T = options.num_targets, N = options.num_stations;
  const bool to_hand = options.setup == CellSetup::kEyeToHand;

  CellSimulation sim;
  LabelledProblem& problem = sim.problem;
  std::vector<std::string> cameras, targets;
  for (int c = 0; c < K; ++c) cameras.push_back("cam_" + std::to_string(c));
  for (int t = 0; t < T; ++t) targets.push_back("tag_" + std::to_string(t));
  problem.x_labels = to_hand ? targets : cameras;
  problem.z_labels = to_hand ? cameras : targets;
  for (size_t k = 0; k < problem.x_labels.size(); ++k) {
    sim.X_true.emplace_back(UniformRotation(rng), options.x_translation * UniformUnitVector(rng));
  }
  for (size_t k = 0; k < problem.z_labels.size(); ++k) {
    sim.Z_true.emplace_back(UniformRotation(rng), options.z_translation * UniformUnitVector(rng));
  }
  // (x, z) of camera c and target t.
  const auto unknowns = [to_hand](int c, int t) { return to_hand ? std::pair{t, c} : std::pair{c, t}; };

  // Stations, a random subset narrow.
  const Eigen::Matrix3d R0 = UniformRotation(rng);
  std::vector<int> order(N);
  std::iota(order.begin(), order.end(), 0);
  for (int i = N - 1; i > 0; --i) std::swap(order[i], order[static_cast<int>(rng.Uniform() * (i + 1))]);
  const int narrow_count = static_cast<int>(std::lround(options.weak_station_fraction * N));
  std::vector<bool> narrow(N, false);
  for (int k = 0; k < narrow_count; ++k) narrow[order[k]] = true;
  const bool weak_possible = narrow_count >= 3;
  std::vector<Rigid3> flange(N);
  for (int i = 0; i < N; ++i) {
    const double spread = (narrow[i] ? options.weak_spread_deg : options.rotation_spread_deg) * kRadPerDeg;
    Eigen::Vector3d t;
    for (int k = 0; k < 3; ++k) t(k) = options.workspace * rng.Uniform(-0.5, 0.5);
    flange[i] = Rigid3(R0 * ExpSO3(UniformInBall(spread, rng)), options.workspace_center + t);
  }

  // Links: the backbone, then the others at random.
  std::set<std::pair<int, int>> backbone;  // (camera, target)
  for (int c = 0; c < K; ++c) backbone.insert({c, c % T});
  for (int t = K; t < T; ++t) backbone.insert({t % K, t});
  for (int c = 0; c + 1 < std::min(K, T); ++c) backbone.insert({c, c + 1});
  struct CameraTarget {
    int camera, target;
    bool weak;
    std::vector<int> stations;
  };
  std::vector<CameraTarget> links;
  for (int c = 0; c < K; ++c) {
    for (int t = 0; t < T; ++t) {
      const bool spine = backbone.count({c, t}) > 0;
      const bool linked = visibility_rng.Uniform() < options.pair_fraction;
      const bool weak = visibility_rng.Uniform() < options.weak_pair_fraction;
      if (spine || linked) links.push_back({c, t, !spine && weak && weak_possible, {}});
    }
  }
  for (CameraTarget& link : links) {
    std::vector<int> candidates;
    for (int i = 0; i < N; ++i) {
      if (!link.weak || narrow[i]) candidates.push_back(i);
    }
    std::vector<bool> seen(N, false);
    int count = 0;
    for (int i : candidates) {
      if (visibility_rng.Uniform() < options.visibility) {
        seen[i] = true;
        ++count;
      }
    }
    for (int i : candidates) {
      if (count >= 3) break;
      if (!seen[i]) {
        seen[i] = true;
        ++count;
      }
    }
    for (int i = 0; i < N; ++i) {
      if (seen[i]) link.stations.push_back(i);
    }
  }

  // Each pair's own X and Z (the non-rigid cell).
  struct Own {
    Rigid3 X, Z;
  };
  std::vector<Own> own;
  for (const CameraTarget& link : links) {
    const auto [x, z] = unknowns(link.camera, link.target);
    own.push_back({Perturb(sim.X_true[x], options.nonrigid, NoiseDistribution::kGaussian, nonrigid_rng),
                   Perturb(sim.Z_true[z], options.nonrigid, NoiseDistribution::kGaussian, nonrigid_rng)});
    sim.links.push_back({x, z, link.weak});
  }

  std::vector<NoiseLevel> camera_noise(K, options.noise.A);
  for (int c = 0; c < K; ++c) {
    const double scale = K > 1 ? std::pow(options.camera_noise_ratio, static_cast<double>(c) / (K - 1)) : 1.0;
    camera_noise[c].rotation_rad *= scale;
    camera_noise[c].translation *= scale;
  }

  // Measurements in station, camera, target order (links are in camera,
  // target order).
  std::vector<std::vector<size_t>> links_at(N);
  for (size_t l = 0; l < links.size(); ++l) {
    for (int i : links[l].stations) links_at[i].push_back(l);
  }
  for (int i = 0; i < N; ++i) {
    for (size_t l : links_at[i]) {
      const CameraTarget& link = links[l];
      const auto [x, z] = unknowns(link.camera, link.target);
      const Rigid3& B = flange[i];
      const Rigid3 A = own[l].Z * B * own[l].X.Inverse();
      sim.noise_free.push_back({A, B, x, z});
      problem.pairs.push_back({Perturb(A, camera_noise[link.camera], options.distribution, noise_a_rng),
                               Perturb(B, options.noise.B, options.distribution, noise_b_rng), x, z});
      sim.station.push_back(i);
      sim.weak.push_back(link.weak);
    }
  }
  if (options.attach_noise_model) {
    problem.noise = options.noise;
    if (options.camera_noise_ratio != 1.0) {
      for (int c = 0; c < K; ++c) problem.per_label[cameras[c]].A = camera_noise[c];
    }
  }
  return sim;
}

CellSimulation ScaleLengths(CellSimulation simulation, double scale) {
  const auto scale_pose = [scale](Rigid3& t) { t.translation *= scale; };
  const auto scale_level = [scale](NoiseLevel& l) { l.translation *= scale; };
  LabelledProblem& problem = simulation.problem;
  for (std::vector<LabelledPair>* pairs : {&problem.pairs, &simulation.noise_free}) {
    for (LabelledPair& p : *pairs) {
      scale_pose(p.A);
      scale_pose(p.B);
    }
  }
  for (std::vector<Rigid3>* truth : {&simulation.X_true, &simulation.Z_true}) {
    for (Rigid3& t : *truth) scale_pose(t);
  }
  if (problem.noise) {
    scale_level(problem.noise->A);
    scale_level(problem.noise->B);
  }
  for (auto& [label, levels] : problem.per_label) {
    if (levels.A) scale_level(*levels.A);
    if (levels.B) scale_level(*levels.B);
  }
  return simulation;
}

}  // namespace axzb
