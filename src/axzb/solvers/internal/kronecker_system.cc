#include "axzb/solvers/internal/kronecker_system.h"

#include <algorithm>

#include "axzb/numerics/vec.h"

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
  translations_.Add(pair);
  ta_ta_ += ta.squaredNorm();
  ta_tb_.noalias() += ta * tb.transpose();
  rb_rbt_.noalias() += Rb * Rb.transpose();
  tb_tbt_.noalias() += tb * tb.transpose();
  // (R_A^T (x) R_B^T)((i,k),(j,l)) = R_A(j,i) R_B(l,k).
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      kron_rat_rbt_.block<3, 3>(3 * i, 3 * j).noalias() += Ra(j, i) * Rb.transpose();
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
      M.block<3, 3>(kKronColRx + 3 * i, kKronColRx + 3 * j) = translations_.sum_RtR_A()(i, j) * I;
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
  const TranslationNormalEquations& t = translations_;
  M(kKronColB, kKronColB) = ta_ta_;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) M(kKronColB, kKronColRz + 3 * i + k) = -ta_tb_(i, k);
    // I3 (x) sum t_B t_B^T and I3 (x) sum t_B.
    M.block<3, 3>(kKronColRz + 3 * i, kKronColRz + 3 * i) = tb_tbt_;
    M.block<3, 1>(kKronColRz + 3 * i, kKronColTz + i) = t.sum_t_B();
  }
  M.block<1, 3>(kKronColB, kKronColTx) = t.sum_Rt_t_A().transpose();
  M.block<1, 3>(kKronColB, kKronColTz) = -t.sum_t_A().transpose();
  M.block<9, 3>(kKronColRz, kKronColTx) = -t.sum_R_A_kron_t_B();
  M.block<3, 3>(kKronColTx, kKronColTx) = t.sum_RtR_A();
  M.block<3, 3>(kKronColTx, kKronColTz) = -t.sum_R_A().transpose();
  M.block<3, 3>(kKronColTz, kKronColTz) = t.num_pairs() * Eigen::Matrix3d::Identity();
  return M.selfadjointView<Eigen::Upper>();
}

Eigen::Matrix<double, kKronCols, kKronCols> KroneckerNormalEquations::Matrix() const {
  return RotationRows() + TranslationRows();
}

Eigen::Matrix<double, kKronCols, 1> StackUnknowns(const Rigid3& X, const Rigid3& Z) {
  Eigen::Matrix<double, kKronCols, 1> y;
  y(kKronColB) = 1.0;
  y.segment<9>(kKronColRx) = RowMajorVec(X.rotation);
  y.segment<9>(kKronColRz) = RowMajorVec(Z.rotation);
  y.segment<3>(kKronColTx) = X.translation;
  y.segment<3>(kKronColTz) = Z.translation;
  return y;
}

RowNoise RowNoiseAt(const Eigen::Matrix<double, kKronCols, kKronCols>& rotation_rows,
                    const Eigen::Matrix<double, kKronCols, kKronCols>& translation_rows,
                    int num_pairs, const Rigid3& X, const Rigid3& Z) {
  const Eigen::Matrix<double, kKronCols, 1> y = StackUnknowns(X, Z);
  const double n = static_cast<double>(num_pairs);
  RowNoise row;
  row.rotation = std::max(0.0, y.dot(rotation_rows * y)) / (9.0 * n);
  row.translation = std::max(0.0, y.dot(translation_rows * y)) / (3.0 * n);
  return row;
}

}  // namespace axzb
