#include "axzb/planning/incremental.h"

#include <cmath>

#include <gtest/gtest.h>

#include "axzb/core/so3.h"
#include "axzb/simulation/simulator.h"
#include "axzb/solvers/ml.h"

namespace axzb {
namespace {

using Vector12d = Eigen::Matrix<double, 12, 1>;

Vector12d Difference(const Rigid3& X, const Rigid3& Z, const Rigid3& X0, const Rigid3& Z0) {
  Vector12d d;
  d << LogSO3(X0.rotation.transpose() * X.rotation), X.translation - X0.translation,
      LogSO3(Z0.rotation.transpose() * Z.rotation), Z.translation - Z0.translation;
  return d;
}

Simulation Data(int n, uint64_t seed) {
  SimulationOptions o;
  o.num_stations = n;
  o.seed = seed;
  return Simulate(o);
}

TEST(Incremental, AddingStationsOneByOneMatchesTheBatchMlSolve) {
  const Simulation sim = Data(24, 5);
  Problem first;
  first.noise = sim.problem.noise;
  first.pairs.assign(sim.problem.pairs.begin(), sim.problem.pairs.begin() + 8);
  StatusOr<IncrementalCalibration> state = IncrementalCalibration::Start(first);
  ASSERT_TRUE(state.ok()) << state.check.message;
  for (size_t i = 8; i < sim.problem.pairs.size(); ++i) {
    const Check added = state.value.Add({sim.problem.pairs[i]});
    ASSERT_TRUE(added.ok()) << added.message;
    EXPECT_LE(state.value.gauss_newton_steps(), 10);
  }
  const Solution<MlSummary> batch = SolveMl(sim.problem);
  ASSERT_TRUE(batch.ok());
  const Eigen::Matrix<double, 12, 12> F = state.value.information();
  const Vector12d d = Difference(state.value.X(), state.value.Z(), batch.X, batch.Z);
  // Within a small fraction of the estimate's standard deviation.
  EXPECT_LT(std::sqrt(d.dot(F * d)), 0.1);
  const Eigen::Matrix<double, 12, 12> F_batch =
      InformationMatrix(sim.problem.pairs, batch.X, batch.Z, *sim.problem.noise);
  EXPECT_LT((F - F_batch).norm() / F_batch.norm(), 0.02);
  // The polish reaches the batch estimate itself.
  ASSERT_TRUE(state.value.Polish().ok());
  const Vector12d p = Difference(state.value.X(), state.value.Z(), batch.X, batch.Z);
  EXPECT_LT(std::sqrt(p.dot(F * p)), 1e-5);
  EXPECT_LT((state.value.information() - F_batch).norm() / F_batch.norm(), 1e-6);
  EXPECT_EQ(state.value.pairs().size(), sim.problem.pairs.size());
}

TEST(Incremental, FromACalibrationAndSingularInformation) {
  const Simulation sim = Data(6, 2);
  const NoiseModel noise = *sim.problem.noise;
  StatusOr<IncrementalCalibration> empty = IncrementalCalibration::FromCalibration(
      sim.X_true, sim.Z_true, noise, Eigen::Matrix<double, 12, 12>::Zero());
  ASSERT_TRUE(empty.ok()) << empty.check.message;
  EXPECT_EQ(empty.value.Add({sim.problem.pairs[0]}).status, Status::kDegenerate);
  EXPECT_FALSE(empty.value.uncertainty().ok());
  EXPECT_EQ(empty.value.Polish().status, Status::kInvalidInput);
  // From the truth with all six stations at once: a sane estimate.
  ASSERT_TRUE(empty.value.Add(sim.problem.pairs).ok());
  EXPECT_LT(RotationAngle(empty.value.X().rotation, sim.X_true.rotation) * kDegPerRad, 1.0);
  // Bad pairs are named.
  std::vector<PosePair> bad = {sim.problem.pairs[0]};
  bad[0].A.rotation(0, 0) = std::nan("");
  EXPECT_EQ(empty.value.Add(bad).status, Status::kInvalidInput);
  Problem without_noise = sim.problem;
  without_noise.noise.reset();
  EXPECT_EQ(IncrementalCalibration::Start(without_noise).check.status, Status::kInvalidInput);
}


TEST(Incremental, FromCovarianceIsFromCalibrationOnTheInverse) {
  const Simulation sim = Data(12, 9);
  StatusOr<IncrementalCalibration> batch = IncrementalCalibration::Start(sim.problem);
  ASSERT_TRUE(batch.ok()) << batch.check.message;
  const StatusOr<Uncertainty> u = batch.value.uncertainty();
  ASSERT_TRUE(u.ok());
  const StatusOr<IncrementalCalibration> from = IncrementalCalibration::FromCovariance(
      batch.value.X(), batch.value.Z(), batch.value.noise(), u.value.covariance);
  ASSERT_TRUE(from.ok()) << from.check.message;
  EXPECT_LT((from.value.information() - batch.value.information()).norm(),
            1e-6 * batch.value.information().norm());
  const StatusOr<IncrementalCalibration> singular = IncrementalCalibration::FromCovariance(
      batch.value.X(), batch.value.Z(), batch.value.noise(), Eigen::Matrix<double, 12, 12>::Zero());
  EXPECT_FALSE(singular.ok());
  EXPECT_EQ(singular.check.message, "covariance: singular");
}

}  // namespace
}  // namespace axzb
