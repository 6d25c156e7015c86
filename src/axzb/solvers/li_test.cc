#include "axzb/solvers/li.h"

#include <algorithm>

#include <Eigen/QR>
#include <gtest/gtest.h>

#include "axzb/core/so3.h"
#include "axzb/model/metrics.h"
#include "axzb/model/uncertainty.h"
#include "axzb/simulation/simulator.h"
#include "axzb/solvers/internal/kronecker_system.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;
using testing::RotationErrorDeg;
using testing::TranslationError;

// Li's method the way OpenCV computes it: the dense 12n x 24 system of
// equation (10), solved by a rank-revealing QR, then sign(det M) M projected.
struct DenseLi {
  Rigid3 X, Z;
};

DenseLi SolveDense(const std::vector<PosePair>& pairs) {
  const int n = static_cast<int>(pairs.size());
  Eigen::MatrixXd C(12 * n, kKronCols - 1);
  Eigen::VectorXd b(12 * n);
  for (int i = 0; i < n; ++i) {
    const auto D = KroneckerRows(pairs[i]);
    C.middleRows<12>(12 * i) = D.rightCols<kKronCols - 1>();
    b.segment<12>(12 * i) = -D.col(kKronColB);
  }
  const Eigen::VectorXd y = C.colPivHouseholderQr().solve(b);
  auto rotation = [&](int col) {
    Eigen::Matrix3d M;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) M(r, c) = y(col - 1 + 3 * r + c);
    }
    return ProjectToSO3(M.determinant() > 0 ? M : -M);
  };
  DenseLi out;
  out.X = Rigid3(rotation(kKronColRx), y.segment<3>(kKronColTx - 1));
  out.Z = Rigid3(rotation(kKronColRz), y.segment<3>(kKronColTz - 1));
  return out;
}

// Largest difference, rotations in radians, translations relative to the
// data's scale.
double DenseDifference(const Solution<LiSummary>& r, const DenseLi& d, double scale) {
  return std::max({RotationAngle(r.X.rotation, d.X.rotation),
                   RotationAngle(r.Z.rotation, d.Z.rotation),
                   TranslationError(r.X, d.X) / scale, TranslationError(r.Z, d.Z) / scale});
}

TEST(Li, FullDoublePrecisionOnExactData) {
  for (int n : {3, 10, 1000}) {
    const Simulation sim = PaperData(n, NoiseCase::kNone, 21);
    const auto r = SolveLi(sim.problem);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), 1e-11) << n;
    EXPECT_LT(RotationErrorDeg(r.Z, sim.Z_true), 1e-11) << n;
    EXPECT_LT(TranslationError(r.X, sim.X_true), 1e-10) << n;
    EXPECT_LT(TranslationError(r.Z, sim.Z_true), 1e-10) << n;
    EXPECT_NEAR(r.summary.rotation_scale_x, 1.0, 1e-12) << n;
    EXPECT_NEAR(r.summary.rotation_scale_z, 1.0, 1e-12) << n;
  }
}

// The structured normal equations with refinement solve the same least
// squares as the dense system, in mm and in m, to the dense QR's own
// rounding (~1e-12 here; against a long-double QR the refined solve is within
// ~2e-15). Without the refinement the squared condition number shows in mm
// at n = 3, beyond the 1e-9 that agreement with OpenCV asks for.
TEST(Li, NormalEquationsMatchTheDenseLeastSquares) {
  double refined = 0.0, plain = 0.0;
  LiOptions no_refinement;
  no_refinement.refinement_steps = 0;
  for (double unit : {1.0, 1e-3}) {
    for (int seed = 1; seed <= 5; ++seed) {
      for (int n : {3, 20}) {
        Simulation sim = PaperData(n, NoiseCase::kOnBoth, seed);
        sim.problem.pairs = ScaleTranslations(sim.problem.pairs, unit);
        const double scale = CharacteristicLength(sim.problem.pairs);
        const DenseLi dense = SolveDense(sim.problem.pairs);
        const auto a = SolveLi(sim.problem);
        const auto b = SolveLi(sim.problem, no_refinement);
        ASSERT_TRUE(a.ok() && b.ok()) << a.message << b.message;
        refined = std::max(refined, DenseDifference(a, dense, scale));
        plain = std::max(plain, DenseDifference(b, dense, scale));
      }
    }
  }
  EXPECT_LT(refined, 1e-11);
  EXPECT_GT(plain, 1e-9);
}

// Li's least squares weighs translation rows as they stand: switching mm to
// m changes the answer on noisy data (the property suite checks it too), and
// the size of the change is that of the noise, not of rounding.
TEST(Li, DependsOnTheLengthUnit) {
  const Simulation mm = PaperData(10, NoiseCase::kOnBoth, 3);
  Problem m = mm.problem;
  m.pairs = ScaleTranslations(m.pairs, 1e-3);
  const auto a = SolveLi(mm.problem);
  const auto b = SolveLi(m);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_GT(RotationErrorDeg(a.X, b.X), 1e-3);
}

// With every camera at the world origin (t_A = 0) the right-hand side of
// (10) vanishes and Li's least squares has no scale.
TEST(Li, RejectsDataWithoutALengthScale) {
  const Rigid3 X = PaperX(), Z = PaperZ();
  Problem problem;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Matrix3d R_B = ExpSO3(Eigen::Vector3d(0.4 * i, 1.0 - 0.3 * i, 0.2 + 0.1 * i * i));
    const Eigen::Matrix3d R_A = Z.rotation * R_B * X.rotation.transpose();
    // t_A = 0 in R_A t_X + t_A = R_Z t_B + t_Z.
    const Eigen::Vector3d t_B = Z.rotation.transpose() * (R_A * X.translation - Z.translation);
    problem.pairs.push_back({Rigid3(R_A, Eigen::Vector3d::Zero()), Rigid3(R_B, t_B)});
  }
  const auto r = SolveLi(problem);
  EXPECT_EQ(r.status, Status::kDegenerate) << r.message;
}

// On the paper's simulation with Gaussian noise on A and B (case 4), n = 10,
// seeds 1..200: the mean paper error over the mean Cramer-Rao bound of the
// same stations is 1.8 (59 on the inverted poses A^-1, B^-1, the
// orientation li.h rejects).
TEST(Li, MeanPaperErrorIsAFewTimesTheCramerRaoBound) {
  EXPECT_LT(testing::MeanPaperErrorOverBound(
                [](const Problem& p) { return SolveLi(p); }, 10, 200),
            4.0);
}

TEST(Li, RejectsInvalidOptions) {
  LiOptions o;
  o.refinement_steps = -1;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("refinement_steps"), std::string::npos);
  const auto r = SolveLi(PaperData(5, NoiseCase::kNone).problem, o);
  EXPECT_EQ(r.status, Status::kInvalidOptions);
}

}  // namespace
}  // namespace axzb
