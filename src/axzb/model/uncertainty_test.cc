#include "axzb/model/uncertainty.h"

#include <gtest/gtest.h>

#include "axzb/core/so3.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::PaperData;

// The analytic Jacobian of e_i against central differences of right
// perturbations, at a point with non-zero residuals (large noise).
TEST(Uncertainty, PairJacobianMatchesNumericDifferentiation) {
  SimulationOptions o;
  o.num_stations = 6;
  o.rotation_sigma_deg = 5.0;
  o.translation_sigma = 5.0;
  const Simulation sim = Simulate(o);
  const Rigid3 X = sim.X_true, Z = sim.Z_true;
  for (const PosePair& pair : sim.problem.pairs) {
    const PairLinearization lin = LinearizePair(pair, X, Z);
    EXPECT_LT((lin.residual - PairError(pair, X, Z)).norm(), 1e-15);
    EXPECT_EQ(lin.noise_b_jacobian, NoiseBJacobian(pair, X, Z));
    const double h = 1e-6;
    for (int k = 0; k < 12; ++k) {
      auto at = [&](double s) {
        Rigid3 Xp = X, Zp = Z;
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        d(k % 3) = s * h;
        if (k < 3) Xp.rotation = X.rotation * ExpSO3(d);
        else if (k < 6) Xp.translation += d;
        else if (k < 9) Zp.rotation = Z.rotation * ExpSO3(d);
        else Zp.translation += d;
        return PairError(pair, Xp, Zp);
      };
      const Vector6d numeric = (at(1) - at(-1)) / (2 * h);
      EXPECT_LT((numeric - lin.jacobian.col(k)).norm(), 1e-6 * std::max(1.0, numeric.norm())) << k;
    }
  }
}

// J_B maps noise on B into the residual: e(B (+) n) ~ e(B) - J_B n.
TEST(Uncertainty, NoiseJacobianOfB) {
  const Simulation sim = PaperData(3, NoiseCase::kNone);
  const PosePair& pair = sim.problem.pairs[1];
  const Matrix6d J = NoiseBJacobian(pair, sim.X_true, sim.Z_true);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    PosePair plus = pair, minus = pair;
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d(k % 3) = h;
    if (k < 3) {
      plus.B.rotation = pair.B.rotation * ExpSO3(d);
      minus.B.rotation = pair.B.rotation * ExpSO3(-d);
    } else {
      plus.B.translation += d;
      minus.B.translation -= d;
    }
    const Vector6d numeric = -(PairError(plus, sim.X_true, sim.Z_true) -
                               PairError(minus, sim.X_true, sim.Z_true)) / (2 * h);
    EXPECT_LT((numeric - J.col(k)).norm(), 1e-6 * std::max(1.0, numeric.norm())) << k;
  }
}

// docs/paper.md section 6: on the paper's simulation, noise on A (Gaussian of the
// uniform noise's variance), the bound on the mean of the paper's metric is
// about 0.29 at n = 10, 0.13 at n = 20 and 0.06 at n = 40.
TEST(Uncertainty, CramerRaoBoundMatchesTheReferencePoints) {
  const std::pair<int, double> reference[] = {{10, 0.29}, {20, 0.13}, {40, 0.06}};
  for (const auto& [n, expected] : reference) {
    double sum = 0.0;
    const int trials = 100;
    for (int seed = 1; seed <= trials; ++seed) {
      const Simulation sim = PaperData(n, NoiseCase::kNone, seed);
      NoiseModel noise;
      noise.A = {0.5 / std::sqrt(3.0) * kRadPerDeg, 1.0 / std::sqrt(3.0)};
      const StatusOr<Uncertainty> crb = CramerRaoBound(sim.problem.pairs, sim.X_true, sim.Z_true, noise);
      ASSERT_TRUE(crb.ok()) << crb.check.message;
      sum += ExpectedPaperError(crb.value);
    }
    EXPECT_NEAR(sum / trials, expected, 0.15 * expected) << "n = " << n;
  }
}

TEST(Uncertainty, CovarianceShrinksWithMoreData) {
  NoiseModel noise;
  noise.A = {0.005, 0.5};
  noise.B = {0.005, 0.5};
  const Simulation small = PaperData(10, NoiseCase::kNone, 3), large = PaperData(40, NoiseCase::kNone, 3);
  const auto a = FirstOrderCovariance(small.problem.pairs, small.X_true, small.Z_true, noise);
  const auto b = FirstOrderCovariance(large.problem.pairs, large.X_true, large.Z_true, noise);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT(b.value.x_rotation_deg(), a.value.x_rotation_deg());
  EXPECT_LT(b.value.z_translation(), a.value.z_translation());
  EXPECT_GT(b.value.x_rotation_deg(), 0.0);
}

TEST(Uncertainty, SingularInformationIsDegenerate) {
  NoiseModel noise;
  noise.A = {0.005, 0.5};
  const std::vector<PosePair> pairs = testing::SingleAxisPairs(6);
  const auto c = FirstOrderCovariance(pairs, PaperX(), PaperZ(), noise);
  EXPECT_EQ(c.check.status, Status::kDegenerate);
}

TEST(Uncertainty, ExpectedPaperErrorWeighsRotationTwice) {
  Uncertainty u;
  u.covariance.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity();   // w_X
  u.covariance.block<3, 3>(9, 9) = 2.0 * Eigen::Matrix3d::Identity();  // v_Z
  EXPECT_DOUBLE_EQ(ExpectedPaperError(u), 2.0 * 3.0 + 6.0);
  EXPECT_NEAR(u.x_rotation_deg(), std::sqrt(3.0) * kDegPerRad, 1e-12);
  EXPECT_NEAR(u.z_translation(), std::sqrt(6.0), 1e-12);
}

}  // namespace
}  // namespace axzb
