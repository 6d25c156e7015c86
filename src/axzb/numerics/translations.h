// Least-squares translations given the rotations: equation (4) of docs/paper.md,
//     R_Ai t_X + t_Ai = R_Z t_Bi + t_Z,
// solved for (t_X, t_Z) given R_Z by minimizing
//     sum_i || R_Ai t_X - t_Z - (R_Z t_Bi - t_Ai) ||^2
// through its 6 x 6 normal equations
//     [ sum R_A^T R_A   -sum R_A^T ] [t_X]   [ sum R_A^T (R_Z t_B - t_A) ]
//     [ -sum R_A          n I      ] [t_Z] = [ -sum (R_Z t_B - t_A)      ],
// accumulated pair by pair (O(1) memory) so that R_Z may be chosen after the
// pass over the data: sum R_A^T R_Z t_B = (sum R_A (x) t_B)^T vec(R_Z)
// (row-major vec, vec.h). The one translation solve of the library: the
// closed forms and the Kronecker systems all use it.
//
// Not determined (kDegenerate, one message for every solver) when the
// normal matrix is singular: every R_Ai the same, or all relative rotations
// of A about one axis (t_X is then free along it). Judged scale-free: the
// smallest pivot of its LDLT below kSingularTranslations times the largest.
#ifndef AXZB_NUMERICS_TRANSLATIONS_H_
#define AXZB_NUMERICS_TRANSLATIONS_H_

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"

namespace axzb {

constexpr double kSingularTranslations = 1e-12;

struct Translations {
  Eigen::Vector3d t_X = Eigen::Vector3d::Zero();  // of X (camera_from_flange)
  Eigen::Vector3d t_Z = Eigen::Vector3d::Zero();  // of Z (world_from_base)
};

class TranslationNormalEquations {
 public:
  void Add(const PosePair& pair);
  StatusOr<Translations> Solve(const Eigen::Matrix3d& R_Z) const;
  // Solve(Z->rotation) written into X->translation and Z->translation.
  Check SolveInto(Rigid3* X, Rigid3* Z) const;

  // The sums, for systems that contain these equations (kronecker_system.h).
  int num_pairs() const { return n_; }
  const Eigen::Matrix3d& sum_RtR_A() const { return rat_ra_; }   // sum R_A^T R_A
  const Eigen::Matrix3d& sum_R_A() const { return ra_; }         // sum R_A
  const Eigen::Vector3d& sum_t_A() const { return ta_; }         // sum t_A
  const Eigen::Vector3d& sum_Rt_t_A() const { return rat_ta_; }  // sum R_A^T t_A
  const Eigen::Vector3d& sum_t_B() const { return tb_; }         // sum t_B
  // sum R_A (x) t_B (9 x 3): row (3 i + k), column j holds sum R_A(i, j) t_B(k).
  const Eigen::Matrix<double, 9, 3>& sum_R_A_kron_t_B() const { return ra_kron_tb_; }

 private:
  int n_ = 0;
  Eigen::Matrix3d rat_ra_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d ra_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d ta_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rat_ta_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d tb_ = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 9, 3> ra_kron_tb_ = Eigen::Matrix<double, 9, 3>::Zero();
};

// One pass over `pairs`, then Solve(R_Z).
StatusOr<Translations> SolveTranslations(const std::vector<PosePair>& pairs,
                                         const Eigen::Matrix3d& R_Z);
// The same written into X->translation and Z->translation (Z->rotation
// given): the last step of the closed forms that solve rotations first.
Check SolveTranslationsInto(const std::vector<PosePair>& pairs, Rigid3* X, Rigid3* Z);

}  // namespace axzb

#endif  // AXZB_NUMERICS_TRANSLATIONS_H_
