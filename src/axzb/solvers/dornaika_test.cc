#include "axzb/solvers/dornaika.h"

#include <gtest/gtest.h>

#include "axzb/core/validate.h"
#include "axzb/model/metrics.h"
#include "axzb/solvers/kronecker.h"
#include "axzb/solvers/zhuang.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;
using testing::RotationErrorDeg;
using testing::TranslationError;

TEST(Dornaika, ExactWithAnARotationOfAngleExactlyPi) {
  Simulation sim = PaperData(10, NoiseCase::kNone);
  const Rigid3 A(ExpSO3(kPi * Eigen::Vector3d(0.3, -0.5, 0.8).normalized()),
                 Eigen::Vector3d(120.0, -40.0, 700.0));
  sim.problem.pairs[4] = {A, sim.Z_true.Inverse() * A * sim.X_true};
  ASSERT_EQ(SolveZhuang(sim.problem).status, Status::kDegenerate);
  const auto r = SolveDornaika(sim.problem);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), 1e-9);
  EXPECT_LT(RotationErrorDeg(r.Z, sim.Z_true), 1e-9);
  EXPECT_LT(TranslationError(r.X, sim.X_true), 1e-9);
  EXPECT_LT(TranslationError(r.Z, sim.Z_true), 1e-9);
}

TEST(Dornaika, SingularValuesShowTheFitOfTheRotations) {
  const auto exact = SolveDornaika(PaperData(10, NoiseCase::kNone).problem);
  ASSERT_TRUE(exact.ok()) << exact.message;
  EXPECT_NEAR(exact.summary.largest_singular_value, 1.0, 1e-12);
  EXPECT_LT(exact.summary.second_singular_value, 0.99);
  const auto noisy = SolveDornaika(PaperData(10, NoiseCase::kOnBoth).problem);
  ASSERT_TRUE(noisy.ok()) << noisy.message;
  EXPECT_LT(noisy.summary.largest_singular_value, 1.0 - 1e-7);
}

// Rotations about two axes that are almost the same pass CheckObservable's
// tolerance but leave C with (numerically) equal top singular values.
TEST(Dornaika, ReportsAnUnseparatedSingularValueAsDegenerate) {
  Problem p;
  const Rigid3 X = PaperX(), Z = PaperZ();
  for (int i = 0; i < 6; ++i) {
    const Rigid3 B(ExpSO3(Eigen::Vector3d(1e-10 * i * i, 0.0, 0.3 + 0.4 * i)),
                   Eigen::Vector3d(100.0 + 10 * i, -50.0 * i, 300.0 + 7 * i * i));
    p.pairs.push_back({Z * B * X.Inverse(), B});
  }
  ASSERT_EQ(CheckObservable(p.pairs).status, Status::kDegenerate);
  DornaikaOptions o;
  o.observability_tolerance_rad = 0.0;
  const auto r = SolveDornaika(p, o);
  EXPECT_EQ(r.status, Status::kDegenerate) << r.message;
  EXPECT_NE(r.message.find("singular values"), std::string::npos) << r.message;
  o.gap_tolerance = 1.0;
  EXPECT_EQ(SolveDornaika(p, o).status, Status::kInvalidOptions);
}

// A sound closed form: on the paper's simulation as accurate as kronecker
// within a small factor, and more accurate than zhuang on average.
TEST(Dornaika, NoisyAccuracyIsSane) {
  double dornaika = 0.0, kronecker = 0.0, zhuang = 0.0;
  const int trials = 30;
  for (uint64_t seed = 1; seed <= trials; ++seed) {
    const Simulation sim = PaperData(10, NoiseCase::kOnBoth, seed);
    const auto d = SolveDornaika(sim.problem);
    const auto k = SolveKronecker(sim.problem);
    const auto z = SolveZhuang(sim.problem);
    ASSERT_TRUE(d.ok() && k.ok() && z.ok()) << d.message << k.message << z.message;
    const TruthError e = CompareToTruth(d.X, d.Z, sim.X_true, sim.Z_true);
    EXPECT_LT(e.rot_err_x_deg, 1.0) << seed;
    EXPECT_LT(e.rot_err_z_deg, 1.0) << seed;
    dornaika += e.paper_error / trials;
    kronecker += CompareToTruth(k.X, k.Z, sim.X_true, sim.Z_true).paper_error / trials;
    zhuang += CompareToTruth(z.X, z.Z, sim.X_true, sim.Z_true).paper_error / trials;
  }
  EXPECT_LT(dornaika, 3.0 * kronecker);
  EXPECT_LT(dornaika, zhuang);
}

}  // namespace
}  // namespace axzb
