#include "axzb/certify/internal/reduced_cost.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "axzb/numerics/translations.h"
#include "axzb/numerics/vec.h"

namespace axzb::internal {

namespace {

using Real = ReducedCost::Real;

// Kronecker product of 3 x 3 (or 3 x 1) blocks.
template <typename A, typename B>
ReducedCost::ExtendedMatrix Kron(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  ReducedCost::ExtendedMatrix out(a.rows() * b.rows(), a.cols() * b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      out.block(i * b.rows(), j * b.cols(), b.rows(), b.cols()) = a(i, j) * b;
    }
  }
  return out;
}

}  // namespace

StatusOr<ReducedCost> ReduceTranslations(const ChordalProblem& problem) {
  using Matrix = ReducedCost::ExtendedMatrix;
  using Matrix3 = Eigen::Matrix<Real, 3, 3>;
  using Vector3 = Eigen::Matrix<Real, 3, 1>;
  ReducedCost out;
  out.num_x = problem.num_x;
  out.num_z = problem.num_z;
  const int K = out.num_rotations();
  const int N = out.dimension();
  const int h = N - 1;
  Matrix Q_R = Matrix::Zero(N, N);
  Matrix F = Matrix::Zero(N, N);
  Matrix G = Matrix::Zero(3 * K, N);
  Matrix H = Matrix::Zero(3 * K, 3 * K);
  const Matrix3 I = Matrix3::Identity();
  // The centres c_A, c_B of each Z's terms (weighted means of t_A, t_B).
  std::vector<Vector3> c_A(problem.num_z, Vector3::Zero()), c_B = c_A;
  std::vector<Real> weight(problem.num_z, 0.0);
  for (const ChordalTerm& term : problem.terms) {
    c_A[term.z] += term.translation_weight * term.A.translation.cast<Real>();
    c_B[term.z] += term.translation_weight * term.B.translation.cast<Real>();
    weight[term.z] += term.translation_weight;
  }
  for (int k = 0; k < problem.num_z; ++k) {
    c_A[k] /= weight[k];
    c_B[k] /= weight[k];
  }
  // Per term, entry by entry (the blocks of certify's derivation: Kronecker
  // products of 3 x 3 rotations and 3-vectors, written out).
  for (const ChordalTerm& term : problem.terms) {
    const int x = term.x, z = problem.num_x + term.z;  // rotation (and translation) indices
    const Matrix3 Ra = term.A.rotation.cast<Real>();
    const Matrix3 Rb = term.B.rotation.cast<Real>();
    const Real wr = term.rotation_weight, wt = term.translation_weight;
    const Vector3 a = term.A.translation.cast<Real>() - c_A[term.z];
    const Vector3 b = term.B.translation.cast<Real>() - c_B[term.z];
    // Rotation residual (R_A (x) I) vec R_X - (I (x) R_B^T) vec R_Z: identity
    // diagonal blocks, cross block -(R_A^T (x) R_B^T).
    for (int k = 0; k < 9; ++k) {
      Q_R(9 * x + k, 9 * x + k) += wr;
      Q_R(9 * z + k, 9 * z + k) += wr;
    }
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) {
          for (int l = 0; l < 3; ++l) {
            const Real v = -wr * Ra(j, i) * Rb(l, k);
            Q_R(9 * x + 3 * i + k, 9 * z + 3 * j + l) += v;
            Q_R(9 * z + 3 * j + l, 9 * x + 3 * i + k) += v;
          }
        }
      }
    }
    // Translation residual R_A t_X - t_Z + U [vec R_Z; h] with
    // U = [-(I (x) b^T), a]: U^T U = [I (x) b b^T, -(a (x) b); ., |a|^2],
    // G = [R_A^T U; -U], H = [I, -R_A^T; -R_A, I], all times w_t.
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) {
        for (int l = 0; l < 3; ++l) F(9 * z + 3 * i + k, 9 * z + 3 * i + l) += wt * b(k) * b(l);
        const Real v = -wt * a(i) * b(k);
        F(9 * z + 3 * i + k, h) += v;
        F(h, 9 * z + 3 * i + k) += v;
        G(3 * z + i, 9 * z + 3 * i + k) += wt * b(k);
        for (int r = 0; r < 3; ++r) G(3 * x + r, 9 * z + 3 * i + k) -= wt * Ra(i, r) * b(k);
      }
    }
    F(h, h) += wt * a.squaredNorm();
    const Vector3 Rta = Ra.transpose() * a;
    for (int i = 0; i < 3; ++i) {
      G(3 * x + i, h) += wt * Rta(i);
      G(3 * z + i, h) -= wt * a(i);
      H(3 * x + i, 3 * x + i) += wt;
      H(3 * z + i, 3 * z + i) += wt;
      for (int j = 0; j < 3; ++j) {
        H(3 * x + i, 3 * z + j) -= wt * Ra(j, i);
        H(3 * z + i, 3 * x + j) -= wt * Ra(i, j);
      }
    }
  }
  const Eigen::LDLT<Matrix> ldlt(H);
  const Eigen::Matrix<Real, Eigen::Dynamic, 1> d = ldlt.vectorD().cwiseAbs();
  if (ldlt.info() != Eigen::Success || !(d.minCoeff() > kSingularTranslations * d.maxCoeff())) {
    return Check::Fail(Status::kDegenerate,
                        "certify: degenerate motion: the translations of X and Z are not "
                        "determined by the pairs");
  }
  Matrix translations = -ldlt.solve(G);
  const Matrix schur = G.transpose() * translations;  // -G^T H^-1 G
  // Back from the centred data: t_Z = t_Z' + c_A - R_Z c_B.
  for (int k = 0; k < problem.num_z; ++k) {
    const int z = problem.num_x + k;
    translations.block<3, 9>(3 * z, 9 * z) -= Kron(I, c_B[k].transpose());
    translations.block<3, 1>(3 * z, h) += c_A[k];
  }
  out.Q_extended = Q_R + F + schur;
  out.Q_extended = (out.Q_extended + out.Q_extended.transpose()) / 2;
  out.Q = out.Q_extended.cast<double>();
  out.translations = translations.cast<double>();
  if (!out.Q.allFinite() || !out.translations.allFinite()) {
    return Check::Fail(Status::kInvalidInput,
                        "certify: the cost overflows double precision (are the translations "
                        "and the noise levels in a sane unit?)");
  }
  const Real addends = static_cast<Real>(problem.terms.size() + 3 * K + N);
  out.rounding = static_cast<double>(addends * std::numeric_limits<Real>::epsilon() *
                                     (Q_R.norm() + F.norm() + schur.norm()));
  return out;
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
