#include "axzb/solvers/internal/kronecker_system.h"

#include <Eigen/Cholesky>

namespace axzb {

Eigen::Matrix<double, 12, kKronCols> KroneckerRows(const PosePair& pair) {
  const Eigen::Matrix3d& Ra = pair.A.rotation;
  const Eigen::Matrix3d& Rb = pair.B.rotation;
  const Eigen::Vector3d& ta = pair.A.translation;
  const Eigen::Vector3d& tb = pair.B.translation;
  Eigen::Matrix<double, 12, kKronCols> D = Eigen::Matrix<double, 12, kKronCols>::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < 3; ++j) {
        D(3 * i + k, kKronColRx + 3 * j + k) = Ra(i, j);   // R_A (x) I3
        D(3 * i + k, kKronColRz + 3 * i + j) = -Rb(j, k);  // -I3 (x) R_B^T
      }
      D(9 + i, kKronColRz + 3 * i + k) = tb(k);            // I3 (x) t_B^T
      D(9 + i, kKronColTx + k) = -Ra(i, k);
    }
    D(9 + i, kKronColTz + i) = 1.0;
    D(9 + i, kKronColB) = -ta(i);
  }
  return D;
}

void KroneckerNormalEquations::Add(const PosePair& pair) {
  const Eigen::Matrix3d& Ra = pair.A.rotation;
  const Eigen::Matrix3d& Rb = pair.B.rotation;
  const Eigen::Vector3d& ta = pair.A.translation;
  const Eigen::Vector3d& tb = pair.B.translation;
  ++n_;
  ta_ta_ += ta.squaredNorm();
  ta_tb_.noalias() += ta * tb.transpose();
  rat_ta_.noalias() += Ra.transpose() * ta;
  ta_ += ta;
  tb_ += tb;
  ra_ += Ra;
  rat_ra_.noalias() += Ra.transpose() * Ra;
  rb_rbt_.noalias() += Rb * Rb.transpose();
  tb_tbt_.noalias() += tb * tb.transpose();
  // (R_A^T (x) R_B^T)((i,k),(j,l)) = R_A(j,i) R_B(l,k).
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      kron_rat_rbt_.block<3, 3>(3 * i, 3 * j).noalias() += Ra(j, i) * Rb.transpose();
      kron_ra_tb_.block<3, 1>(3 * i, j).noalias() += Ra(i, j) * tb;
    }
  }
}

Eigen::Matrix<double, kKronCols, kKronCols> KroneckerNormalEquations::RotationRows() const {
  // Only vec(R_X) and vec(R_Z) appear in the rotation rows.
  Eigen::Matrix<double, kKronCols, kKronCols> M =
      Eigen::Matrix<double, kKronCols, kKronCols>::Zero();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      // (sum R_A^T R_A) (x) I3 and I3 (x) sum R_B R_B^T.
      M.block<3, 3>(kKronColRx + 3 * i, kKronColRx + 3 * j) = rat_ra_(i, j) * I;
    }
    M.block<3, 3>(kKronColRz + 3 * i, kKronColRz + 3 * i) = rb_rbt_;
  }
  M.block<9, 9>(kKronColRx, kKronColRz) = -kron_rat_rbt_;
  M.block<9, 9>(kKronColRz, kKronColRx) = -kron_rat_rbt_.transpose();
  return M;
}

Eigen::Matrix<double, kKronCols, kKronCols> KroneckerNormalEquations::TranslationRows() const {
  // Upper triangle first, mirrored at the end.
  Eigen::Matrix<double, kKronCols, kKronCols> M =
      Eigen::Matrix<double, kKronCols, kKronCols>::Zero();
  M(kKronColB, kKronColB) = ta_ta_;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) M(kKronColB, kKronColRz + 3 * i + k) = -ta_tb_(i, k);
    // I3 (x) sum t_B t_B^T and I3 (x) sum t_B.
    M.block<3, 3>(kKronColRz + 3 * i, kKronColRz + 3 * i) = tb_tbt_;
    M.block<3, 1>(kKronColRz + 3 * i, kKronColTz + i) = tb_;
  }
  M.block<1, 3>(kKronColB, kKronColTx) = rat_ta_.transpose();
  M.block<1, 3>(kKronColB, kKronColTz) = -ta_.transpose();
  M.block<9, 3>(kKronColRz, kKronColTx) = -kron_ra_tb_;
  M.block<3, 3>(kKronColTx, kKronColTx) = rat_ra_;
  M.block<3, 3>(kKronColTx, kKronColTz) = -ra_.transpose();
  M.block<3, 3>(kKronColTz, kKronColTz) = n_ * Eigen::Matrix3d::Identity();
  return M.selfadjointView<Eigen::Upper>();
}

Eigen::Matrix<double, kKronCols, kKronCols> KroneckerNormalEquations::Matrix() const {
  return RotationRows() + TranslationRows();
}

bool KroneckerNormalEquations::SolveTranslations(
    const Eigen::Matrix3d& R_Z, Eigen::Matrix<double, 6, 1>* t_xz) const {
  Eigen::Matrix<double, 6, 6> N;
  N << rat_ra_, -ra_.transpose(), -ra_, n_ * Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 9, 1> vec_rz;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) vec_rz(3 * i + k) = R_Z(i, k);
  }
  Eigen::Matrix<double, 6, 1> rhs;
  rhs.head<3>() = kron_ra_tb_.transpose() * vec_rz - rat_ta_;  // sum R_A^T (R_Z t_B - t_A)
  rhs.tail<3>() = ta_ - R_Z * tb_;                             // -sum (R_Z t_B - t_A)
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(N);
  if (ldlt.info() != Eigen::Success) return false;
  // Singular when every R_A is the same: then N has a 3-dim null space.
  const Eigen::VectorXd d = ldlt.vectorD().cwiseAbs();
  if (d.minCoeff() <= 1e-12 * d.maxCoeff()) return false;
  *t_xz = ldlt.solve(rhs);
  return true;
}

}  // namespace axzb
