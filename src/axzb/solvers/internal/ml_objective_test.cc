#include "axzb/solvers/internal/ml_objective.h"

#include <gtest/gtest.h>

#include "axzb/core/so3.h"
#include "test_util.h"

namespace axzb::internal {
namespace {

using testing::PaperData;
using testing::RotationErrorDeg;
using testing::TranslationError;

Rigid3 Retracted(const Rigid3& T, const Vector6d& d) {
  return Rigid3(T.rotation * ExpSO3(d.head<3>()), T.translation + d.tail<3>());
}

// The tie's derivatives against central differences of its deviation, for
// right perturbations of the member and of the centre.
TEST(MlTie, DerivativesMatchNumericDifferentiation) {
  MlUnknowns u;
  u.X = {Rigid3(ExpSO3(Eigen::Vector3d(0.3, -0.2, 0.5)), Eigen::Vector3d(0.1, 0.2, -0.3)),
         Rigid3(ExpSO3(Eigen::Vector3d(0.5, 0.1, 0.2)), Eigen::Vector3d(0.15, 0.1, -0.2))};
  const MlTie tie{true, 0, 1, {0.01, 0.001}};
  const MlTieLinearization lin = LinearizeTie(tie, u);
  EXPECT_NEAR((lin.deviation.tail<3>() - (u.X[1].translation - u.X[0].translation)).norm(), 0.0, 1e-15);
  const double h = 1e-6;
  for (int which = 0; which < 2; ++which) {
    Matrix6d numeric;
    for (int j = 0; j < 6; ++j) {
      Vector6d step = Vector6d::Zero();
      step(j) = h;
      MlUnknowns plus = u, minus = u;
      plus.X[which] = Retracted(u.X[which], step);
      minus.X[which] = Retracted(u.X[which], -step);
      numeric.col(j) = (LinearizeTie(tie, plus).deviation - LinearizeTie(tie, minus).deviation) / (2 * h);
    }
    const Matrix6d& analytic = which == 0 ? lin.d_center : lin.d_member;
    EXPECT_LT((numeric - analytic).norm(), 1e-7) << "unknown " << which << "\n" << numeric << "\n" << analytic;
  }
}

// Two groups of measurements of one cell, each with its own X and Z (X_1,
// Z_1 and X_2, Z_2) tied to centres X_0, Z_0: tight ties give the strict
// joint fit, loose ties each group's fit alone.
TEST(MlTie, TightTiesGiveTheStrictFitAndLooseTiesEachGroupAlone) {
  const Simulation sim = PaperData(24, NoiseCase::kOnA, 3);
  const NoiseModel noise = *sim.problem.noise;
  std::vector<MlTerm> strict = TermsOf(sim.problem.pairs, noise);
  std::vector<MlTerm> tied = strict;
  for (size_t m = 0; m < tied.size(); ++m) tied[m].x = tied[m].z = 1 + static_cast<int>(m % 2);
  MlUnknowns start;
  start.X = {sim.X_true};
  start.Z = {sim.Z_true};
  const MlMinimization joint = MinimizeMlObjective(strict, MlRho(), StartState(strict, start), 100);
  ASSERT_TRUE(joint.converged);
  MlUnknowns three;
  three.X.assign(3, sim.X_true);
  three.Z.assign(3, sim.Z_true);
  // Spreads in units of the noise of A.
  const auto ties = [&noise](double scale) {
    std::vector<MlTie> out;
    for (bool x_side : {true, false}) {
      for (int member : {1, 2}) {
        out.push_back({x_side, 0, member, {scale * noise.A.rotation_rad, scale * noise.A.translation}});
      }
    }
    return out;
  };
  const MlMinimization tight = MinimizeMlObjective(tied, MlRho(), StartState(tied, three), 100, ties(1e-3));
  ASSERT_TRUE(tight.converged);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(RotationErrorDeg(tight.state.unknowns.X[k], joint.state.unknowns.X[0]),
              1e-4 * noise.A.rotation_rad * kDegPerRad);
    EXPECT_LT(TranslationError(tight.state.unknowns.Z[k], joint.state.unknowns.Z[0]), 1e-4 * noise.A.translation);
  }
  const MlMinimization loose = MinimizeMlObjective(tied, MlRho(), StartState(tied, three), 100, ties(1e3));
  ASSERT_TRUE(loose.converged);
  for (int group : {1, 2}) {
    std::vector<MlTerm> alone;
    for (size_t m = 0; m < strict.size(); ++m) {
      if (1 + static_cast<int>(m % 2) == group) alone.push_back(strict[m]);
    }
    const MlMinimization own = MinimizeMlObjective(alone, MlRho(), StartState(alone, start), 100);
    ASSERT_TRUE(own.converged);
    EXPECT_LT(RotationErrorDeg(loose.state.unknowns.X[group], own.state.unknowns.X[0]),
              1e-4 * noise.A.rotation_rad * kDegPerRad);
    EXPECT_LT(TranslationError(loose.state.unknowns.Z[group], own.state.unknowns.Z[0]), 1e-4 * noise.A.translation);
    // The groups alone differ by far more than that: the test can tell.
    EXPECT_GT(RotationErrorDeg(own.state.unknowns.X[0], joint.state.unknowns.X[0]),
              1e-2 * noise.A.rotation_rad * kDegPerRad);
  }
  // The centres carry the ties' information only.
  const Eigen::MatrixXd F = MlInformation(tied, loose.state, ties(1e3));
  EXPECT_GT(F(0, 0), 0.0);
  EXPECT_LT(F(0, 0), 1e-3 * F(6, 6));
}

}  // namespace
}  // namespace axzb::internal
