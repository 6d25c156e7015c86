// Step 1 of certificate.h: the translations of (C) eliminated in closed
// form. With the translations t = [t_X1; ...; t_XKx; t_Z1; ...; t_ZKz] and
// r = [vec R_1; ...; vec R_K; h] (X rotations first, then Z; row-major vec;
// h = 1), each term's residuals are linear:
//     rotation:     vec(R_A R_X - R_Z R_B) = (R_A (x) I) vec R_X - (I (x) R_B^T) vec R_Z,
//     translation:  R_A t_X - t_Z + u,  u = -(I (x) t_B^T) vec R_Z + t_A h,
// so C = r^T (Q_R + F) r + 2 t^T G r + t^T H t and, H positive definite,
//     min over t of C = r^T Q r,  Q = Q_R + F - G^T H^-1 G,  t = -H^-1 G r.
// H is singular when the motion does not determine the translations
// (numerics/translations.h, the same test and threshold: kDegenerate).
// For accuracy the translations of each Z's terms are first centred,
// t_A - c_A and t_B - c_B (weighted means): C is unchanged when t_Z takes
// up the shift, t_Z = t_Z' + c_A - R_Z c_B, which `translations` includes;
// Q's entries are then of the size of the stations' spread, not of their
// distance from the origin.
#ifndef AXZB_CERTIFY_INTERNAL_REDUCED_COST_H_
#define AXZB_CERTIFY_INTERNAL_REDUCED_COST_H_

#include <vector>

#include <Eigen/Core>

#include "axzb/certify/certificate.h"
#include "axzb/core/status.h"

namespace axzb::internal {

struct ReducedCost {
  // Q is accumulated in extended precision (long double: 64-bit mantissa on
  // x86-64) and kept so, for the bound (dual_bound.h): its precision limits
  // how small a gap can be resolved on precise data.
  using Real = long double;
  using ExtendedMatrix = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
  int num_x = 0;
  int num_z = 0;
  int num_rotations() const { return num_x + num_z; }
  int dimension() const { return 9 * num_rotations() + 1; }  // of r
  ExtendedMatrix Q_extended;     // dimension x dimension, PSD
  Eigen::MatrixXd Q;             // the same in double, for the local steps
  Eigen::MatrixXd translations;  // 3K x dimension: t = translations * r
  // Allowance for the absolute rounding error of Q_extended's entries (a
  // sum of terms of the size of Q_R, F and G^T H^-1 G, one epsilon of Real
  // each per addend).
  double rounding = 0.0;
};

// Trusts `problem` (certificate.h: CertifyChordal validates).
StatusOr<ReducedCost> ReduceTranslations(const ChordalProblem& problem);

// r of rotations (h = 1), and the rotations of r (its 3 x 3 blocks as they are).
Eigen::VectorXd StackRotations(const std::vector<Eigen::Matrix3d>& rotations);
std::vector<Eigen::Matrix3d> UnstackRotations(const Eigen::VectorXd& r, int num_rotations);

// The rigid X's and Z's of rotations with their optimal translations.
struct Unknowns {
  std::vector<Rigid3> X;
  std::vector<Rigid3> Z;
};
Unknowns WithTranslations(const ReducedCost& cost, const std::vector<Eigen::Matrix3d>& rotations);

}  // namespace axzb::internal

#endif  // AXZB_CERTIFY_INTERNAL_REDUCED_COST_H_
