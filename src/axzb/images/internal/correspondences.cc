#include "axzb/images/internal/correspondences.h"

#include <cmath>

namespace axzb::internal {

Check CheckObservation(const Target& target, const TargetObservation& observation,
                       int min_points, const std::string& where) {
  const auto fail = [&where](const std::string& m) {
    return Check::Fail(Status::kInvalidInput, where + ": " + m);
  };
  if (observation.ids.size() != observation.pixels.size()) {
    return fail(std::to_string(observation.ids.size()) + " ids but " +
                std::to_string(observation.pixels.size()) + " pixels");
  }
  const int n = target.NumPoints();
  for (size_t k = 0; k < observation.ids.size(); ++k) {
    const int id = observation.ids[k];
    if (id < 0 || id >= n) {
      return fail("ids[" + std::to_string(k) + "] = " + std::to_string(id) +
                  " is not a point of the target (0 to " + std::to_string(n - 1) + ")");
    }
    if (k > 0 && id <= observation.ids[k - 1]) {
      return fail("ids must be strictly ascending (ids[" + std::to_string(k) + "] = " +
                  std::to_string(id) + ")");
    }
    if (!observation.pixels[k].allFinite()) {
      return fail("pixels[" + std::to_string(k) + "] is not finite");
    }
  }
  if (static_cast<int>(observation.size()) < min_points) {
    return Check::Fail(Status::kTooFewPairs,
                       where + ": " + std::to_string(observation.size()) +
                           " points, need at least " + std::to_string(min_points));
  }
  return Check::Ok();
}

Correspondences MakeCorrespondences(const std::vector<Eigen::Vector3d>& points,
                                    const TargetObservation& observation) {
  Correspondences c;
  c.object.reserve(observation.size());
  c.image.reserve(observation.size());
  for (size_t k = 0; k < observation.size(); ++k) {
    const Eigen::Vector3d& p = points[observation.ids[k]];
    c.object.emplace_back(p.x(), p.y(), p.z());
    c.image.emplace_back(observation.pixels[k].x(), observation.pixels[k].y());
  }
  return c;
}

}  // namespace axzb::internal
