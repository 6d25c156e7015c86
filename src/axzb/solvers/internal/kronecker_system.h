// The linear system of equation (10) of the paper, shared by `kronecker` and
// `kronecker-paper`.
//
// Row-major vectorization vec(M) = [m11, m12, m13, m21, ...]^T, with
// vec(A B C) = (A (x) C^T) vec(B). Applied to R_A R_X = R_Z R_B and
// R_A t_X + t_A = R_Z t_B + t_Z, one pair gives 12 equations in the 24
// unknowns y = [vec(R_X); vec(R_Z); t_X; t_Z]:
//
//   [ R_A (x) I3   -I3 (x) R_B^T   0     0  ] y = [ 0   ]           (10)
//   [ 0             I3 (x) t_B^T  -R_A   I3 ]     [ t_A ]
//
// Stacked over the pairs, C y = b. Total least squares takes the right
// singular vector v of D = [-b, C] for its smallest singular value and
// y = v[1..24] / v[0]                                                  (11)
#ifndef AXZB_SOLVERS_INTERNAL_KRONECKER_SYSTEM_H_
#define AXZB_SOLVERS_INTERNAL_KRONECKER_SYSTEM_H_

#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"

namespace axzb {

// Column layout of D = [-b, C].
constexpr int kKronColB = 0;
constexpr int kKronColRx = 1;   // vec(R_X), 9 columns
constexpr int kKronColRz = 10;  // vec(R_Z), 9 columns
constexpr int kKronColTx = 19;  // t_X, 3 columns
constexpr int kKronColTz = 22;  // t_Z, 3 columns
constexpr int kKronCols = 25;

// The 12 rows of D = [-b, C] for one pair.
Eigen::Matrix<double, 12, kKronCols> KroneckerRows(const PosePair& pair);

// D^T D = sum_i D_i^T D_i, accumulated block by block from the Kronecker
// structure (about 200 multiply-adds a pair, O(1) memory), instead of
// forming the 12n x 25 matrix. The rotation rows (top 9) and translation
// rows (bottom 3) are kept apart, so that any relative weighting of the two
// can be applied afterwards; and what the translation re-solve needs is kept
// too, so that one pass over the data suffices.
class KroneckerNormalEquations {
 public:
  void Add(const PosePair& pair);
  int num_pairs() const { return n_; }

  // The symmetric 25 x 25 matrix D^T D = RotationRows() + TranslationRows().
  Eigen::Matrix<double, kKronCols, kKronCols> Matrix() const;
  // The contributions of the rotation rows and of the translation rows.
  Eigen::Matrix<double, kKronCols, kKronCols> RotationRows() const;
  Eigen::Matrix<double, kKronCols, kKronCols> TranslationRows() const;

  // Least-squares translations given rotations: minimizes
  // sum_i ||R_A t_X - t_Z - (R_Z t_B - t_A)||^2 over (t_X, t_Z), returned
  // stacked. Returns false when the 6x6 normal matrix is singular (all R_A
  // equal).
  bool SolveTranslations(const Eigen::Matrix3d& R_Z,
                         Eigen::Matrix<double, 6, 1>* t_xz) const;

 private:
  int n_ = 0;
  double ta_ta_ = 0.0;                                          // sum t_A . t_A
  Eigen::Matrix3d ta_tb_ = Eigen::Matrix3d::Zero();             // sum t_A t_B^T
  Eigen::Vector3d rat_ta_ = Eigen::Vector3d::Zero();            // sum R_A^T t_A
  Eigen::Vector3d ta_ = Eigen::Vector3d::Zero();                // sum t_A
  Eigen::Vector3d tb_ = Eigen::Vector3d::Zero();                // sum t_B
  Eigen::Matrix3d ra_ = Eigen::Matrix3d::Zero();                // sum R_A
  Eigen::Matrix3d rat_ra_ = Eigen::Matrix3d::Zero();            // sum R_A^T R_A
  Eigen::Matrix3d rb_rbt_ = Eigen::Matrix3d::Zero();            // sum R_B R_B^T
  Eigen::Matrix3d tb_tbt_ = Eigen::Matrix3d::Zero();            // sum t_B t_B^T
  Eigen::Matrix<double, 9, 9> kron_rat_rbt_ =
      Eigen::Matrix<double, 9, 9>::Zero();                      // sum R_A^T (x) R_B^T
  Eigen::Matrix<double, 9, 3> kron_ra_tb_ =
      Eigen::Matrix<double, 9, 3>::Zero();                      // sum R_A (x) t_B
};

}  // namespace axzb

#endif  // AXZB_SOLVERS_INTERNAL_KRONECKER_SYSTEM_H_
