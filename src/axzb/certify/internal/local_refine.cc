#include "axzb/certify/internal/local_refine.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "axzb/certify/internal/reduced_cost.h"
#include "axzb/core/so3.h"
#include "axzb/numerics/vec.h"

namespace axzb::internal {
namespace {

double Cost(const Eigen::MatrixXd& Q, const std::vector<Eigen::Matrix3d>& rotations) {
  const Eigen::VectorXd r = StackRotations(rotations);
  return r.dot(Q * r);
}

}  // namespace

RotationLocalMinimum RefineRotations(const Eigen::MatrixXd& Q, const std::vector<Eigen::Matrix3d>& start,
                                     int max_iterations) {
  const int K = static_cast<int>(start.size());
  const int N = 9 * K + 1;
  RotationLocalMinimum out;
  for (const Eigen::Matrix3d& R : start) out.rotations.push_back(ProjectToSO3(R));
  out.cost = Cost(Q, out.rotations);

  Eigen::Matrix<double, 9, 3> E;  // E w = vec Hat(w)
  for (int k = 0; k < 3; ++k) E.col(k) = RowMajorVec(Hat(Eigen::Vector3d::Unit(k)));
  const double q_norm = Q.norm();
  double damping = 0.0;
  for (; out.iterations < max_iterations; ++out.iterations) {
    const Eigen::VectorXd r = StackRotations(out.rotations);
    const Eigen::VectorXd g = Q * r;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(N, 3 * K);
    for (int k = 0; k < K; ++k) {
      const Eigen::Matrix3d& R = out.rotations[k];
      for (int row = 0; row < 3; ++row) {
        // Rows 3 row .. 3 row + 2 of (R (x) I) E are sum_c R(row, c) E(3c .. 3c + 2, :).
        Eigen::Matrix3d block = Eigen::Matrix3d::Zero();
        for (int c = 0; c < 3; ++c) block += R(row, c) * E.middleRows<3>(3 * c);
        J.block<3, 3>(9 * k + 3 * row, 3 * k) = block;
      }
    }
    const Eigen::VectorXd grad = 2.0 * J.transpose() * g;
    Eigen::MatrixXd H = 2.0 * J.transpose() * Q * J;
    for (int k = 0; k < K; ++k) {
      const Eigen::Matrix3d B = RowMajorUnvec(g.segment<9>(9 * k)).transpose() * out.rotations[k];
      H.block<3, 3>(3 * k, 3 * k) +=
          (B + B.transpose()) - 2.0 * B.trace() * Eigen::Matrix3d::Identity();
    }
    H = 0.5 * (H + H.transpose());
    const Eigen::VectorXd eig =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H, Eigen::EigenvaluesOnly).eigenvalues();
    const double scale = std::max(eig.cwiseAbs().maxCoeff(), 1e-300);
    // Newton when H is positive definite, else damped to be so.
    double mu = eig(0) > 1e-10 * scale ? damping : std::max(damping, 1e-8 * scale - eig(0));
    bool moved = false;
    Eigen::VectorXd step;
    for (int attempt = 0; attempt < 60; ++attempt) {
      step = -(H + mu * Eigen::MatrixXd::Identity(3 * K, 3 * K)).ldlt().solve(grad);
      if (!step.allFinite()) break;
      std::vector<Eigen::Matrix3d> next = out.rotations;
      for (int k = 0; k < K; ++k) next[k] = ProjectToSO3(next[k] * ExpSO3(step.segment<3>(3 * k)));
      const double cost = Cost(Q, next);
      // Near the minimum f is flat to rounding (~eps ||Q|| ||r||^2); a Newton
      // step there is accepted on its size alone.
      const double flat = 64.0 * 2.2e-16 * q_norm * N;
      if (cost <= out.cost + (mu == 0.0 && step.norm() < 1e-6 ? flat : 0.0)) {
        out.rotations = next;
        out.cost = cost;
        moved = true;
        damping = mu * 0.1 < 1e-12 * scale ? 0.0 : mu * 0.1;
        break;
      }
      mu = std::max(10.0 * mu, 1e-8 * scale);
    }
    if (!moved || step.norm() < 1e-14) {
      if (moved) ++out.iterations;
      break;
    }
  }
  return out;
}

}  // namespace axzb::internal
