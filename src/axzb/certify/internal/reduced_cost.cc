#include "axzb/certify/internal/reduced_cost.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "axzb/numerics/translations.h"
#include "axzb/numerics/vec.h"

namespace axzb::internal {

namespace {

// Kronecker product of 3 x 3 (or 3 x 1) blocks.
template <typename A, typename B>
Eigen::MatrixXd Kron(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  Eigen::MatrixXd out(a.rows() * b.rows(), a.cols() * b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      out.block(i * b.rows(), j * b.cols(), b.rows(), b.cols()) = a(i, j) * b;
    }
  }
  return out;
}

}  // namespace

StatusOr<ReducedCost> ReduceTranslations(const ChordalProblem& problem) {
  ReducedCost out;
  out.num_x = problem.num_x;
  out.num_z = problem.num_z;
  const int K = out.num_rotations();
  const int N = out.dimension();
  const int h = N - 1;
  Eigen::MatrixXd Q_R = Eigen::MatrixXd::Zero(N, N);
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(N, N);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(3 * K, N);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3 * K, 3 * K);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  for (const ChordalTerm& term : problem.terms) {
    const int x = term.x, z = problem.num_x + term.z;  // rotation (and translation) indices
    const Eigen::Matrix3d& Ra = term.A.rotation;
    const Eigen::Matrix3d& Rb = term.B.rotation;
    const double wr = term.rotation_weight, wt = term.translation_weight;
    // Rotation residual: its normal matrix has identity diagonal blocks.
    Q_R.block<9, 9>(9 * x, 9 * x).diagonal().array() += wr;
    Q_R.block<9, 9>(9 * z, 9 * z).diagonal().array() += wr;
    const Eigen::MatrixXd cross = -wr * Kron(Ra.transpose(), Rb.transpose());
    Q_R.block<9, 9>(9 * x, 9 * z) += cross;
    Q_R.block<9, 9>(9 * z, 9 * x) += cross.transpose();
    // Translation residual R_A t_X - t_Z + U [vec R_Z; h].
    Eigen::Matrix<double, 3, 10> U;
    U.leftCols<9>() = -Kron(I, term.B.translation.transpose());
    U.col(9) = term.A.translation;
    const Eigen::Matrix<double, 10, 10> UtU = wt * U.transpose() * U;
    F.block<9, 9>(9 * z, 9 * z) += UtU.topLeftCorner<9, 9>();
    F.block<9, 1>(9 * z, h) += UtU.topRightCorner<9, 1>();
    F.block<1, 9>(h, 9 * z) += UtU.bottomLeftCorner<1, 9>();
    F(h, h) += UtU(9, 9);
    const Eigen::Matrix<double, 3, 10> RtU = wt * Ra.transpose() * U;
    G.block<3, 9>(3 * x, 9 * z) += RtU.leftCols<9>();
    G.block<3, 1>(3 * x, h) += RtU.col(9);
    G.block<3, 9>(3 * z, 9 * z) -= wt * U.leftCols<9>();
    G.block<3, 1>(3 * z, h) -= wt * U.col(9);
    H.block<3, 3>(3 * x, 3 * x) += wt * I;
    H.block<3, 3>(3 * z, 3 * z) += wt * I;
    H.block<3, 3>(3 * x, 3 * z) -= wt * Ra.transpose();
    H.block<3, 3>(3 * z, 3 * x) -= wt * Ra;
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
  const Eigen::VectorXd d = ldlt.vectorD().cwiseAbs();
  if (ldlt.info() != Eigen::Success || !(d.minCoeff() > kSingularTranslations * d.maxCoeff())) {
    return {Check::Fail(Status::kDegenerate,
                        "certify: degenerate motion: the translations of X and Z are not "
                        "determined by the pairs"),
            {}};
  }
  out.translations = -ldlt.solve(G);
  const Eigen::MatrixXd schur = G.transpose() * out.translations;  // -G^T H^-1 G
  out.Q = Q_R + F + schur;
  out.Q = 0.5 * (out.Q + out.Q.transpose());
  if (!out.Q.allFinite() || !out.translations.allFinite()) {
    return {Check::Fail(Status::kInvalidInput,
                        "certify: the cost overflows double precision (are the translations "
                        "and the noise levels in a sane unit?)"),
            {}};
  }
  const double addends = static_cast<double>(problem.terms.size() + 3 * K + N);
  out.rounding = addends * std::numeric_limits<double>::epsilon() *
                 (Q_R.norm() + F.norm() + schur.norm());
  return {Check::Ok(), out};
}

Eigen::VectorXd StackRotations(const std::vector<Eigen::Matrix3d>& rotations) {
  const int K = static_cast<int>(rotations.size());
  Eigen::VectorXd r(9 * K + 1);
  for (int k = 0; k < K; ++k) r.segment<9>(9 * k) = RowMajorVec(rotations[k]);
  r(9 * K) = 1.0;
  return r;
}

std::vector<Eigen::Matrix3d> UnstackRotations(const Eigen::VectorXd& r, int num_rotations) {
  std::vector<Eigen::Matrix3d> rotations(num_rotations);
  for (int k = 0; k < num_rotations; ++k) rotations[k] = RowMajorUnvec(r.segment<9>(9 * k));
  return rotations;
}

Unknowns WithTranslations(const ReducedCost& cost, const std::vector<Eigen::Matrix3d>& rotations) {
  const Eigen::VectorXd t = cost.translations * StackRotations(rotations);
  Unknowns out;
  for (int k = 0; k < cost.num_rotations(); ++k) {
    const Rigid3 pose(rotations[k], t.segment<3>(3 * k));
    (k < cost.num_x ? out.X : out.Z).push_back(pose);
  }
  return out;
}

}  // namespace axzb::internal
