#include "axzb/planning/plan.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "axzb/candidates/candidates.h"
#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/model/uncertainty.h"
#include "axzb/simulation/simulator.h"
#include "axzb/solvers/ml.h"

namespace axzb {
namespace {

NoiseModel PaperNoise() {
  const SimulationOptions o;
  NoiseModel n;
  n.A = {o.rotation_sigma_deg * kRadPerDeg, o.translation_sigma};
  n.B = n.A;
  return n;
}

PlanInput PumaInput(int candidates, uint64_t seed) {
  PlanInput input;
  input.X = PaperX();
  input.Z = PaperZ();
  input.noise = PaperNoise();
  input.candidates = SampleJointSpace(Puma560(), candidates, seed).base_from_flange;
  return input;
}

std::vector<PosePair> NoiseFree(const std::vector<Rigid3>& flanges, const Rigid3& X, const Rigid3& Z) {
  std::vector<PosePair> pairs;
  for (const Rigid3& B : flanges) pairs.push_back({Z * B * X.Inverse(), B});
  return pairs;
}

double TraceOf(const std::vector<Rigid3>& flanges, const PlanInput& input) {
  const StatusOr<Uncertainty> u =
      FirstOrderCovariance(NoiseFree(flanges, input.X, input.Z), input.X, input.Z, input.noise);
  if (!u.ok()) return 1e300;
  return NormalizedTrace(u.value.covariance, NoiseScaleOf(input.noise, 1.0));
}

TEST(Plan, IncrementalInformationEqualsTheBatchInformationMatrix) {
  PlanInput input = PumaInput(300, 3);
  input.pairs = NoiseFree(SampleJointSpace(Puma560(), 2, 99).base_from_flange, input.X, input.Z);
  PlanOptions options;
  options.count = 8;
  const StatusOr<Plan> plan = PlanStations(input, options);
  ASSERT_TRUE(plan.ok()) << plan.check.message;
  ASSERT_EQ(plan.value.stations.size(), 8u);
  std::vector<Rigid3> chosen;
  for (const PlannedStation& s : plan.value.stations) chosen.push_back(s.base_from_flange);
  std::vector<PosePair> all = input.pairs;
  for (const PosePair& p : NoiseFree(chosen, input.X, input.Z)) all.push_back(p);
  const Uncertainty batch = FirstOrderCovariance(all, input.X, input.Z, input.noise).value;
  ASSERT_TRUE(plan.value.stations.back().expected.has_value());
  const Uncertainty& last = *plan.value.stations.back().expected;
  EXPECT_NEAR((last.covariance - batch.covariance).norm() / batch.covariance.norm(), 0.0, 1e-9);
  // The Woodbury-updated criterion agrees with the batch inverse.
  const double batch_trace = NormalizedTrace(batch.covariance, NoiseScaleOf(input.noise, 1.0));
  EXPECT_NEAR(plan.value.normalized_trace / batch_trace, 1.0, 1e-4);
  // Predictions never get worse as stations are added.
  for (size_t k = 1; k < plan.value.stations.size(); ++k) {
    if (!plan.value.stations[k - 1].expected) continue;
    EXPECT_LE(plan.value.stations[k].expected->x_translation(),
              plan.value.stations[k - 1].expected->x_translation() * (1 + 1e-9));
  }
}

TEST(Plan, PlannedBeatsRandomSetsOfTheSameSize) {
  const PlanInput input = PumaInput(2000, 5);
  PlanOptions options;
  options.count = 10;
  const StatusOr<Plan> plan = PlanStations(input, options);
  ASSERT_TRUE(plan.ok()) << plan.check.message;
  Rng rng(11);
  std::vector<double> random_traces;
  for (int t = 0; t < 20; ++t) {
    std::vector<Rigid3> set;
    for (int k = 0; k < 10; ++k) {
      set.push_back(input.candidates[static_cast<size_t>(rng.Uniform() * input.candidates.size())]);
    }
    random_traces.push_back(TraceOf(set, input));
  }
  std::sort(random_traces.begin(), random_traces.end());
  const double median = random_traces[10];
  // Joint-space samples of the PUMA: already a good spread, so the gain is
  // modest (the benchmark measures about 0.85).
  EXPECT_LT(plan.value.normalized_trace, 0.92 * median);
  EXPECT_LT(plan.value.normalized_trace, random_traces.front());
}

TEST(Plan, TheGuardKeepsEveryPartNoWorseThanTheRandomMedian) {
  const PlanInput input = PumaInput(10000, 1);  // the benchmark's case
  PlanOptions options;
  options.count = 10;
  const Plan plan = PlanStations(input, options).value;
  ASSERT_TRUE(plan.random_median_rms.has_value());
  EXPECT_GT(plan.guard_rounds, 0);
  const Uncertainty& e = *plan.stations.back().expected;
  const Eigen::Vector4d planned(e.x_rotation_deg(), e.x_translation(), e.z_rotation_deg(),
                                e.z_translation());
  for (int b = 0; b < 4; ++b) EXPECT_LE(planned(b), (*plan.random_median_rms)(b)) << b;
  // Without the guard the rotation of Z is traded away on this case.
  options.guard_rounds = 0;
  const Plan unguarded = PlanStations(input, options).value;
  EXPECT_FALSE(unguarded.random_median_rms.has_value());
  EXPECT_GT(unguarded.stations.back().expected->z_rotation_deg(), e.z_rotation_deg());
}

TEST(Plan, OnViewConstrainedCandidatesPlannedHalvesTheRandomTotal) {
  PlanInput input;
  input.X = PaperX();
  input.Z = PaperZ();
  input.noise = PaperNoise();
  Target target;
  target.cols = 9;
  target.rows = 6;
  target.square = 25.0;
  input.candidates = FlangePosesForViews(CameraSetup::kEyeInHand, target, input.X, input.Z, 2000, 4);
  PlanOptions options;
  options.count = 10;
  const Plan plan = PlanStations(input, options).value;
  Rng rng(12);
  std::vector<double> random_traces;
  for (int t = 0; t < 21; ++t) {
    std::vector<Rigid3> set;
    for (int k = 0; k < 10; ++k) {
      set.push_back(input.candidates[static_cast<size_t>(rng.Uniform() * input.candidates.size())]);
    }
    random_traces.push_back(TraceOf(set, input));
  }
  std::sort(random_traces.begin(), random_traces.end());
  EXPECT_LT(plan.normalized_trace, 0.55 * random_traces[10]);
}

TEST(Plan, ExchangeIsNeverWorseThanGreedyAndPlainGreedyHasNoExchanges) {
  const PlanInput input = PumaInput(1500, 8);
  PlanOptions greedy;
  greedy.count = 12;
  greedy.exchange_passes = 0;
  greedy.guard_rounds = 0;
  PlanOptions exchange = greedy;
  exchange.exchange_passes = 4;
  const Plan g = PlanStations(input, greedy).value;
  const Plan e = PlanStations(input, exchange).value;
  EXPECT_EQ(g.exchanges, 0);
  EXPECT_NEAR(g.normalized_trace, g.greedy_normalized_trace, 1e-12 * g.normalized_trace);
  EXPECT_NEAR(e.greedy_normalized_trace, g.normalized_trace, 1e-9 * g.normalized_trace);
  EXPECT_LE(e.normalized_trace, g.normalized_trace * (1 + 1e-12));
  // Every chosen index is distinct and valid.
  std::vector<int> idx;
  for (const PlannedStation& s : e.stations) idx.push_back(s.index);
  std::sort(idx.begin(), idx.end());
  EXPECT_EQ(std::unique(idx.begin(), idx.end()), idx.end());
}

TEST(Plan, DOptimalHasTheLargerLogDetAndPathOrderKeepsTheSet) {
  const PlanInput input = PumaInput(800, 4);
  PlanOptions a;
  a.count = 10;
  PlanOptions d = a;
  d.criterion = PlanCriterion::kD;
  const Plan pa = PlanStations(input, a).value;
  const Plan pd = PlanStations(input, d).value;
  const auto logdet = [&](const Plan& p) {
    std::vector<Rigid3> set;
    for (const PlannedStation& s : p.stations) set.push_back(s.base_from_flange);
    const Eigen::Matrix<double, 12, 12> F =
        InformationMatrix(NoiseFree(set, input.X, input.Z), input.X, input.Z, input.noise);
    const Eigen::LLT<Eigen::Matrix<double, 12, 12>> llt(F);
    return 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  };
  EXPECT_GE(logdet(pd), logdet(pa) - 1e-9);
  PlanOptions path = a;
  path.order_path = true;
  const Plan pp = PlanStations(input, path).value;
  std::vector<int> ia, ip;
  for (const PlannedStation& s : pa.stations) ia.push_back(s.index);
  for (const PlannedStation& s : pp.stations) ip.push_back(s.index);
  std::sort(ia.begin(), ia.end());
  std::sort(ip.begin(), ip.end());
  EXPECT_EQ(ia, ip);
}

TEST(Plan, PredictedErrorsMatchMeasuredOnes) {
  const PlanInput input = PumaInput(1000, 6);
  PlanOptions options;
  options.count = 12;
  const Plan plan = PlanStations(input, options).value;
  std::vector<Rigid3> set;
  for (const PlannedStation& s : plan.stations) set.push_back(s.base_from_flange);
  SimulationOptions sim;
  sim.distribution = NoiseDistribution::kGaussian;
  double sx = 0, tx = 0, sz = 0, tz = 0;
  const int trials = 40;
  for (int t = 0; t < trials; ++t) {
    sim.seed = 100 + t;
    const Simulation s = SimulateStations(set, sim);
    const Solution<MlSummary> ml = SolveMl(s.problem);
    ASSERT_TRUE(ml.ok()) << ml.message;
    sx += std::pow(LogSO3(s.X_true.rotation.transpose() * ml.X.rotation).norm() * kDegPerRad, 2);
    tx += (ml.X.translation - s.X_true.translation).squaredNorm();
    sz += std::pow(LogSO3(s.Z_true.rotation.transpose() * ml.Z.rotation).norm() * kDegPerRad, 2);
    tz += (ml.Z.translation - s.Z_true.translation).squaredNorm();
  }
  const Uncertainty& e = *plan.stations.back().expected;
  const double ratios[] = {e.x_rotation_deg() / std::sqrt(sx / trials),
                           e.x_translation() / std::sqrt(tx / trials),
                           e.z_rotation_deg() / std::sqrt(sz / trials),
                           e.z_translation() / std::sqrt(tz / trials)};
  for (double r : ratios) {
    EXPECT_GT(r, 0.75);
    EXPECT_LT(r, 1.33);
  }
}

TEST(Plan, BadInputAndOptionsAreNamed) {
  PlanInput input = PumaInput(5, 1);
  PlanOptions options;
  options.count = 6;
  StatusOr<Plan> p = PlanStations(input, options);
  EXPECT_EQ(p.check.status, Status::kInvalidInput);
  EXPECT_NE(p.check.message.find("5 candidates for 6"), std::string::npos) << p.check.message;
  options.count = 3;
  input.candidates[2].rotation(0, 0) += 0.1;
  p = PlanStations(input, options);
  EXPECT_EQ(p.check.status, Status::kInvalidInput);
  EXPECT_NE(p.check.message.find("candidates[2]"), std::string::npos) << p.check.message;
  input = PumaInput(5, 1);
  input.noise = NoiseModel();
  EXPECT_EQ(PlanStations(input, options).check.status, Status::kInvalidInput);
  input = PumaInput(5, 1);
  options.exchange_passes = -1;
  EXPECT_EQ(PlanStations(input, options).check.status, Status::kInvalidOptions);
  options = PlanOptions();
  options.count = 0;
  EXPECT_EQ(PlanStations(input, options).check.status, Status::kInvalidOptions);
  EXPECT_EQ(StringToPlanCriterion("d"), PlanCriterion::kD);
  EXPECT_FALSE(StringToPlanCriterion("e").has_value());
}

TEST(Plan, TheCriterionDoesNotDependOnTheLengthUnit) {
  PlanInput mm = PumaInput(400, 2);
  PlanInput m = mm;
  m.X.translation *= 1e-3;
  m.Z.translation *= 1e-3;
  m.noise.A.translation *= 1e-3;
  m.noise.B.translation *= 1e-3;
  for (Rigid3& c : m.candidates) c.translation *= 1e-3;
  PlanOptions options;
  options.count = 8;
  const Plan a = PlanStations(mm, options).value, b = PlanStations(m, options).value;
  ASSERT_EQ(a.stations.size(), b.stations.size());
  for (size_t k = 0; k < a.stations.size(); ++k) EXPECT_EQ(a.stations[k].index, b.stations[k].index);
  EXPECT_NEAR(a.normalized_trace / b.normalized_trace, 1.0, 1e-6);
}

}  // namespace
}  // namespace axzb
