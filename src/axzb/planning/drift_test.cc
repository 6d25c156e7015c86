#include "axzb/planning/drift.h"

#include <cmath>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "axzb/candidates/candidates.h"
#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/simulation/simulator.h"
#include "axzb/solvers/ml.h"

namespace axzb {
namespace {

// A calibration from 20 PUMA 560 stations with the paper's noise, then 10
// new stations after X and Z changed by (dX, dZ) (the perturbation of docs/formats.md).
DriftReport Trial(uint64_t seed, const Eigen::Matrix<double, 12, 1>& change) {
  SimulationOptions o;
  o.seed = DeriveSeed(seed, 1);
  o.num_stations = 20;
  const Simulation calibration_data = Simulate(o);
  const Solution<MlSummary> ml = SolveMl(calibration_data.problem);
  EXPECT_TRUE(ml.ok()) << ml.message;
  SimulationOptions later = o;
  later.seed = DeriveSeed(seed, 2);
  later.X = Rigid3(o.X.rotation * ExpSO3(change.segment<3>(0)), o.X.translation + change.segment<3>(3));
  later.Z = Rigid3(o.Z.rotation * ExpSO3(change.segment<3>(6)), o.Z.translation + change.segment<3>(9));
  const std::vector<Rigid3> flanges =
      SampleJointSpace(o.robot, 10, DeriveSeed(seed, 3)).base_from_flange;
  const Simulation check_data = SimulateStations(flanges, later);
  CalibrationEstimate estimate;
  estimate.X = ml.X;
  estimate.Z = ml.Z;
  estimate.noise = *calibration_data.problem.noise;
  estimate.covariance = ml.uncertainty->covariance;
  DriftOptions options;
  options.length_unit = "mm";
  const StatusOr<DriftReport> report = CheckDrift(estimate, check_data.problem.pairs, options);
  EXPECT_TRUE(report.ok()) << report.check.message;
  return report.value;
}

Eigen::Matrix<double, 12, 1> Change(int block, const Eigen::Vector3d& v) {
  Eigen::Matrix<double, 12, 1> c = Eigen::Matrix<double, 12, 1>::Zero();
  c.segment<3>(block) = v;
  return c;
}

TEST(Drift, AnUnchangedCalibrationIsRarelyFlagged) {
  int alarms = 0;
  double mean_d2 = 0.0;
  const int trials = 60;
  for (int t = 0; t < trials; ++t) {
    const DriftReport r = Trial(1000 + t, Eigen::Matrix<double, 12, 1>::Zero());
    alarms += r.consistent ? 0 : 1;
    for (const StationDrift& s : r.stations) mean_d2 += s.mahalanobis_squared / (10.0 * trials);
    if (t == 0) {
      EXPECT_TRUE(r.change_estimated);
      EXPECT_EQ(r.verdict.rfind("consistent", 0), 0u) << r.verdict;
    }
  }
  EXPECT_LE(alarms, 3);
  // d_i^2 is chi-square 6 under the model (uniform noise: close to it).
  EXPECT_NEAR(mean_d2, 6.0, 1.0);
}

TEST(Drift, OneDegreeOfXAndTwoMillimetresOfZAreFlagged) {
  int x_flagged = 0, z_flagged = 0;
  const int trials = 20;
  for (int t = 0; t < trials; ++t) {
    Rng rng(77 + t);
    Eigen::Vector3d axis(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    axis.normalize();
    const DriftReport rx = Trial(2000 + t, Change(0, kRadPerDeg * axis));
    const DriftReport rz = Trial(3000 + t, Change(9, 2.0 * axis));
    if (!rx.consistent && rx.X.changed) ++x_flagged;
    if (!rz.consistent && rz.Z.changed) ++z_flagged;
    if (t == 0) {
      EXPECT_NE(rx.verdict.find("X (the hand-eye"), std::string::npos) << rx.verdict;
      EXPECT_NEAR(rx.X.rotation_deg, 1.0, 0.6) << rx.verdict;
      // The estimate's error is consistent with its covariance (chi-square 6,
      // 0.999 quantile 22.5).
      Vector6d error = rx.X.change;
      error.head<3>() -= kRadPerDeg * axis;
      EXPECT_LT(error.dot(rx.X.covariance.inverse() * error), 22.5);
      EXPECT_NE(rz.verdict.find("Z (the robot-world"), std::string::npos) << rz.verdict;
      EXPECT_NEAR(rz.Z.translation, 2.0, 1.0);
      EXPECT_NE(rz.verdict.find("mm"), std::string::npos);
    }
  }
  EXPECT_GE(x_flagged, 18);
  EXPECT_GE(z_flagged, 18);
}

TEST(Drift, PerStationFlagsAndTooFewStations) {
  SimulationOptions o;
  o.num_stations = 12;
  o.seed = 4;
  const Simulation sim = Simulate(o);
  CalibrationEstimate estimate;
  estimate.X = sim.X_true;
  estimate.Z = sim.Z_true;
  estimate.noise = *sim.problem.noise;
  std::vector<PosePair> pairs = sim.problem.pairs;
  pairs[3].A.translation.x() += 50.0;  // one wrong station
  const DriftReport r = CheckDrift(estimate, pairs).value;
  for (size_t i = 0; i < r.stations.size(); ++i) EXPECT_EQ(r.stations[i].consistent, i != 3) << i;
  // Two stations do not determine a change: the joint test decides.
  const DriftReport few = CheckDrift(estimate, {sim.problem.pairs[0]}).value;
  EXPECT_FALSE(few.change_estimated);
  EXPECT_TRUE(few.consistent);
  // Bad input.
  CalibrationEstimate bad = estimate;
  bad.noise = NoiseModel();
  EXPECT_EQ(CheckDrift(bad, pairs).check.status, Status::kInvalidInput);
  bad = estimate;
  bad.covariance = -Eigen::Matrix<double, 12, 12>::Identity();
  EXPECT_EQ(CheckDrift(bad, pairs).check.status, Status::kInvalidInput);
  EXPECT_FALSE(CheckDrift(estimate, {}).ok());
  DriftOptions options;
  options.alpha = 0.0;
  EXPECT_EQ(CheckDrift(estimate, pairs, options).check.status, Status::kInvalidOptions);
}

}  // namespace
}  // namespace axzb
