#include "axzb/solvers/shah.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "axzb/core/so3.h"
#include "axzb/model/metrics.h"
#include "axzb/model/uncertainty.h"
#include "axzb/simulation/simulator.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;
using testing::RotationErrorDeg;
using testing::TranslationError;

Eigen::Matrix3d Unvec(const Eigen::Matrix<double, 9, 1>& v) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M(r, c) = v(3 * r + c);
  }
  return M;
}

TEST(Shah, FullDoublePrecisionOnExactData) {
  for (int n : {3, 10, 1000}) {
    const Simulation sim = PaperData(n, NoiseCase::kNone, 21);
    const auto r = SolveShah(sim.problem);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_LT(RotationErrorDeg(r.X, sim.X_true), 1e-11) << n;
    EXPECT_LT(RotationErrorDeg(r.Z, sim.Z_true), 1e-11) << n;
    EXPECT_LT(TranslationError(r.X, sim.X_true), 1e-10) << n;
    EXPECT_LT(TranslationError(r.Z, sim.Z_true), 1e-10) << n;
    EXPECT_NEAR(r.summary.top_singular_value, 1.0, 1e-12) << n;
    EXPECT_LT(r.summary.second_singular_value, 0.99) << n;
  }
}

// Steps 1-2 of shah.h against a dense SVD of the explicitly formed
// K = sum R_A (x) R_B: v_1 is vec(R_X), u_1 is vec(R_Z).
TEST(Shah, RotationsAreTheOrthonormalizedTopSingularPair) {
  const Simulation sim = PaperData(12, NoiseCase::kOnBoth, 4);
  Eigen::Matrix<double, 9, 9> K = Eigen::Matrix<double, 9, 9>::Zero();
  for (const PosePair& p : sim.problem.pairs) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) K.block<3, 3>(3 * i, 3 * j) += p.A.rotation(i, j) * p.B.rotation;
    }
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, 9, 9>> svd(
      K, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d M_X = Unvec(svd.matrixV().col(0));
  const Eigen::Matrix3d M_Z = Unvec(svd.matrixU().col(0));
  const Eigen::Matrix3d R_X = ProjectToSO3(M_X.determinant() > 0 ? M_X : -M_X);
  const Eigen::Matrix3d R_Z = ProjectToSO3(M_Z.determinant() > 0 ? M_Z : -M_Z);
  const auto r = SolveShah(sim.problem);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(RotationAngle(R_X, r.X.rotation), 1e-13);
  EXPECT_LT(RotationAngle(R_Z, r.Z.rotation), 1e-13);
}

// Step 3: the translations are the least-squares solution of equation (4),
// [-R_A, I] (t_X; t_Z) = t_A - R_Z t_B. And the orientation matters: the
// same algorithm on the inverted poses (A^-1 Z = X B^-1, which returns Z as
// its X and X as its Z) gives other translations under noise.
TEST(Shah, TranslationsSolveEquationFour) {
  const Simulation sim = PaperData(15, NoiseCase::kOnBoth, 6);
  const auto r = SolveShah(sim.problem);
  ASSERT_TRUE(r.ok()) << r.message;
  const int n = static_cast<int>(sim.problem.pairs.size());
  Eigen::MatrixXd C(3 * n, 6);
  Eigen::VectorXd d(3 * n);
  Problem inverted;
  for (int i = 0; i < n; ++i) {
    const PosePair& p = sim.problem.pairs[i];
    C.block<3, 3>(3 * i, 0) = -p.A.rotation;
    C.block<3, 3>(3 * i, 3).setIdentity();
    d.segment<3>(3 * i) = p.A.translation - r.Z.rotation * p.B.translation;
    inverted.pairs.push_back({p.A.Inverse(), p.B.Inverse()});
  }
  const Eigen::VectorXd t = C.colPivHouseholderQr().solve(d);
  const double scale = CharacteristicLength(sim.problem.pairs);
  EXPECT_LT((t.head<3>() - r.X.translation).norm(), 1e-12 * scale);
  EXPECT_LT((t.tail<3>() - r.Z.translation).norm(), 1e-12 * scale);
  const auto q = SolveShah(inverted);
  ASSERT_TRUE(q.ok()) << q.message;
  EXPECT_GT(TranslationError(q.Z, r.X), 0.1);  // mm; here 2.6
}

// Relative rotations that are half turns about three perpendicular axes pass
// CheckObservable, but the rotation equations alone then have several
// solutions (R_Z -> R_Z Q for any Q of the group commutes with every R_B):
// the top singular value of K is triple.
TEST(Shah, RejectsHalfTurnsAboutThreePerpendicularAxes) {
  const Rigid3 X = PaperX(), Z = PaperZ();
  const Eigen::Matrix3d R0 = ExpSO3(Eigen::Vector3d(0.3, -0.2, 0.5));
  const Eigen::Matrix3d half_turns[4] = {
      Eigen::Matrix3d::Identity(), ExpSO3(Eigen::Vector3d(kPi, 0, 0)),
      ExpSO3(Eigen::Vector3d(0, kPi, 0)), ExpSO3(Eigen::Vector3d(0, 0, kPi))};
  Problem problem;
  for (int i = 0; i < 8; ++i) {
    const Rigid3 B(half_turns[i % 4] * R0,
                   Eigen::Vector3d(300.0 + 20 * i, -100.0 + 7 * i * i, 400.0 - 30 * i));
    problem.pairs.push_back({Z * B * X.Inverse(), B});
  }
  const auto r = SolveShah(problem);
  EXPECT_EQ(r.status, Status::kDegenerate) << r.message;
  EXPECT_NE(r.message.find("not simple"), std::string::npos) << r.message;
}

// On the paper's simulation with Gaussian noise on A and B (case 4), n = 10,
// seeds 1..200: the mean paper error over the mean Cramer-Rao bound of the
// same stations is 3.5 (18 on the inverted poses A^-1, B^-1, the
// orientation shah.h rejects).
TEST(Shah, MeanPaperErrorIsAFewTimesTheCramerRaoBound) {
  EXPECT_LT(testing::MeanPaperErrorOverBound(
                [](const Problem& p) { return SolveShah(p); }, 10, 200),
            6.0);
}

TEST(Shah, RejectsInvalidOptions) {
  ShahOptions o;
  o.min_relative_gap = -1.0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("min_relative_gap"), std::string::npos);
  const auto r = SolveShah(PaperData(5, NoiseCase::kNone).problem, o);
  EXPECT_EQ(r.status, Status::kInvalidOptions);
}

}  // namespace
}  // namespace axzb
