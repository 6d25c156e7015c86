// Property tests of the promise that a result with an ok status is right:
// on station sets like the field's (simulation/field.h: repeated
// orientations, a few degrees of spread, noise on the robot side, metres),
// Calibrate either fails with an error or returns X and Z within 5 standard
// deviations (its own uncertainty) of the truth; plain and robust alike.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "axzb/calibration/calibrate.h"
#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/model/metrics.h"
#include "axzb/simulation/field.h"
#include "axzb/simulation/outliers.h"
#include "axzb/solvers/ml.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::FullSize;
using testing::Problems;
using testing::TranslationError;

// The largest error of the 12 parameters in units of their standard
// deviations (the result's uncertainty); infinity without one.
double WorstSigmas(const CalibrationResult& r, const Simulation& sim) {
  if (!r.uncertainty) return INFINITY;
  const Eigen::Matrix<double, 12, 1> e = ErrorVector(r.X, r.Z, sim.X_true, sim.Z_true);
  double worst = 0.0;
  for (int k = 0; k < 12; ++k) {
    worst = std::max(worst, std::abs(e(k)) / std::sqrt(r.uncertainty->covariance(k, k)));
  }
  return worst;
}

// A half of the stations: every repeated one (the first `repeated`) and
// others drawn at random to make `size`.
Problem Half(const Problem& full, int repeated, int size, Rng& rng) {
  Problem half;
  half.noise = full.noise;
  std::vector<int> others;
  for (int i = repeated; i < static_cast<int>(full.pairs.size()); ++i) others.push_back(i);
  for (int i = 0; i < repeated; ++i) half.pairs.push_back(full.pairs[i]);
  while (static_cast<int>(half.pairs.size()) < size && !others.empty()) {
    const size_t k = std::min(others.size() - 1, static_cast<size_t>(rng.Uniform() * others.size()));
    half.pairs.push_back(full.pairs[others[k]]);
    others.erase(others.begin() + static_cast<long>(k));
  }
  return half;
}

struct Tally {
  int ok = 0, failed = 0;
};

void Judge(const Problem& p, const Simulation& sim, bool robust, const std::string& what, Tally* tally) {
  CalibrateOptions o;
  o.robust = robust;
  const CalibrationReport r = Calibrate(p, o);
  if (!r.result.ok()) {
    ++tally->failed;
    EXPECT_FALSE(r.result.message.empty()) << what;
    EXPECT_EQ(r.result.message.find('\n'), std::string::npos) << what << ": " << r.result.message;
    return;
  }
  ++tally->ok;
  EXPECT_LE(WorstSigmas(r.result, sim), 5.0)
      << what << (robust ? " robust" : " plain") << "; sigmas "
      << r.result.uncertainty->covariance.diagonal().cwiseSqrt().transpose() << "; errors "
      << ErrorVector(r.result.X, r.result.Z, sim.X_true, sim.Z_true).transpose();
}

// Halves of hand-collected sets where 6 of 19 stations share one flange
// orientation (the robot only translated between them), as the image-level
// failure of the field was built.
TEST(Trust, HalvesWithRepeatedOrientationsAreRightOrAnError) {
  Tally tally;
  const int sets = Problems(8, 2);
  for (uint64_t seed = 1; seed <= static_cast<uint64_t>(sets); ++seed) {
    FieldOptions f;
    // Half the sets also turn about parallel axes only (one joint): X and
    // Z are then not determined, whatever the residual says.
    if (seed % 2 == 0) f.motion = FieldMotion::kParallelAxes;
    f.num_stations = 19;
    f.repeated_fraction = 6.0 / 19.0;
    f.repeated_orientations = 1;
    f.rotation_spread_deg = 15.0;
    f.noise = NoiseModel{{0.05 * kRadPerDeg, 0.0005}, {0.05 * kRadPerDeg, 0.0005}};
    f.seed = seed;
    const Simulation sim = SimulateField(f);
    Rng rng(seed);
    for (int half = 0; half < 3; ++half) {
      const Problem p = Half(sim.problem, 6, 10, rng);
      const std::string what = "seed " + std::to_string(seed) + " half " + std::to_string(half);
      Judge(p, sim, false, what, &tally);
      Judge(p, sim, true, what, &tally);
    }
  }
  // The property is not met by failing: the sets of general motion succeed.
  EXPECT_GE(tally.ok, FullSize() ? 8 : 1) << tally.ok << " ok, " << tally.failed << " failed";
}

// The field's families: few degrees of spread, parallel axes, noise on B
// only, metres; with and without a noise model, with a gross outlier for
// the robust path.
TEST(Trust, FieldFamiliesAreRightOrAnError) {
  Tally tally;
  int family = 0;
  for (FieldMotion motion : {FieldMotion::kSpread, FieldMotion::kParallelAxes}) {
    for (double spread : {3.0, 20.0}) {
      for (bool with_model : {true, false}) {
        for (uint64_t seed = 1; seed <= static_cast<uint64_t>(Problems(3, 1)); ++seed) {
          FieldOptions f;
          f.num_stations = 15;
          f.motion = motion;
          f.rotation_spread_deg = spread;
          f.noise = NoiseModel{{0.0, 0.0}, {0.1 * kRadPerDeg, 0.001}};
          f.attach_noise_model = with_model;
          f.seed = 100 * static_cast<uint64_t>(++family) + seed;
          const Simulation sim = SimulateField(f);
          const std::string what = "family " + std::to_string(family) + " seed " + std::to_string(seed);
          Judge(sim.problem, sim, false, what, &tally);
          OutlierOptions o;
          o.fraction = 0.1;
          o.min_translation = 0.05;  // metres
          o.max_translation = 0.5;
          o.seed = seed;
          Judge(AddGrossOutliers(sim.problem, o).problem, sim, true, what + " outlier", &tally);
        }
      }
    }
  }
  EXPECT_GE(tally.ok, tally.failed) << tally.ok << " ok, " << tally.failed << " failed";
}

// A noise model three times too small: the robust path scales its
// threshold to the residuals of the consensus and keeps the clean stations
// that the plain fit explains, while a gross outlier is still left out.
TEST(Trust, RobustKeepsWhatThePlainFitExplains) {
  FieldOptions f;
  f.num_stations = 20;
  f.rotation_spread_deg = 30.0;
  f.noise = NoiseModel{{0.0, 0.0}, {0.3 * kRadPerDeg, 0.003}};
  f.seed = 7;
  const Simulation sim = SimulateField(f);
  Problem optimistic = sim.problem;
  optimistic.noise = NoiseModel{{0.0, 0.0}, {0.1 * kRadPerDeg, 0.001}};
  CalibrateOptions o;
  o.robust = true;
  const CalibrationReport clean = Calibrate(optimistic, o);
  ASSERT_TRUE(clean.result.ok()) << clean.result.message;
  EXPECT_GE(clean.result.robust->inliers, 19);
  EXPECT_GT(clean.result.robust->scale, 3.0);
  OutlierOptions outliers;
  outliers.fraction = 0.1;
  outliers.min_translation = 0.05;  // metres
  outliers.max_translation = 0.5;
  outliers.seed = 2;
  const ContaminatedProblem c = AddGrossOutliers(optimistic, outliers);
  const CalibrationReport dirty = Calibrate(c.problem, o);
  ASSERT_TRUE(dirty.result.ok()) << dirty.result.message;
  for (size_t i = 0; i < c.is_outlier.size(); ++i) {
    if (c.is_outlier[i]) EXPECT_FALSE((*dirty.result.inliers)[i]) << "pairs[" << i << "]";
  }
  EXPECT_GE(dirty.result.robust->inliers, 17);
}

// Families like a real pose set (metres, noise on B, 2-10 deg of rotation
// spread, 8-250 stations): ml ends at the lowest cost a multi-start local
// search finds (12 random starts and the truth, 6 at n = 250; to 1e-6
// relative), its uncertainty is consistent
// (NEES per parameter in 0.8-1.25 over the trials), and no method returns
// an ok result 10x beyond the best method's error without a warning.
TEST(Trust, MlOnFieldFamiliesIsAtItsMinimumAndConsistent) {
  double nees = 0.0;
  int trials = 0, undetermined = 0;
  // Fewer and smaller sets where they cost more: 18 of 8 stations, 9 of 30,
  // one of 250 (in the sanitizer build 6 of 8 and 3 of 30).
  for (int n : {8, 30, 250}) {
    for (double spread : {2.0, 5.0, 10.0}) {
      if (n == 250 && spread != 5.0) continue;
      const int sets = n == 8 ? Problems(6, 2) : n == 30 ? Problems(3, 1) : Problems(1, 0);
      for (uint64_t seed = 1; seed <= static_cast<uint64_t>(sets); ++seed) {
        FieldOptions f;
        f.num_stations = n;
        f.rotation_spread_deg = spread;
        f.workspace = 1.0;
        f.noise = NoiseModel{{0.0, 0.0}, {0.05 * kRadPerDeg, 0.0005}};
        f.seed = 1000 * static_cast<uint64_t>(n) + 10 * static_cast<uint64_t>(spread) + seed;
        const Simulation sim = SimulateField(f);
        const std::string what = "n " + std::to_string(n) + " spread " + std::to_string(spread) +
                                 " seed " + std::to_string(seed);
        const CalibrationReport ml = Calibrate(sim.problem);
        if (!ml.result.ok()) {
          ++undetermined;
          EXPECT_EQ(ml.result.status, Status::kDegenerate) << what << ": " << ml.result.message;
          continue;
        }
        // Dense multi-start: the local refinement from rotations spread over
        // SO(3) (and the truth), translations at the origin.
        const Solution<MlSummary> at = SolveMl(sim.problem);
        ASSERT_TRUE(at.ok()) << what << ": " << at.message;
        Rng rng(seed);
        double lowest = at.summary.final_cost;
        std::vector<Rigid3> starts_X = {sim.X_true}, starts_Z = {sim.Z_true};
        for (int k = 0; k < (n == 250 ? 6 : 12); ++k) {
          starts_X.emplace_back(ExpSO3(Eigen::Vector3d(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(-3, 3))),
                                Eigen::Vector3d::Zero());
          starts_Z.emplace_back(ExpSO3(Eigen::Vector3d(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(-3, 3))),
                                Eigen::Vector3d::Zero());
        }
        for (size_t k = 0; k < starts_X.size(); ++k) {
          const Solution<MlSummary> local = RefineMl(sim.problem, starts_X[k], starts_Z[k]);
          if (local.ok()) lowest = std::min(lowest, local.summary.final_cost);
        }
        EXPECT_LE(at.summary.final_cost, lowest + 1e-6 * std::max(1.0, std::abs(lowest))) << what;
        const Eigen::Matrix<double, 12, 1> e = ErrorVector(ml.result.X, ml.result.Z, sim.X_true, sim.Z_true);
        ASSERT_TRUE(ml.result.uncertainty.has_value()) << what;
        nees += e.dot(ml.result.uncertainty->covariance.ldlt().solve(e)) / 12.0;
        ++trials;
        // No silent 10x: every method's ok result within 10x of the best
        // error, or warned.
        double best = TranslationError(ml.result.X, sim.X_true) + 1e-12;
        std::vector<std::pair<Method, CalibrationReport>> others;
        for (Method m : {Method::kKronecker, Method::kShah, Method::kDornaikaLm, Method::kLi}) {
          CalibrateOptions o;
          o.method = m;
          others.emplace_back(m, Calibrate(sim.problem, o));
          if (others.back().second.result.ok()) {
            best = std::min(best, TranslationError(others.back().second.result.X, sim.X_true) + 1e-12);
          }
        }
        for (const auto& [m, r] : others) {
          if (!r.result.ok()) continue;
          if (TranslationError(r.result.X, sim.X_true) > 10.0 * best + 1e-9) {
            EXPECT_FALSE(r.result.warnings.empty()) << what << " " << MethodToString(m) << " silent";
          }
        }
      }
    }
  }
  ASSERT_GE(trials, FullSize() ? 20 : 5);
  if (!FullSize()) return;  // a NEES over a few sets says little
  EXPECT_GT(nees / trials, 0.8) << trials << " trials, " << undetermined << " undetermined";
  EXPECT_LT(nees / trials, 1.25) << trials << " trials, " << undetermined << " undetermined";
}

}  // namespace
}  // namespace axzb
