#include "axzb/solvers/ml.h"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "axzb/model/metrics.h"
#include "axzb/model/uncertainty.h"
#include "axzb/solvers/dornaika_lm.h"
#include "axzb/solvers/kronecker_paper.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;
using testing::RotationErrorDeg;
using testing::TranslationError;

Simulation Gaussian(int n, NoiseCase c, uint64_t seed) {
  return PaperData(n, c, seed, NoiseDistribution::kGaussian);
}

// The statistical limit: over seeded trials, the RMS error of each block
// (rotation and translation of X and Z) is at the Cramer-Rao bound, and the
// reported covariance is consistent with the actual errors (the mean of
// e^T C^-1 e is 12, the number of parameters).
TEST(Ml, ReachesTheBoundWithConsistentUncertainty) {
  const int trials = 150;
  for (NoiseCase c : {NoiseCase::kOnA, NoiseCase::kOnB, NoiseCase::kOnBoth}) {
    SCOPED_TRACE(static_cast<int>(c));
    double err[4] = {0, 0, 0, 0}, bound[4] = {0, 0, 0, 0}, nees = 0.0;
    for (int seed = 1; seed <= trials; ++seed) {
      const Simulation sim = Gaussian(10, c, seed);
      const auto r = SolveMl(sim.problem);
      ASSERT_TRUE(r.ok()) << r.message;
      ASSERT_TRUE(r.uncertainty.has_value());
      const Simulation clean = Gaussian(10, NoiseCase::kNone, seed);
      const StatusOr<Uncertainty> crb =
          CramerRaoBound(clean.problem.pairs, sim.X_true, sim.Z_true, *sim.problem.noise);
      ASSERT_TRUE(crb.ok());
      const Eigen::Matrix<double, 12, 1> e = ErrorVector(r.X, r.Z, sim.X_true, sim.Z_true);
      for (int b = 0; b < 4; ++b) {
        err[b] += e.segment<3>(3 * b).squaredNorm();
        bound[b] += crb.value.covariance.block<3, 3>(3 * b, 3 * b).trace();
      }
      nees += e.dot(r.uncertainty->covariance.ldlt().solve(e));
    }
    for (int b = 0; b < 4; ++b) {
      // 150 trials x 3 axes: the ratio is known to ~5 %.
      EXPECT_LT(std::sqrt(err[b] / bound[b]), 1.12) << "block " << b;
      EXPECT_GT(std::sqrt(err[b] / bound[b]), 0.88) << "block " << b;
    }
    EXPECT_NEAR(nees / trials, 12.0, 0.15 * 12.0);
  }
}

// Efficiency, asserted tightly enough to catch an estimator 5% above the
// bound: 1200 trials per cell put the sampling error of each ratio near 1%,
// so [0.96, 1.04] is about 3.5 of it wide on each side. The same yardstick
// rejects dornaika-lm, which is 5-11% above the bound on the rotation of Z
// (docs/results.md, "Accuracy"): the test has the power it claims.
TEST(Ml, IsEfficientToWithinFourPercent) {
  constexpr int kTrials = 1200;
  const auto ml = [](const Problem& p) { return SolveMl(p); };
  for (NoiseCase c : {NoiseCase::kOnA, NoiseCase::kOnBoth}) {
    for (int n : {5, 10, 20}) {
      SCOPED_TRACE("case " + std::to_string(static_cast<int>(c)) + ", n = " + std::to_string(n));
      const Eigen::Vector4d ratio = testing::RmsErrorOverBound(ml, c, n, kTrials);
      for (int b = 0; b < 4; ++b) {
        EXPECT_LT(ratio(b), 1.04) << "block " << b;
        EXPECT_GT(ratio(b), 0.96) << "block " << b;
      }
    }
  }
  const auto dornaika_lm = [](const Problem& p) { return SolveDornaikaLm(p); };
  const Eigen::Vector4d peer = testing::RmsErrorOverBound(dornaika_lm, NoiseCase::kOnA, 10, kTrials);
  EXPECT_GT(peer(2), 1.04) << "the rotation of Z of dornaika-lm";
}

TEST(Ml, BeatsItsClosedFormStartUnderNoise) {
  double ml = 0.0, start = 0.0;
  for (int seed = 1; seed <= 40; ++seed) {
    const Simulation sim = PaperData(5, NoiseCase::kOnBoth, seed);
    const auto r = SolveMl(sim.problem);
    const auto k = SolveKronecker(sim.problem);
    ASSERT_TRUE(r.ok() && k.ok());
    ml += CompareToTruth(r.X, r.Z, sim.X_true, sim.Z_true).paper_error;
    start += CompareToTruth(k.X, k.Z, sim.X_true, sim.Z_true).paper_error;
  }
  EXPECT_LT(ml, 0.8 * start);
}

// Never worse in its own cost than its start, and converging, on a sweep of
// noise cases, station counts and seeds; and from a poor start (the printed
// algorithm, or a perturbed truth) it reaches the same optimum as from
// `kronecker`.
TEST(Ml, NeverAboveItsStartAndConvergesFromOtherStarts) {
  for (NoiseCase c : {NoiseCase::kNone, NoiseCase::kOnA, NoiseCase::kOnB, NoiseCase::kOnBoth}) {
    for (int n : {3, 5, 10, 30}) {
      for (int seed = 1; seed <= 4; ++seed) {
        SCOPED_TRACE(std::to_string(static_cast<int>(c)) + "/" + std::to_string(n) + "/" + std::to_string(seed));
        const Simulation sim = PaperData(n, c, seed);
        const auto r = SolveMl(sim.problem);
        ASSERT_TRUE(r.ok()) << r.message;
        EXPECT_LE(r.summary.final_cost, r.summary.start_cost);
        if (c == NoiseCase::kNone) continue;
        Rigid3 X0 = sim.X_true, Z0 = sim.Z_true;
        X0.rotation = X0.rotation * ExpSO3(Eigen::Vector3d(0.05, -0.03, 0.04));
        Z0.translation += Eigen::Vector3d(20.0, -15.0, 10.0);
        const auto paper = SolveKroneckerPaper(sim.problem);
        ASSERT_TRUE(paper.ok());
        for (const auto& [X, Z] : {std::pair{X0, Z0}, std::pair{paper.X, paper.Z}}) {
          const auto other = RefineMl(sim.problem, X, Z);
          ASSERT_TRUE(other.ok()) << other.message;
          EXPECT_LT(RotationErrorDeg(other.X, r.X), 1e-7);
          EXPECT_LT(TranslationError(other.Z, r.Z), 1e-6);
        }
      }
    }
  }
}

TEST(Ml, WithoutANoiseModelEstimatesItAndSaysSo) {
  Simulation sim = Gaussian(60, NoiseCase::kOnA, 4);
  const NoiseLevel truth = sim.problem.noise->A;
  sim.problem.noise.reset();
  const auto r = SolveMl(sim.problem);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.summary.noise_estimated, 1.0);
  EXPECT_NEAR(r.summary.estimated_rotation_sigma_deg, truth.rotation_rad * kDegPerRad,
              0.2 * truth.rotation_rad * kDegPerRad);
  EXPECT_NEAR(r.summary.estimated_translation_sigma, truth.translation, 0.2 * truth.translation);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("no noise model"), std::string::npos);
  ASSERT_TRUE(r.uncertainty.has_value());
  EXPECT_GT(r.uncertainty->x_rotation_deg(), 0.0);
}

TEST(Ml, WithAModelSaysNothingAboutEstimation) {
  const auto r = SolveMl(PaperData(10, NoiseCase::kOnA, 2).problem);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.summary.noise_estimated, 0.0);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Ml, ExactDataWithoutModelStaysExact) {
  Simulation sim = PaperData(8, NoiseCase::kNone, 3);
  sim.problem.noise.reset();
  const auto r = SolveMl(sim.problem);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), 1e-9);
  EXPECT_LT(TranslationError(r.Z, sim.Z_true), 1e-8);
}

TEST(Ml, InvalidOptionsAndStarts) {
  MlOptions o;
  o.max_iterations = 0;
  EXPECT_EQ(SolveMl(PaperData(5, NoiseCase::kOnA).problem, o).status, Status::kInvalidOptions);
  Rigid3 bad = PaperX();
  bad.translation.x() = std::nan("");
  const auto r = RefineMl(PaperData(5, NoiseCase::kOnA).problem, bad, PaperZ());
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("initial X"), std::string::npos);
}

}  // namespace
}  // namespace axzb
