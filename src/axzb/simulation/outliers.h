// Gross outliers for the robust path (calibration/robust.h): one definition
// shared by the tests, the benchmarks, `axzb simulate --outliers` and
// axzb.simulate(outliers=...).
#ifndef AXZB_SIMULATION_OUTLIERS_H_
#define AXZB_SIMULATION_OUTLIERS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "axzb/core/problem.h"
#include "axzb/core/status.h"
#include "axzb/simulation/simulator.h"

namespace axzb {

// A fraction of the pairs, chosen by a seeded shuffle, each gets on A or on B
// (even odds) a rotation error (a random axis, an angle uniform in
// [min, max]_rotation_deg), a translation error (a random direction, a
// length uniform in [min, max]_translation, the data's unit), or both (one
// chance in three each), applied in the noise model's convention:
// (R Exp(w), t + v). The defaults are far outside any noise: a wrong
// detection, a pose recorded at another station.
struct OutlierOptions {
  double fraction = 0.2;  // of the pairs, rounded to the nearest count
  double min_rotation_deg = 10.0;
  double max_rotation_deg = 180.0;
  double min_translation = 50.0;
  double max_translation = 500.0;
  uint64_t seed = 1;

  // fraction in [0, 1], ranges ordered and non-negative, angles at most 180.
  bool IsValid(std::string* error) const;
};

struct ContaminatedProblem {
  Problem problem;
  std::vector<bool> is_outlier;  // per pair, input order
};

// A copy of `problem` with outliers per `options`, which must be IsValid
// (aborts otherwise: a programmer error).
ContaminatedProblem AddGrossOutliers(const Problem& problem, const OutlierOptions& options);

// The paper's simulation (Simulate) with a fraction of its pairs replaced by
// gross outliers (AddGrossOutliers; none when the fraction is 0, and then
// is_outlier is empty). kInvalidOptions with the options' message when
// either is not IsValid.
struct SimulationWithOutliers {
  Simulation simulation;         // simulation.problem holds the outliers
  std::vector<bool> is_outlier;  // per pair, input order; empty without outliers
};
StatusOr<SimulationWithOutliers> SimulateWithOutliers(const SimulationOptions& options,
                                                      const OutlierOptions& outliers);

}  // namespace axzb

#endif  // AXZB_SIMULATION_OUTLIERS_H_
