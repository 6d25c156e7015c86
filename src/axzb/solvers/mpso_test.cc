#include "axzb/solvers/mpso.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "axzb/calibration/solve.h"
#include "axzb/model/metrics.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;
using testing::RotationErrorDeg;
using testing::TranslationError;

bool BitIdentical(const Rigid3& a, const Rigid3& b) {
  return a.rotation == b.rotation && a.translation == b.translation;
}

TEST(Mpso, RecoversNoiseFreeDataFromRangesAlone) {
  for (int n : {5, 10, 30}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const Simulation sim = PaperData(n, NoiseCase::kNone, 31);
    const double scale = CharacteristicLength(sim.problem.pairs);
    const auto r = SolveMpso(sim.problem);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), 1e-4);
    EXPECT_LT(RotationErrorDeg(r.Z, sim.Z_true), 1e-4);
    EXPECT_LT(TranslationError(r.X, sim.X_true), 1e-3 * scale);
    EXPECT_LT(TranslationError(r.Z, sim.Z_true), 1e-3 * scale);
  }
}

// The swarm alone (no polish) does the work of the search: from the random
// population to the neighbourhood of the optimum (a few degrees: it does
// not converge further in its default 100 iterations; see mpso.h).
TEST(Mpso, SwarmAloneGetsNearOnNoiseFreeData) {
  const Simulation sim = PaperData(10, NoiseCase::kNone, 32);
  MpsoOptions o;
  o.polish = false;
  const Solution<MpsoSummary> s = SolveMpso(sim.problem, o);
  const auto& r = s;
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), 10.0);
  EXPECT_LT(RotationErrorDeg(r.Z, sim.Z_true), 10.0);
  EXPECT_LT(TranslationError(r.X, sim.X_true), 100.0);
  EXPECT_LT(TranslationError(r.Z, sim.Z_true), 100.0);
  EXPECT_LT(s.summary.history.back(), 1e-2 * s.summary.history.front());
  EXPECT_EQ(r.summary.polish_iterations, 0);
  EXPECT_FALSE(r.summary.polished);
}

// The paper's variant: unnormalized quaternions held near unit norm by the
// penalty terms mu3, mu4 of (16).
TEST(Mpso, PenaltyVariantRecoversNoiseFreeData) {
  const Simulation sim = PaperData(10, NoiseCase::kNone, 33);
  MpsoOptions o;
  o.normalize_quaternions = false;
  const auto r = SolveMpso(sim.problem, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), 1e-4);
  EXPECT_LT(RotationErrorDeg(r.Z, sim.Z_true), 1e-4);
  EXPECT_LT(TranslationError(r.X, sim.X_true), 0.1);
  EXPECT_LT(TranslationError(r.Z, sim.Z_true), 0.1);
}

// Coordinates relative to data-derived ranges make the swarm itself
// unit-free: the same search in mm and in m, to rounding. The paper's
// literal mutation, N(0, 1/k) in the data's own unit, is not.
TEST(Mpso, SwarmIsUnitFreeUnlessTheMutationIsAbsolute) {
  const Simulation mm = PaperData(10, NoiseCase::kOnBoth, 43);
  Problem m = mm.problem;
  m.pairs = ScaleTranslations(m.pairs, 1e-3);
  m.noise->A.translation *= 1e-3;
  m.noise->B.translation *= 1e-3;
  MpsoOptions o;
  o.polish = false;
  const auto difference = [&](const MpsoOptions& options) {
    const auto a = SolveMpso(mm.problem, options);
    const auto b = SolveMpso(m, options);
    EXPECT_TRUE(a.ok() && b.ok());
    return std::max(RotationErrorDeg(a.X, b.X), RotationErrorDeg(a.Z, b.Z));
  };
  EXPECT_LT(difference(o), 1e-6);
  o.mutation_scale = MpsoMutationScale::kAbsolute;
  EXPECT_GT(difference(o), 1e-3);
}

TEST(Mpso, SameSeedSameResultWhateverTheThreads) {
  const Simulation sim = PaperData(12, NoiseCase::kOnBoth, 34);
  MpsoOptions o;
  o.seed = 99;
  o.num_threads = 1;
  const Solution<MpsoSummary> one = SolveMpso(sim.problem, o);
  ASSERT_TRUE(one.ok()) << one.message;
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE("threads = " + std::to_string(threads));
    o.num_threads = threads;
    const Solution<MpsoSummary> other = SolveMpso(sim.problem, o);
    ASSERT_TRUE(other.ok()) << other.message;
    EXPECT_TRUE(BitIdentical(one.X, other.X));
    EXPECT_TRUE(BitIdentical(one.Z, other.Z));
    EXPECT_EQ(one.summary.history, other.summary.history);
    EXPECT_EQ(one.summary.final_fitness, other.summary.final_fitness);
    EXPECT_EQ(one.summary.evaluations, other.summary.evaluations);
  }
  // Without the polish the answer is the swarm's own, and still identical.
  o.polish = false;
  o.num_threads = 1;
  const auto a = SolveMpso(sim.problem, o);
  o.num_threads = 3;
  const auto b = SolveMpso(sim.problem, o);
  EXPECT_TRUE(BitIdentical(a.X, b.X));
  EXPECT_TRUE(BitIdentical(a.Z, b.Z));
}

TEST(Mpso, TheSeedDrivesTheSearch) {
  const Simulation sim = PaperData(12, NoiseCase::kOnBoth, 35);
  MpsoOptions o;
  o.polish = false;
  o.seed = 1;
  const Solution<MpsoSummary> a = SolveMpso(sim.problem, o);
  o.seed = 2;
  const Solution<MpsoSummary> b = SolveMpso(sim.problem, o);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NE(a.summary.history, b.summary.history);
  EXPECT_FALSE(BitIdentical(a.X, b.X));
}

TEST(Mpso, ReportsHistoryAndCounts) {
  const Simulation sim = PaperData(10, NoiseCase::kOnBoth, 36);
  MpsoOptions o;
  o.swarm_size = 17;
  o.max_iterations = 123;
  const Solution<MpsoSummary> s = SolveMpso(sim.problem, o);
  ASSERT_TRUE(s.ok()) << s.message;
  const MpsoSummary& info = s.summary;
  const std::vector<double>& history = info.history;
  ASSERT_EQ(static_cast<int>(history.size()), info.iterations);
  EXPECT_LE(info.iterations, 123);
  for (size_t k = 1; k < history.size(); ++k) EXPECT_LE(history[k], history[k - 1]);
  EXPECT_GE(info.swarm_fitness, history.back());  // the answer's swarm
  EXPECT_GE(info.swarms_at_best, 1);
  EXPECT_LE(info.swarms_at_best, o.num_swarms);
  EXPECT_GE(info.evaluations, 17 * info.iterations);
  EXPECT_LE(info.final_fitness, info.swarm_fitness * (1 + 1e-9));
  EXPECT_GT(info.final_fitness, 0.0);
}

TEST(Mpso, StopsOnStagnation) {
  const Simulation sim = PaperData(10, NoiseCase::kOnBoth, 37);
  MpsoOptions o;
  o.max_iterations = 5000;
  o.stagnation_iterations = 20;
  o.stagnation_tolerance = 1e-3;
  const auto r = SolveMpso(sim.problem, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.summary.stopped_on_stagnation);
  EXPECT_LT(r.summary.iterations, 5000);
}

// With the noise model, mu1 and mu2 make f the chi-square of the residuals:
// about 12 n - 12 at the optimum.
TEST(Mpso, NoiseModelWeightsMakeTheFitnessAChiSquare) {
  const int n = 40;
  const Simulation sim = PaperData(n, NoiseCase::kOnBoth, 38, NoiseDistribution::kGaussian);
  ASSERT_TRUE(sim.problem.noise.has_value());
  const auto r = SolveMpso(sim.problem);
  ASSERT_TRUE(r.ok()) << r.message;
  const double expected = 12.0 * n - 12.0;
  EXPECT_GT(r.summary.final_fitness, 0.7 * expected);
  EXPECT_LT(r.summary.final_fitness, 1.3 * expected);
}

// Without a model, f is (16) with mu1 = 1, mu2 = 1 / L0^2, computed here
// pair by pair.
TEST(Mpso, FitnessIsEquation16) {
  Simulation sim = PaperData(9, NoiseCase::kOnBoth, 39);
  sim.problem.noise.reset();
  const Rigid3 X(ExpSO3(Eigen::Vector3d(0.3, -1.2, 2.0)), Eigen::Vector3d(10, -40, 7));
  const Rigid3 Z(ExpSO3(Eigen::Vector3d(-2.5, 0.1, 0.4)), Eigen::Vector3d(-300, 20, 900));
  const double L0 = CharacteristicLength(sim.problem.pairs);
  double expected = 0.0;
  for (const PosePair& p : sim.problem.pairs) {
    expected += (p.A.rotation * X.rotation - Z.rotation * p.B.rotation).squaredNorm();
    expected += (p.A.rotation * X.translation + p.A.translation -
                 Z.rotation * p.B.translation - Z.translation)
                    .squaredNorm() /
                (L0 * L0);
  }
  const StatusOr<double> f = MpsoFitness(sim.problem, X, Z);
  ASSERT_TRUE(f.ok()) << f.check.message;
  EXPECT_NEAR(f.value, expected, 1e-10 * expected);
  const StatusOr<double> at_truth = MpsoFitness(PaperData(9, NoiseCase::kNone, 39).problem,
                                                sim.X_true, sim.Z_true);
  ASSERT_TRUE(at_truth.ok());
  EXPECT_LT(at_truth.value, 1e-24);
}

TEST(Mpso, DerivedRangesContainTheTruth) {
  for (uint64_t seed : {1, 2, 3, 4}) {
    for (const Robot& robot : {Puma560(), Ur5()}) {
      const Simulation sim =
          PaperData(6, NoiseCase::kOnBoth, seed, NoiseDistribution::kUniform, robot);
      const auto r = SolveMpso(sim.problem);
      ASSERT_TRUE(r.ok()) << r.message;
      EXPECT_GT(r.summary.range_tx, sim.X_true.translation.norm());
      EXPECT_GT(r.summary.range_tz, sim.Z_true.translation.norm());
    }
  }
}

TEST(Mpso, HonoursTranslationRangesThatExcludeTheTruth) {
  const Simulation sim = PaperData(10, NoiseCase::kNone, 40);
  // t_X of the truth is (9.19, 5.40, 62.65) mm: z is outside [-30, 30].
  MpsoOptions o;
  o.range_tX = MpsoBox::Cube(-30.0, 30.0);
  // t_Z of the truth is (164.2, 301.6, -962.8) mm: z is outside [-1000, -970].
  o.range_tZ = MpsoBox{Eigen::Vector3d(100, 250, -1000), Eigen::Vector3d(200, 350, -970)};
  const auto r = SolveMpso(sim.problem, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LE(r.X.translation.cwiseAbs().maxCoeff(), 30.0);
  EXPECT_GE(r.X.translation.z(), 29.9);  // pressed against the wall nearest the truth
  EXPECT_TRUE((r.Z.translation.array() >= o.range_tZ->lo.array()).all());
  EXPECT_TRUE((r.Z.translation.array() <= o.range_tZ->hi.array()).all());
  // Boxes that contain the truth give it back.
  o.range_tX = MpsoBox::Cube(-100.0, 100.0);
  o.range_tZ = MpsoBox{Eigen::Vector3d(100, 250, -1000), Eigen::Vector3d(200, 350, -900)};
  const auto inside = SolveMpso(sim.problem, o);
  ASSERT_TRUE(inside.ok()) << inside.message;
  EXPECT_LT(TranslationError(inside.X, sim.X_true), 1e-3);
  EXPECT_DOUBLE_EQ(inside.summary.range_tx, 100.0);
}

TEST(Mpso, PolishFromTheTruthStaysThere) {
  const Simulation sim = PaperData(10, NoiseCase::kNone, 41);
  const auto r = PolishMpso(sim.problem, sim.X_true, sim.Z_true);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), 1e-9);
  EXPECT_LT(TranslationError(r.Z, sim.Z_true), 1e-7);
  EXPECT_LT(r.summary.final_fitness, 1e-20);
}

TEST(Mpso, BadOptionsAreCleanErrors) {
  const Simulation sim = PaperData(10, NoiseCase::kOnBoth, 42);
  const auto expect_invalid = [&](const MpsoOptions& o, const std::string& word) {
    const auto r = SolveMpso(sim.problem, o);
    EXPECT_EQ(r.status, Status::kInvalidOptions) << word;
    EXPECT_NE(r.message.find(word), std::string::npos) << r.message;
    SolverOptions so;
    so.mpso = o;
    EXPECT_EQ(Solve(Method::kMpso, sim.problem, so).status, Status::kInvalidOptions) << word;
  };
  MpsoOptions o;
  o.swarm_size = 0;
  expect_invalid(o, "swarm_size");
  o = {};
  o.max_iterations = 0;
  expect_invalid(o, "max_iterations");
  o = {};
  o.range_tX = MpsoBox::Cube(5.0, -5.0);
  expect_invalid(o, "range_tX");
  o = {};
  o.range_tZ = MpsoBox::Cube(1.0, 1.0);
  expect_invalid(o, "range_tZ");
  o = {};
  o.range_tZ = MpsoBox::Cube(0.0, std::nan(""));
  expect_invalid(o, "range_tZ");
  o = {};
  o.mutation_probability = 1.5;
  expect_invalid(o, "mutation_probability");
  o = {};
  o.velocity_clamp = 0.0;
  expect_invalid(o, "velocity_clamp");
  o = {};
  o.w_min = 0.95;
  expect_invalid(o, "w_min");
  o = {};
  o.num_threads = -1;
  expect_invalid(o, "num_threads");
}

}  // namespace
}  // namespace axzb
