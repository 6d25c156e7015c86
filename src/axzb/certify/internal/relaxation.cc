#include "axzb/certify/internal/relaxation.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "axzb/certify/internal/rotation_constraints.h"
#include "axzb/core/so3.h"

namespace axzb::internal {

Relaxation SolveRelaxation(const ReducedCost& cost, const std::vector<SparseSymmetric>& constraints,
                           const CertifyOptions& options) {
  const int K = cost.num_rotations();
  const int N = cost.dimension();
  const int m = static_cast<int>(constraints.size());
  SdpProblem sdp;
  sdp.C = cost.Q;
  sdp.A = constraints;
  sdp.b = Eigen::VectorXd::Zero(m);
  sdp.b(m - 1) = 1.0;

  const double alpha = 1e-2 * cost.Q.norm() / N + 1e-300;
  SdpOptions sdp_options;
  sdp_options.max_iterations = options.sdp_iterations;
  sdp_options.tolerance = options.sdp_tolerance;
  sdp_options.dual_start = Eigen::VectorXd::Zero(m);
  for (int k = 0; k < K; ++k) {
    // The diagonal column constraints c_j . c_j - h^2 are 0, 3 and 5 of each rotation.
    for (int c : {0, 3, 5}) sdp_options.dual_start(kConstraintsPerRotation * k + c) = -alpha;
  }
  sdp_options.dual_start(m - 1) = -3.0 * K * alpha - alpha;
  const SdpResult result = SolveSdp(sdp, sdp_options);

  Relaxation out;
  out.iterations = result.iterations;
  out.converged = result.converged;
  out.bound = BoundFromMultipliers(cost, constraints, result.y);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (result.X + result.X.transpose()));
  const double top = eig.eigenvalues()(N - 1);
  out.second_eigenvalue_ratio = top > 0.0 ? eig.eigenvalues()(N - 2) / top : 1.0;
  Eigen::VectorXd v = eig.eigenvectors().col(N - 1);
  // Scaled to h = 1; a vector with no h component carries no rotations: the
  // last column of Y (the first moments) then stands in for it.
  if (std::abs(v(N - 1)) > 1e-8) {
    v /= v(N - 1);
  } else {
    v = result.X.col(N - 1) / std::max(result.X(N - 1, N - 1), 1e-300);
  }
  for (const Eigen::Matrix3d& block : UnstackRotations(v, K)) {
    out.rounded.push_back(block.allFinite() ? ProjectToSO3(block) : Eigen::Matrix3d::Identity());
  }
  return out;
}

}  // namespace axzb::internal
