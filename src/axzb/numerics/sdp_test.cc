#include "axzb/numerics/sdp.h"

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace axzb {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

SparseSymmetric Entry(int row, int col, double value) { return {{{row, col, value}}}; }

SparseSymmetric Trace(int n) {
  SparseSymmetric t;
  for (int i = 0; i < n; ++i) t.entries.push_back({i, i, 1.0});
  return t;
}

MatrixXd RandomSymmetric(int n, std::mt19937* rng) {
  std::normal_distribution<double> normal;
  MatrixXd M(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) M(i, j) = normal(*rng);
  }
  return 0.5 * (M + M.transpose());
}

double MinEigenvalue(const MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

TEST(SparseSymmetric, MatchesItsDenseMatrix) {
  SparseSymmetric A{{{0, 0, 2.0}, {0, 2, -1.5}, {1, 2, 0.5}, {1, 2, 0.25}}};
  MatrixXd dense = MatrixXd::Zero(3, 3);
  A.AddTo(1.0, &dense);
  const VectorXd x = VectorXd::LinSpaced(3, -1.0, 2.0);
  EXPECT_DOUBLE_EQ(A.QuadraticForm(x), x.dot(dense * x));
  EXPECT_TRUE(A.Apply(x).isApprox(dense * x));
  const MatrixXd V = MatrixXd::Random(3, 3);
  EXPECT_NEAR(A.Inner(V), (dense * V).trace(), 1e-14);
  EXPECT_NEAR(A.FrobeniusNorm(), dense.norm(), 1e-14);
}

// min <C, X> s.t. trace X = 1 is the smallest eigenvalue of C.
TEST(SolveSdp, SmallestEigenvalue) {
  std::mt19937 rng(3);
  for (int n : {2, 5, 12}) {
    const MatrixXd C = RandomSymmetric(n, &rng);
    SdpProblem p{C, {Trace(n)}, VectorXd::Ones(1)};
    const SdpResult r = SolveSdp(p);
    ASSERT_TRUE(r.converged) << n;
    EXPECT_NEAR(r.primal_objective, MinEigenvalue(C), 1e-8);
    EXPECT_NEAR(r.dual_objective, MinEigenvalue(C), 1e-8);
  }
}

// The Lovasz theta function of the 5-cycle, sqrt(5):
// max <J, X> s.t. trace X = 1, X_ij = 0 on the edges, X PSD.
TEST(SolveSdp, LovaszThetaOfThePentagon) {
  SdpProblem p;
  p.C = -MatrixXd::Ones(5, 5);
  p.A.push_back(Trace(5));
  for (int i = 0; i < 5; ++i) p.A.push_back(Entry(std::min(i, (i + 1) % 5), std::max(i, (i + 1) % 5), 0.5));
  p.b = VectorXd::Zero(6);
  p.b(0) = 1.0;
  const SdpResult r = SolveSdp(p);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(-r.primal_objective, std::sqrt(5.0), 1e-8);
  EXPECT_NEAR(-r.dual_objective, std::sqrt(5.0), 1e-8);
}

// The max-cut relaxation of random graphs: at convergence, X is feasible,
// C - sum y A is PSD and the objectives agree (weak duality then proves
// both optimal).
TEST(SolveSdp, MaxCutRelaxationIsPrimalDualOptimal) {
  std::mt19937 rng(11);
  for (int n : {4, 10, 20}) {
    const MatrixXd C = RandomSymmetric(n, &rng);
    SdpProblem p;
    p.C = C;
    for (int i = 0; i < n; ++i) p.A.push_back(Entry(i, i, 1.0));
    p.b = VectorXd::Ones(n);
    const SdpResult r = SolveSdp(p);
    ASSERT_TRUE(r.converged) << n;
    EXPECT_LT((r.X.diagonal() - VectorXd::Ones(n)).norm(), 1e-8);
    EXPECT_GT(MinEigenvalue(r.X), -1e-9);
    MatrixXd S = C;
    for (int i = 0; i < n; ++i) S(i, i) -= r.y(i);
    EXPECT_GT(MinEigenvalue(S), -1e-8 * C.norm());
    EXPECT_NEAR(r.primal_objective, r.dual_objective, 1e-7 * (1.0 + std::abs(r.dual_objective)));
  }
}

// From a dual-feasible start, every iterate stays dual feasible, so the
// solver may stop as soon as the dual objective reaches a target.
TEST(SolveSdp, StopsAtADualTargetFromAFeasibleStart) {
  std::mt19937 rng(5);
  const int n = 8;
  const MatrixXd C = RandomSymmetric(n, &rng);
  SdpProblem p{C, {Trace(n)}, VectorXd::Ones(1)};
  const double optimum = MinEigenvalue(C);
  SdpOptions options;
  options.dual_start = VectorXd::Constant(1, optimum - 10.0);
  options.stop_at_dual_objective = optimum - 1.0;
  const SdpResult r = SolveSdp(p, options);
  EXPECT_TRUE(r.stopped_early);
  EXPECT_GE(r.dual_objective, optimum - 1.0);
  EXPECT_LE(r.dual_objective, optimum + 1e-12);
  EXPECT_GT(MinEigenvalue(C - r.y(0) * MatrixXd::Identity(n, n)), 0.0);
}

// The primal value bounds the dual optimum from above: a caller that needs
// the dual optimum above a threshold may stop once the primal is below it.
TEST(SolveSdp, StopsWhenThePrimalShowsTheDualOptimumIsBelowAThreshold) {
  std::mt19937 rng(6);
  const int n = 8;
  const MatrixXd C = RandomSymmetric(n, &rng);
  SdpProblem p{C, {Trace(n)}, VectorXd::Ones(1)};
  SdpOptions options;
  options.stop_at_primal_objective = MinEigenvalue(C) + 0.5;
  const SdpResult r = SolveSdp(p, options);
  EXPECT_TRUE(r.stopped_early);
  EXPECT_LE(r.primal_objective, MinEigenvalue(C) + 0.5);
  EXPECT_GE(r.primal_objective, MinEigenvalue(C) - 1e-6);
}

TEST(SdpOptions, IsValid) {
  std::string error;
  EXPECT_TRUE(SdpOptions().IsValid(&error));
  SdpOptions bad;
  bad.tolerance = 0.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("tolerance"), std::string::npos);
}

}  // namespace
}  // namespace axzb
