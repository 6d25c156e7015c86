#include "axzb/simulation/outliers.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"

namespace axzb {

bool OutlierOptions::IsValid(std::string* error) const {
  if (!(fraction >= 0.0 && fraction <= 1.0)) {
    *error = "outliers: the fraction must be in [0, 1]";
    return false;
  }
  if (!(min_rotation_deg >= 0.0 && min_rotation_deg <= max_rotation_deg && max_rotation_deg <= 180.0 &&
        min_translation >= 0.0 && min_translation <= max_translation && std::isfinite(max_translation))) {
    *error = "outliers: the ranges must be ordered, non-negative and finite, angles at most 180 degrees";
    return false;
  }
  return true;
}

ContaminatedProblem AddGrossOutliers(const Problem& problem, const OutlierOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) std::abort();
  ContaminatedProblem out;
  out.problem = problem;
  const int n = static_cast<int>(problem.pairs.size());
  out.is_outlier.assign(n, false);
  Rng rng(options.seed);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int i = n - 1; i > 0; --i) {
    std::swap(order[i], order[std::min(i, static_cast<int>(rng.Uniform() * (i + 1)))]);
  }
  const auto random_direction = [&rng] {
    Eigen::Vector3d v;
    do {
      v = Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    } while (v.norm() < 1e-6);
    return Eigen::Vector3d(v.normalized());
  };
  const int count = static_cast<int>(std::lround(options.fraction * n));
  for (int k = 0; k < count; ++k) {
    const int i = order[k];
    out.is_outlier[i] = true;
    Rigid3& pose = rng.Uniform() < 0.5 ? out.problem.pairs[i].A : out.problem.pairs[i].B;
    const double kind = rng.Uniform();
    const Eigen::Vector3d axis = random_direction(), direction = random_direction();
    const double angle = kRadPerDeg * rng.Uniform(options.min_rotation_deg, options.max_rotation_deg);
    const double length = rng.Uniform(options.min_translation, options.max_translation);
    if (kind < 2.0 / 3.0) pose.rotation = pose.rotation * ExpSO3(angle * axis);
    if (kind >= 1.0 / 3.0) pose.translation += length * direction;
  }
  return out;
}

StatusOr<SimulationWithOutliers> SimulateWithOutliers(const SimulationOptions& options,
                                                      const OutlierOptions& outliers) {
  std::string error;
  if (!options.IsValid(&error) || !outliers.IsValid(&error)) {
    return Failure(Status::kInvalidOptions, error);
  }
  SimulationWithOutliers out;
  out.simulation = Simulate(options);
  if (outliers.fraction > 0.0) {
    ContaminatedProblem contaminated = AddGrossOutliers(out.simulation.problem, outliers);
    out.simulation.problem = std::move(contaminated.problem);
    out.is_outlier = std::move(contaminated.is_outlier);
  }
  return out;
}

}  // namespace axzb
