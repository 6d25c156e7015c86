// `li`: the Kronecker-product method of A. Li, L. Wang, D. Wu,
// "Simultaneous robot-world and hand-eye calibration using dual-quaternions
// and Kronecker product", International Journal of the Physical Sciences
// 5(10), 1530-1536, 2010, computed as OpenCV 4.6 computes it
// (calibrateRobotWorldHandEye with CALIB_ROBOT_WORLD_HAND_EYE_LI), whose
// results it reproduces to rounding (tests/opencv_agreement_test.cc).
//
// Solves A_i X = Z B_i (problem.h) for n >= 3 pairs whose relative rotations
// are about at least two different axes.
//
// Orientation. Equation (10) (kronecker_system.h) is written for (1) as it
// stands, on our A_i and B_i:
//     R_A M_X - M_Z R_B = 0                         (9 rows)
//     M_Z t_B + t_Z - R_A t_X = t_A                 (3 rows)
// in 24 unknowns: the free 3 x 3 matrices M_X, M_Z (estimates of R_X and
// R_Z) and t_X, t_Z. That is exactly OpenCV's system when it is handed A_i
// as world2cam and B_i as base2gripper (reference/opencv_reference.h;
// OpenCV builds it for the poses it is given, and its base2world,
// gripper2cam are then our X, Z). Not on the inverted poses A_i^-1, B_i^-1,
// where OpenCV's frame names would put them: their translations -R_A^T t_A
// carry the rotation noise times |t_A|, many times worse (li_test.cc,
// docs/results.md).
//
//  1. Ordinary linear least squares over all 12n rows (Li's method; not the
//     total least squares of `kronecker-paper`). OpenCV forms the 12n x 24
//     matrix C and solves it by SVD. We accumulate the 24 x 24 normal
//     equations C^T C y = C^T b from the Kronecker structure
//     (KroneckerNormalEquations: O(n) time, O(1) memory, no 12n x 24
//     matrix), equilibrate them to unit diagonal and solve by pivoted LDLT.
//     Normal equations square the condition number of C: in mm, on three
//     stations of the paper's data, cond(C)^2 ~ 1e7 to 2e9 after
//     equilibration, so the plain solve loses digits. We follow with
//     `refinement_steps` steps of iterative refinement on the residual
//     computed from the data (corrected semi-normal equations: one more pass
//     over the pairs each, still O(1) memory), each contracting the error by
//     ~ eps cond(C)^2, which brings the result to OpenCV's SVD solve within
//     OpenCV's own rounding (tests/opencv_agreement_test.cc).
//  2. Orthonormalization as OpenCV's (numerics/orthonormalize.h): M is
//     scaled by sign(det M) and projected onto SO(3).
//  3. t_X, t_Z are the least-squares values of step 1, not re-solved with
//     the projected rotations.
//
// Units: NOT invariant, faithfully to the paper. The least squares weighs the
// 9 rotation rows (unitless) against the 3 translation rows (in the user's
// length unit) as they stand, so the same noisy data in mm and in m give
// different X, Z (in mm the translation rows dominate). On noise-free data
// the answer is exact in any unit. Use `kronecker` or `shah` for a
// unit-invariant answer.
//
// Degeneracy is an error: fewer than 3 pairs, pure translations or a single
// rotation axis (CheckObservable); a rank-deficient normal matrix; a
// rotation block with |det| < FLT_EPSILON (OpenCV's own failure test), which
// is what data without a length scale give (every t_A zero: b = 0, y = 0).
#ifndef AXZB_SOLVERS_LI_H_
#define AXZB_SOLVERS_LI_H_

#include <string>
#include <vector>

#include "axzb/core/problem.h"
#include "axzb/solvers/solution.h"

namespace axzb {

struct LiOptions {
  // Steps of iterative refinement after the normal-equations solve (step 1).
  int refinement_steps = 2;
  // Degenerate when the smallest pivot of the LDLT of the equilibrated
  // (unit-diagonal) normal matrix is below rank_tolerance times the largest:
  // C is numerically rank-deficient.
  double rank_tolerance = 1e-13;
  // Passed to CheckObservable (validate.h).
  double observability_tolerance_rad = 1e-7;

  bool IsValid(std::string* error) const;
};

struct LiSummary {
  // Smallest over largest pivot of the equilibrated normal matrix.
  double pivot_ratio = 0.0;
  // |det M|^(1/3) of the least-squares blocks before projection (1 on exact
  // data).
  double rotation_scale_x = 0.0;
  double rotation_scale_z = 0.0;
  std::vector<SummaryField> Fields() const;
};

Solution<LiSummary> SolveLi(const Problem& problem, const LiOptions& options = {});

}  // namespace axzb

#endif  // AXZB_SOLVERS_LI_H_
