#include "axzb/solvers/kronecker.h"

#include <gtest/gtest.h>

#include "axzb/model/metrics.h"
#include "axzb/solvers/internal/kronecker_system.h"
#include "axzb/solvers/kronecker_paper.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;
using testing::RotationErrorDeg;
using testing::TranslationError;

TEST(KroneckerSystem, StructuredNormalMatrixEqualsExplicitProduct) {
  const Simulation sim = PaperData(7, NoiseCase::kOnBoth);
  KroneckerNormalEquations normal;
  Eigen::Matrix<double, kKronCols, kKronCols> explicit_m = Eigen::Matrix<double, kKronCols, kKronCols>::Zero();
  for (const PosePair& p : sim.problem.pairs) {
    normal.Add(p);
    const auto D = KroneckerRows(p);
    explicit_m += D.transpose() * D;
  }
  EXPECT_LT((normal.Matrix() - explicit_m).norm(), 1e-12 * explicit_m.norm());
}

TEST(KroneckerSystem, ExactDataSatisfiesEquation10) {
  const Simulation sim = PaperData(5, NoiseCase::kNone);
  Eigen::Matrix<double, kKronCols, 1> y;
  y(kKronColB) = 1.0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      y(kKronColRx + 3 * r + c) = sim.X_true.rotation(r, c);
      y(kKronColRz + 3 * r + c) = sim.Z_true.rotation(r, c);
    }
  }
  y.segment<3>(kKronColTx) = sim.X_true.translation;
  y.segment<3>(kKronColTz) = sim.Z_true.translation;
  for (const PosePair& p : sim.problem.pairs) {
    EXPECT_LT((KroneckerRows(p) * y).norm(), 1e-9);
  }
}

TEST(Kronecker, FullDoublePrecisionOnExactData) {
  for (int n : {3, 10, 1000}) {
    const Simulation sim = PaperData(n, NoiseCase::kNone, 21);
    const auto r = SolveKronecker(sim.problem);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), 1e-11) << n;
    EXPECT_LT(RotationErrorDeg(r.Z, sim.Z_true), 1e-11) << n;
    EXPECT_LT(TranslationError(r.X, sim.X_true), 1e-10) << n;
    EXPECT_LT(TranslationError(r.Z, sim.Z_true), 1e-10) << n;
  }
}

// With scaling and the translation re-solve off, the structured normal
// matrix route computes the same TLS solution as the printed algorithm's
// explicit SVD.
TEST(Kronecker, WithoutImprovementsMatchesThePrintedAlgorithm) {
  const Simulation sim = PaperData(12, NoiseCase::kOnBoth, 4);
  KroneckerOptions o;
  o.balance = KroneckerBalance::kNone;
  o.resolve_translations = false;
  const auto a = SolveKronecker(sim.problem, o);
  const auto b = SolveKroneckerPaper(sim.problem);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT(RotationErrorDeg(a.X, b.X), 1e-7);
  EXPECT_LT(RotationErrorDeg(a.Z, b.Z), 1e-7);
  EXPECT_LT(TranslationError(a.X, b.X), 1e-6);
  EXPECT_LT(TranslationError(a.Z, b.Z), 1e-6);
}

// The improvements matter: the printed TLS in mm weighs translation rows
// ~100x too much, the data scale ~6x too little; balancing by the noise
// ratio beats both at small n, with the noise model or without it.
TEST(Kronecker, BalancingBeatsPrintedAndDataScaleWeighting) {
  double with_model = 0.0, estimated = 0.0, printed = 0.0, data_scale = 0.0;
  KroneckerOptions by_data;
  by_data.balance = KroneckerBalance::kCharacteristicLength;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const Simulation sim = PaperData(5, NoiseCase::kOnBoth, seed);
    Problem no_model = sim.problem;
    no_model.noise.reset();
    const auto error = [&](const auto& r) {
      EXPECT_TRUE(r.ok()) << r.message;
      return CompareToTruth(r.X, r.Z, sim.X_true, sim.Z_true).paper_error;
    };
    with_model += error(SolveKronecker(sim.problem));
    estimated += error(SolveKronecker(no_model));
    printed += error(SolveKroneckerPaper(sim.problem));
    data_scale += error(SolveKronecker(sim.problem, by_data));
  }
  EXPECT_LT(with_model, 0.7 * printed);
  EXPECT_LT(with_model, 0.9 * data_scale);
  EXPECT_LT(estimated, 0.7 * printed);
  EXPECT_LT(estimated, 0.9 * data_scale);
}

TEST(Kronecker, EstimatedBalanceIsCloseToTheModelsOne) {
  const Simulation sim = PaperData(30, NoiseCase::kOnBoth, 8);
  Problem no_model = sim.problem;
  no_model.noise.reset();
  const double from_model = SolveKronecker(sim.problem).summary.length_scale;
  const double estimated = SolveKronecker(no_model).summary.length_scale;
  EXPECT_GT(from_model, 50.0);   // ~ sigma_t / sigma_r ~ 100 mm here
  EXPECT_LT(from_model, 200.0);
  EXPECT_NEAR(estimated / from_model, 1.0, 0.5);
}

TEST(Kronecker, ReportsItsDiagnostics) {
  const Simulation sim = PaperData(10, NoiseCase::kOnA);
  const auto r = SolveKronecker(sim.problem);
  ASSERT_TRUE(r.ok());
  EXPECT_GT(r.summary.length_scale, 10.0);
  EXPECT_LT(r.summary.length_scale, CharacteristicLength(sim.problem.pairs));
  EXPECT_GT(r.summary.second_singular_value, r.summary.smallest_singular_value);
  EXPECT_GT(r.summary.homogeneous_weight, 0.0);
}

// A zero noise model gives no balance, so no balanced solve follows the
// rough first one (kronecker.cc): the result must still be a full solve,
// with its eigenvalues, and exact.
TEST(Kronecker, ZeroNoiseModelStillGivesAFullSolve) {
  const Simulation sim = PaperData(10, NoiseCase::kNone);
  ASSERT_TRUE(sim.problem.noise.has_value());
  const auto r = SolveKronecker(sim.problem);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.summary.second_singular_value, 1e-3);
  EXPECT_LT(RotationErrorDeg(r.Z, sim.Z_true), 1e-9);
  EXPECT_LT(TranslationError(r.Z, sim.Z_true), 1e-9 * sim.Z_true.translation.norm());
}

TEST(Kronecker, SmallHomogeneousWeightIsAnError) {
  const Simulation sim = PaperData(10, NoiseCase::kOnA);
  KroneckerOptions o;
  o.min_homogeneous_weight = 0.999;  // no real solution has |v[0]| this large
  const auto r = SolveKronecker(sim.problem, o);
  EXPECT_EQ(r.status, Status::kDegenerate);
  EXPECT_NE(r.message.find("v[0]"), std::string::npos);
}

TEST(Kronecker, RankDeficiencyIsAnError) {
  const Simulation sim = PaperData(10, NoiseCase::kOnA);
  KroneckerOptions o;
  o.rank_tolerance = 0.5;  // declares every system rank-deficient
  const auto r = SolveKronecker(sim.problem, o);
  EXPECT_EQ(r.status, Status::kDegenerate);
  EXPECT_NE(r.message.find("rank-deficient"), std::string::npos);
}

TEST(Kronecker, InvalidOptions) {
  KroneckerOptions o;
  o.rank_tolerance = -1;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  const auto r = SolveKronecker(PaperData(5, NoiseCase::kNone).problem, o);
  EXPECT_EQ(r.status, Status::kInvalidOptions);
  EXPECT_NE(r.message.find("rank_tolerance"), std::string::npos);
}

}  // namespace
}  // namespace axzb
