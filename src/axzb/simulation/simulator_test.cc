#include "axzb/simulation/simulator.h"

#include <cmath>

#include <gtest/gtest.h>

#include "axzb/core/so3.h"

namespace axzb {
namespace {

SimulationOptions Options(NoiseCase c, NoiseDistribution d = NoiseDistribution::kUniform) {
  SimulationOptions o;
  o.num_stations = 200;
  o.noise_case = c;
  o.distribution = d;
  o.seed = 42;
  return o;
}

TEST(Simulator, PaperTruthIsOrthonormalizedPrintedValue) {
  const Rigid3 X = PaperX(), Z = PaperZ();
  EXPECT_LT(OrthonormalityError(X.rotation), 1e-14);
  EXPECT_LT(OrthonormalityError(Z.rotation), 1e-14);
  EXPECT_NEAR(X.rotation(0, 0), -0.97651, 5e-5);
  EXPECT_NEAR(X.rotation(0, 2), -0.19356, 5e-5);  // sign read as lost in print
  EXPECT_NEAR(Z.rotation(2, 1), 0.99935, 5e-5);
  EXPECT_DOUBLE_EQ(Z.translation.z(), -962.841);
}

TEST(Simulator, NoiseFreeDataSatisfiesTheEquation) {
  const Simulation sim = Simulate(Options(NoiseCase::kNone));
  for (const PosePair& p : sim.problem.pairs) {
    const Rigid3 lhs = p.A * sim.X_true, rhs = sim.Z_true * p.B;
    EXPECT_LT((lhs.ToMatrix() - rhs.ToMatrix()).norm(), 1e-9);
  }
}

TEST(Simulator, StationsStayWithinJointLimits) {
  const Simulation sim = Simulate(Options(NoiseCase::kNone));
  const Robot puma = Puma560();
  for (const Eigen::VectorXd& q : sim.joints) {
    for (int j = 0; j < 6; ++j) {
      EXPECT_GE(q(j), puma.joints[j].min_rad);
      EXPECT_LE(q(j), puma.joints[j].max_rad);
    }
  }
}

TEST(Simulator, SameSeedSameDataOtherSeedOtherData) {
  const Simulation a = Simulate(Options(NoiseCase::kOnBoth));
  const Simulation b = Simulate(Options(NoiseCase::kOnBoth));
  SimulationOptions o = Options(NoiseCase::kOnBoth);
  o.seed = 43;
  const Simulation c = Simulate(o);
  for (size_t i = 0; i < a.problem.pairs.size(); ++i) {
    EXPECT_EQ(a.problem.pairs[i].A.ToMatrix(), b.problem.pairs[i].A.ToMatrix());
    EXPECT_EQ(a.problem.pairs[i].B.ToMatrix(), b.problem.pairs[i].B.ToMatrix());
  }
  EXPECT_NE(a.problem.pairs[0].B.ToMatrix(), c.problem.pairs[0].B.ToMatrix());
}

TEST(Simulator, NoiseCasesPerturbTheRightSide) {
  const Simulation none = Simulate(Options(NoiseCase::kNone));
  const Simulation on_a = Simulate(Options(NoiseCase::kOnA));
  const Simulation on_b = Simulate(Options(NoiseCase::kOnB));
  const Simulation both = Simulate(Options(NoiseCase::kOnBoth));
  for (size_t i = 0; i < none.problem.pairs.size(); ++i) {
    EXPECT_NE(on_a.problem.pairs[i].A.translation, none.problem.pairs[i].A.translation);
    EXPECT_EQ(on_a.problem.pairs[i].B.ToMatrix(), none.problem.pairs[i].B.ToMatrix());
    EXPECT_EQ(on_b.problem.pairs[i].A.ToMatrix(), none.problem.pairs[i].A.ToMatrix());
    EXPECT_NE(on_b.problem.pairs[i].B.translation, none.problem.pairs[i].B.translation);
    // Case 4 shares the noise of case 2 on A and of case 3 on B.
    EXPECT_EQ(both.problem.pairs[i].A.ToMatrix(), on_a.problem.pairs[i].A.ToMatrix());
    EXPECT_EQ(both.problem.pairs[i].B.ToMatrix(), on_b.problem.pairs[i].B.ToMatrix());
  }
  EXPECT_EQ(on_a.problem.noise->B.rotation_rad, 0.0);
  EXPECT_GT(on_a.problem.noise->A.rotation_rad, 0.0);
}

// The noise has the documented distribution: uniform within sqrt(3) sigma,
// and per-axis standard deviation sigma for both distributions.
TEST(Simulator, NoiseHasTheDocumentedSpread) {
  for (NoiseDistribution d : {NoiseDistribution::kUniform, NoiseDistribution::kGaussian}) {
    SimulationOptions o = Options(NoiseCase::kOnA, d);
    o.num_stations = 4000;
    const Simulation noisy = Simulate(o);
    o.noise_case = NoiseCase::kNone;
    const Simulation clean = Simulate(o);
    double sum_w2 = 0, sum_v2 = 0, max_w = 0, max_v = 0;
    for (size_t i = 0; i < clean.problem.pairs.size(); ++i) {
      const Eigen::Vector3d w = LogSO3(clean.problem.pairs[i].A.rotation.transpose() *
                                       noisy.problem.pairs[i].A.rotation);
      const Eigen::Vector3d v = noisy.problem.pairs[i].A.translation - clean.problem.pairs[i].A.translation;
      sum_w2 += w.squaredNorm();
      sum_v2 += v.squaredNorm();
      max_w = std::max(max_w, w.cwiseAbs().maxCoeff());
      max_v = std::max(max_v, v.cwiseAbs().maxCoeff());
    }
    const double n = 3.0 * clean.problem.pairs.size();
    EXPECT_NEAR(std::sqrt(sum_w2 / n) * kDegPerRad, o.rotation_sigma_deg, 0.03 * o.rotation_sigma_deg);
    EXPECT_NEAR(std::sqrt(sum_v2 / n), o.translation_sigma, 0.03 * o.translation_sigma);
    if (d == NoiseDistribution::kUniform) {
      EXPECT_LE(max_w * kDegPerRad, 0.5 + 1e-9);
      EXPECT_LE(max_v, 1.0 + 1e-9);
    } else {
      EXPECT_GT(max_v, 1.0);  // Gaussian tails go beyond the uniform's bound
    }
  }
}

TEST(Simulator, OptionsValidity) {
  SimulationOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.num_stations = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("stations"), std::string::npos);
  o = SimulationOptions();
  o.translation_sigma = -1;
  EXPECT_FALSE(o.IsValid(&error));
  o = SimulationOptions();
  o.noise_case = static_cast<NoiseCase>(7);
  EXPECT_FALSE(o.IsValid(&error));
}

}  // namespace
}  // namespace axzb
