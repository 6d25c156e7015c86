#include "axzb/simulation/outliers.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"

namespace axzb {

ContaminatedProblem AddGrossOutliers(const Problem& problem, const OutlierOptions& options) {
  if (!(options.fraction >= 0.0 && options.fraction <= 1.0 && options.min_rotation_deg >= 0.0 &&
        options.min_rotation_deg <= options.max_rotation_deg && options.max_rotation_deg <= 180.0 &&
        options.min_translation >= 0.0 && options.min_translation <= options.max_translation &&
        std::isfinite(options.max_translation))) {
    std::abort();
  }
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

}  // namespace axzb
