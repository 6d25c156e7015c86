// The linear system of equation (10) of the paper, shared by `kronecker`,
// `kronecker-paper`, `li` and `mpso`.
//
// With the row-major vec of numerics/vec.h, applied to R_A R_X = R_Z R_B and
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
#include "axzb/core/rigid3.h"
#include "axzb/model/noise.h"
#include "axzb/numerics/translations.h"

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
// can be applied afterwards; the translation rows hold the normal equations
// of the translation solve (numerics/translations.h), so one pass over the
// data suffices for both.
class KroneckerNormalEquations {
 public:
  void Add(const PosePair& pair);
  int num_pairs() const { return translations_.num_pairs(); }

  // The symmetric 25 x 25 matrix D^T D = RotationRows() + TranslationRows().
  Eigen::Matrix<double, kKronCols, kKronCols> Matrix() const;
  // The contributions of the rotation rows and of the translation rows.
  Eigen::Matrix<double, kKronCols, kKronCols> RotationRows() const;
  Eigen::Matrix<double, kKronCols, kKronCols> TranslationRows() const;

  // Least-squares translations given R_Z (numerics/translations.h).
  const TranslationNormalEquations& translations() const { return translations_; }

 private:
  TranslationNormalEquations translations_;
  double ta_ta_ = 0.0;                                          // sum t_A . t_A
  Eigen::Matrix3d ta_tb_ = Eigen::Matrix3d::Zero();             // sum t_A t_B^T
  Eigen::Matrix3d rb_rbt_ = Eigen::Matrix3d::Zero();            // sum R_B R_B^T
  Eigen::Matrix3d tb_tbt_ = Eigen::Matrix3d::Zero();            // sum t_B t_B^T
  Eigen::Matrix<double, 9, 9> kron_rat_rbt_ =
      Eigen::Matrix<double, 9, 9>::Zero();                      // sum R_A^T (x) R_B^T
};

// y = [1; vec R_X; vec R_Z; t_X; t_Z] of (X, Z) in the column layout above.
Eigen::Matrix<double, kKronCols, 1> StackUnknowns(const Rigid3& X, const Rigid3& Z);

// The rows' own noise estimate at (X, Z) (model/noise.h): the mean squared
// residual per entry of the n pairs' rotation rows, y^T RotationRows() y /
// (9 n), and of their translation rows, y^T TranslationRows() y / (3 n),
// y = StackUnknowns(X, Z), from the accumulated normal matrices in O(1).
RowNoise RowNoiseAt(const Eigen::Matrix<double, kKronCols, kKronCols>& rotation_rows,
                    const Eigen::Matrix<double, kKronCols, kKronCols>& translation_rows,
                    int num_pairs, const Rigid3& X, const Rigid3& Z);

}  // namespace axzb

#endif  // AXZB_SOLVERS_INTERNAL_KRONECKER_SYSTEM_H_
