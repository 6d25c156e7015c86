// Helpers shared by the test suites: data sets built on the library's own
// simulator, and comparisons of transforms.
#ifndef AXZB_TESTS_TEST_UTIL_H_
#define AXZB_TESTS_TEST_UTIL_H_

#include <limits>
#include <string>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "axzb/core/problem.h"
#include "axzb/core/so3.h"
#include "axzb/model/metrics.h"
#include "axzb/model/uncertainty.h"
#include "axzb/simulation/simulator.h"

namespace axzb::testing {

// The paper's setup: PUMA 560, its X and Z, `n` stations.
inline Simulation PaperData(int n, NoiseCase noise_case, uint64_t seed = 7,
                            NoiseDistribution d = NoiseDistribution::kUniform,
                            const Robot& robot = Puma560()) {
  SimulationOptions o;
  o.robot = robot;
  o.num_stations = n;
  o.noise_case = noise_case;
  o.distribution = d;
  o.seed = seed;
  return Simulate(o);
}

// Pairs whose flange rotates about the base z axis only (relative rotations
// all about one axis): X and Z are not determined.
inline std::vector<PosePair> SingleAxisPairs(int n) {
  std::vector<PosePair> pairs;
  const Rigid3 X = PaperX(), Z = PaperZ();
  for (int i = 0; i < n; ++i) {
    const Rigid3 B(ExpSO3(Eigen::Vector3d(0.0, 0.0, 0.3 + 0.4 * i)),
                   Eigen::Vector3d(100.0 + 10 * i, -50.0 * i, 300.0 + 7 * i * i));
    pairs.push_back({Z * B * X.Inverse(), B});
  }
  return pairs;
}

// Pairs with one fixed rotation and different translations.
inline std::vector<PosePair> PureTranslationPairs(int n) {
  std::vector<PosePair> pairs;
  const Rigid3 X = PaperX(), Z = PaperZ();
  const Eigen::Matrix3d R = ExpSO3(Eigen::Vector3d(0.2, -0.4, 0.9));
  for (int i = 0; i < n; ++i) {
    const Rigid3 B(R, Eigen::Vector3d(100.0 + 40 * i, -30.0 * i * i, 500.0 - 20 * i));
    pairs.push_back({Z * B * X.Inverse(), B});
  }
  return pairs;
}

inline double RotationErrorDeg(const Rigid3& a, const Rigid3& b) {
  return kDegPerRad * RotationAngle(a.rotation, b.rotation);
}

inline double TranslationError(const Rigid3& a, const Rigid3& b) {
  return (a.translation - b.translation).norm();
}

inline ::testing::AssertionResult IsProperRotation(const Eigen::Matrix3d& R, double tol = 1e-9) {
  const double orth = OrthonormalityError(R);
  const double det = R.determinant();
  if (orth <= tol && std::abs(det - 1.0) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "||R^T R - I|| = " << orth << ", det = " << det;
}

// The mean paper error of `solve` (Problem -> CalibrationResult) over the
// mean Cramer-Rao bound of the same stations, on the paper's simulation with
// Gaussian noise on A and B (case 4), n stations, seeds 1..trials. Fails the
// calling test (and returns infinity) if a solve or a bound fails.
template <typename Solve>
double MeanPaperErrorOverBound(Solve solve, int n, int trials) {
  double error = 0.0, bound = 0.0;
  for (uint64_t seed = 1; seed <= static_cast<uint64_t>(trials); ++seed) {
    const Simulation sim = PaperData(n, NoiseCase::kOnBoth, seed, NoiseDistribution::kGaussian);
    const Simulation exact = PaperData(n, NoiseCase::kNone, seed);
    const StatusOr<Uncertainty> crb =
        CramerRaoBound(exact.problem.pairs, sim.X_true, sim.Z_true, *sim.problem.noise);
    const auto r = solve(sim.problem);
    EXPECT_TRUE(crb.ok() && r.ok()) << crb.check.message << r.message;
    if (!crb.ok() || !r.ok()) return std::numeric_limits<double>::infinity();
    error += CompareToTruth(r.X, r.Z, sim.X_true, sim.Z_true).paper_error;
    bound += ExpectedPaperError(crb.value);
  }
  return error / bound;
}

// RMS error over RMS Cramer-Rao bound of `solve` (Problem -> a result
// with X, Z) for each block (rotation of X, translation of X, rotation of
// Z, translation of Z), on the paper's simulation with Gaussian noise of
// case `noise_case`, n stations, seeds 1..trials: sqrt(sum |e_b|^2 /
// sum tr C_b). An efficient estimator has ratios 1 within the sampling
// error, about 0.4 / sqrt(trials). Fails the calling test (and returns
// infinities) if a solve or a bound fails.
template <typename Solve>
Eigen::Vector4d RmsErrorOverBound(Solve solve, NoiseCase noise_case, int n, int trials) {
  Eigen::Vector4d err = Eigen::Vector4d::Zero(), bound = Eigen::Vector4d::Zero();
  for (uint64_t seed = 1; seed <= static_cast<uint64_t>(trials); ++seed) {
    const Simulation sim = PaperData(n, noise_case, seed, NoiseDistribution::kGaussian);
    const Simulation exact = PaperData(n, NoiseCase::kNone, seed);
    const StatusOr<Uncertainty> crb =
        CramerRaoBound(exact.problem.pairs, sim.X_true, sim.Z_true, *sim.problem.noise);
    const auto r = solve(sim.problem);
    EXPECT_TRUE(crb.ok() && r.ok()) << crb.check.message << r.message;
    if (!crb.ok() || !r.ok()) return Eigen::Vector4d::Constant(std::numeric_limits<double>::infinity());
    const Eigen::Matrix<double, 12, 1> e = ErrorVector(r.X, r.Z, sim.X_true, sim.Z_true);
    for (int b = 0; b < 4; ++b) {
      err(b) += e.segment<3>(3 * b).squaredNorm();
      bound(b) += crb.value.covariance.block<3, 3>(3 * b, 3 * b).trace();
    }
  }
  return (err.array() / bound.array()).sqrt();
}

#ifndef AXZB_SANITIZED_BUILD
#define AXZB_SANITIZED_BUILD 0
#endif

// The sanitizer build (scripts/build_sanitized.sh, AXZB_SANITIZED_BUILD=1)
// runs the code under test many times slower than the Release build.
inline constexpr bool kSanitizedBuild = AXZB_SANITIZED_BUILD != 0;

// How many random problems a property test draws: `full` in the Release
// suite, `sanitized` (a few) in the sanitizer build. Each problem is
// checked in full either way; a statistic over all problems (a NEES, a
// fraction certified) is asserted under `if (FullSize())`, in the Release
// suite, where it is measured over the full count.
inline int Problems(int full, int sanitized) { return kSanitizedBuild ? sanitized : full; }
inline bool FullSize() { return !kSanitizedBuild; }

}  // namespace axzb::testing

#endif  // AXZB_TESTS_TEST_UTIL_H_
