// `dornaika`: the closed-form solution of Dornaika and Horaud (1998), the
// paper's baseline [8a] (docs/paper.md section 4).
//
// Paper: F. Dornaika, R. Horaud, "Simultaneous robot-world and hand-eye
// calibration", IEEE Trans. Robotics and Automation 14(4), 617-622, 1998.
// They write the same equation A X = Z B, X the hand-eye and Z the
// robot-world transform, so the letters map one to one onto A_i X = Z B_i of
// problem.h (A_i = world_from_camera, B_i = base_from_flange, X =
// camera_from_flange, Z = world_from_base).
//
// Rotations, with unit quaternions (scalar first): a_i of R_Ai, b_i of R_Bi,
// x of R_X, z of R_Z. R_A R_X = R_Z R_B is a_i x = z b_i, i.e.
// Q(a_i) x = W(b_i) z with the 4x4 matrices of left and right
// multiplication, Q(a) x = a x and W(b) z = z b:
//     Q(a) = [ a0  -a^T          ]     W(b) = [ b0  -b^T          ]
//            [ a   a0 I + [a]x   ]            [ b   b0 I - [b]x   ]
//  1. Minimize f1 = sum_i ||Q(a_i) x - W(b_i) z||^2 subject to
//     |x| = |z| = 1. Q and W are orthogonal, so f1 = 2n - 2 x^T C z with
//     C = sum_i Q(a_i)^T W(b_i) (4x4). The paper solves the Lagrangian
//     stationarity conditions as an eigenproblem (z an eigenvector of C^T C
//     for its largest eigenvalue, x = C z / |C z|); we take the same vectors
//     from the SVD of C: x and z are its left and right singular vectors of
//     the largest singular value. They are unit quaternions, so R_X and R_Z
//     are rotations to rounding: no SO(3) projection is needed.
//  2. Translations by linear least squares given R_Z (equation (4) of
//     docs/paper.md; numerics/translations.h).
// The signs of the b_i relative to the a_i must be consistent for C to be a
// sum of like terms; they are chosen from the data
// (solvers/internal/quaternions.h), which the paper does not discuss. Unlike `zhuang`, nothing is divided: rotation
// angles of pi in A_i, B_i, X or Z are fine.
//
// Minimum data: 3 pairs whose relative rotations are about at least two axes
// (CheckObservable); a largest singular value of C that is not separated
// from the second (gap below gap_tolerance) is reported as degenerate.
// Units: rotations from rotations alone and translations from a linear
// system, so the answer is independent of the length unit.
#ifndef AXZB_SOLVERS_DORNAIKA_H_
#define AXZB_SOLVERS_DORNAIKA_H_

#include <string>
#include <vector>

#include "axzb/core/problem.h"
#include "axzb/solvers/solution.h"

namespace axzb {

struct DornaikaOptions {
  // Degenerate when sigma_1(C) - sigma_2(C) < gap_tolerance * sigma_1(C):
  // the rotation equations then have more than one solution. On exact data
  // sigma_1 = n.
  double gap_tolerance = 1e-12;
  // Passed to CheckObservable (validate.h).
  double observability_tolerance_rad = 1e-7;

  bool IsValid(std::string* error) const;
};

struct DornaikaSummary {
  // The two largest singular values of C / n (1 and < 1 on exact data).
  double largest_singular_value = 0.0;
  double second_singular_value = 0.0;
  std::vector<SummaryField> Fields() const;
};

Solution<DornaikaSummary> SolveDornaika(const Problem& problem,
                                        const DornaikaOptions& options = {});

}  // namespace axzb

#endif  // AXZB_SOLVERS_DORNAIKA_H_
