#include "axzb/certify/internal/dual_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

namespace axzb::internal {
namespace {

Eigen::MatrixXd Combination(const std::vector<SparseSymmetric>& constraints, const Eigen::VectorXd& lambda,
                            int n) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
  for (size_t c = 0; c < constraints.size(); ++c) constraints[c].AddTo(lambda(c), &S);
  return S;
}

// The upper triangle of a dense symmetric matrix as entries.
SparseSymmetric Entries(const Eigen::MatrixXd& M) {
  SparseSymmetric out;
  for (int j = 0; j < M.cols(); ++j) {
    for (int i = 0; i <= j; ++i) {
      if (M(i, j) != 0.0) out.entries.push_back({i, j, M(i, j)});
    }
  }
  return out;
}

}  // namespace

bool WithinGap(double objective, double lower_bound, double relative_gap) {
  return objective - lower_bound <= relative_gap * std::max(1.0, std::abs(objective));
}

DualBound BoundFromMultipliers(const ReducedCost& cost, const std::vector<SparseSymmetric>& constraints,
                               const Eigen::VectorXd& multipliers) {
  using Real = ReducedCost::Real;
  const Real eps = std::numeric_limits<Real>::epsilon();
  const int N = cost.dimension();
  const Real norm_r2 = 3.0L * cost.num_rotations() + 1.0L;
  ReducedCost::ExtendedMatrix S = cost.Q_extended;
  Real weighted = 0.0;
  for (size_t c = 0; c < constraints.size(); ++c) {
    const Real lambda = multipliers(c);
    for (const SymmetricEntry& e : constraints[c].entries) {
      S(e.row, e.col) -= lambda * e.value;
      if (e.row != e.col) S(e.col, e.row) -= lambda * e.value;
    }
    weighted += std::abs(lambda) * constraints[c].FrobeniusNorm();
  }
  const Eigen::Matrix<Real, Eigen::Dynamic, 1> eig =
      Eigen::SelfAdjointEigenSolver<ReducedCost::ExtendedMatrix>(S, Eigen::EigenvaluesOnly).eigenvalues();
  const Real allowance = cost.rounding + 2 * eps * (cost.Q_extended.norm() + weighted) +
                         4 * N * eps * eig.cwiseAbs().maxCoeff();
  DualBound out;
  out.min_eigenvalue = static_cast<double>(eig(0));
  out.multiplier_h = multipliers(multipliers.size() - 1);
  out.lower_bound =
      static_cast<double>(out.multiplier_h + norm_r2 * (std::min<Real>(0.0, eig(0)) - allowance));
  if (!std::isfinite(out.lower_bound)) out.lower_bound = -std::numeric_limits<double>::infinity();
  return out;
}

FastCertificate CertifyLocalMinimum(const ReducedCost& cost,
                                    const std::vector<SparseSymmetric>& constraints,
                                    const std::vector<Eigen::Matrix3d>& rotations, double objective,
                                    const CertifyOptions& options) {
  const int N = cost.dimension();
  const int m = static_cast<int>(constraints.size());
  const Eigen::VectorXd r = StackRotations(rotations);
  Eigen::MatrixXd L(N, m);
  for (int c = 0; c < m; ++c) L.col(c) = constraints[c].Apply(r);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(L, Eigen::ComputeThinU | Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  int rank = 0;
  while (rank < sv.size() && sv(rank) > 1e-10 * sv(0)) ++rank;
  const Eigen::VectorXd Qr = cost.Q * r;
  const Eigen::VectorXd lambda0 = svd.matrixV().leftCols(rank) *
                                  (sv.head(rank).cwiseInverse().asDiagonal() *
                                   (svd.matrixU().leftCols(rank).transpose() * Qr));
  FastCertificate out;
  out.bound = BoundFromMultipliers(cost, constraints, lambda0);
  const int p = m - rank;
  if (!options.optimize_multipliers || p == 0 ||
      WithinGap(objective, out.bound.lower_bound, 0.5 * options.relative_gap)) {
    return out;
  }

  // P: an orthonormal basis of the complement of r.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(r);
  const Eigen::MatrixXd P =
      (qr.householderQ() * Eigen::MatrixXd::Identity(N, N)).rightCols(N - 1);
  const Eigen::MatrixXd S0 = cost.Q - Combination(constraints, lambda0, N);
  const Eigen::MatrixXd null_space = svd.matrixV().rightCols(p);
  SdpProblem sdp;
  sdp.C = P.transpose() * S0 * P;
  sdp.C = 0.5 * (sdp.C + sdp.C.transpose());
  for (int i = 0; i < p; ++i) {
    const Eigen::MatrixXd D = P.transpose() * Combination(constraints, null_space.col(i), N) * P;
    sdp.A.push_back(Entries(0.5 * (D + D.transpose())));  // C - mu_i A_i = S0 - mu_i D_i
  }
  SparseSymmetric identity;
  for (int i = 0; i < N - 1; ++i) identity.entries.push_back({i, i, 1.0});
  sdp.A.push_back(identity);
  sdp.b = Eigen::VectorXd::Zero(p + 1);
  sdp.b(p) = 1.0;

  const double c_min =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sdp.C, Eigen::EigenvaluesOnly).eigenvalues()(0);
  const Eigen::VectorXd r_unit = r.normalized();
  const double b2 = (P.transpose() * (S0 * r_unit)).squaredNorm();
  const double slack = 0.25 * options.relative_gap * std::max(1.0, std::abs(objective)) /
                       (3.0 * cost.num_rotations() + 1.0);
  SdpOptions sdp_options;
  sdp_options.max_iterations = options.sdp_iterations;
  sdp_options.tolerance = options.sdp_tolerance;
  sdp_options.dual_start = Eigen::VectorXd::Zero(p + 1);
  sdp_options.dual_start(p) = c_min - 1e-3 * sdp.C.norm() - 1e-300;
  sdp_options.stop_at_dual_objective =
      std::max(4.0 * b2 / slack, 1e-9 * sdp.C.norm());
  // The primal value bounds max t from above: below -slack no member of the
  // family certifies, and the slow path takes over.
  sdp_options.stop_at_primal_objective = -slack;
  const SdpResult result = SolveSdp(sdp, sdp_options);
  out.sdp_iterations = std::max(1, result.iterations);
  const DualBound optimized =
      BoundFromMultipliers(cost, constraints, lambda0 + null_space * result.y.head(p));
  if (optimized.lower_bound > out.bound.lower_bound) out.bound = optimized;
  return out;
}

}  // namespace axzb::internal
