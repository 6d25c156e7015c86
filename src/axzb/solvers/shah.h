// `shah`: M. Shah, "Solving the robot-world/hand-eye calibration problem
// using the Kronecker product", ASME Journal of Mechanisms and Robotics 5(3),
// 031007, 2013, computed as OpenCV 4.6 computes it
// (calibrateRobotWorldHandEye with CALIB_ROBOT_WORLD_HAND_EYE_SHAH), whose
// results it reproduces to rounding (tests/opencv_agreement_test.cc).
//
// Solves A_i X = Z B_i (problem.h) for n >= 3 pairs whose relative rotations
// are about at least two different axes.
//
// Orientation. Shah's algorithm is applied to (1) as written, on our A_i and
// B_i: exactly what OpenCV computes when handed A_i as world2cam and B_i as
// base2gripper (reference/opencv_reference.h; OpenCV solves A' X' = Z' B'
// for the poses it is given, and its base2world, gripper2cam are then our
// X, Z). Not on the inverted poses A_i^-1, B_i^-1, where OpenCV's frame names
// would put them: their translations -R_A^T t_A carry the rotation noise
// times |t_A|, several times worse (shah_test.cc, docs/results.md).
//  1. Rotations. R_Z = R_A,i R_X R_B,i^T for every pair, so with row-major
//     vec (kronecker_system.h), vec(R_Z) = (R_A,i (x) R_B,i) vec(R_X), and
//         K = sum_i R_A,i (x) R_B,i    maps vec(R_X) to n vec(R_Z)
//     on exact data (OpenCV's sum kron(B', A') is the same map on
//     column-major vecs). The top singular pair of K (Shah's SVD; computed
//     from the eigenvectors of the 9 x 9 K^T K, which agrees with OpenCV's
//     SVD of K to ~1e-14) gives vec(R_X) ~ v_1 and vec(R_Z) ~ u_1 up to scale
//     and sign.
//  2. Orthonormalization, as Shah and OpenCV (numerics/orthonormalize.h):
//     each 3x3 block M is scaled by sign(det M), then projected onto SO(3).
//  3. Translations by linear least squares over equation (4) given R_Z
//     (numerics/translations.h).
// The 9 x 9 matrix K and the 6 x 6 normal equations of step 3 are
// accumulated in one pass (O(n) time, O(1) memory); no 3n x 6 matrix.
//
// Units: invariant. Step 1 sees rotations only and step 3 is linear in the
// translations, so a change of length unit scales t_X and t_Z and changes
// nothing else, to rounding.
//
// Degeneracy is an error: fewer than 3 pairs, pure translations or a single
// rotation axis (CheckObservable); a top singular value of K that is not
// simple (then u_1, v_1 are arbitrary: this happens, beyond the single-axis
// case, when the relative rotations are half turns about three perpendicular
// axes, where the rotations alone, which step 1 uses, have several
// solutions); a block with |det| < FLT_EPSILON (OpenCV's own failure test);
// a singular translation system.
#ifndef AXZB_SOLVERS_SHAH_H_
#define AXZB_SOLVERS_SHAH_H_

#include <string>
#include <vector>

#include "axzb/core/problem.h"
#include "axzb/solvers/solution.h"

namespace axzb {

struct ShahOptions {
  // Degenerate when sigma_1 - sigma_2 <= min_relative_gap * sigma_1 for the
  // two largest singular values of K: the top singular pair is not unique.
  double min_relative_gap = 1e-10;
  // Passed to CheckObservable (validate.h).
  double observability_tolerance_rad = 1e-7;

  bool IsValid(std::string* error) const;
};

struct ShahSummary {
  // The two largest singular values of K / n (1 and below 1 on exact,
  // observable data).
  double top_singular_value = 0.0;
  double second_singular_value = 0.0;
  std::vector<SummaryField> Fields() const;
};

Solution<ShahSummary> SolveShah(const Problem& problem, const ShahOptions& options = {});

}  // namespace axzb

#endif  // AXZB_SOLVERS_SHAH_H_
