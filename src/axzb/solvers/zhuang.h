// `zhuang`: the quaternion method of Zhuang, Roth and Sudhakar (1994),
// the paper's baseline [7] (docs/paper.md section 4).
//
// Paper: H. Zhuang, Z. S. Roth, R. Sudhakar, "Simultaneous robot/world and
// tool/flange calibration by solving homogeneous transformation equations of
// the form AX = YB", IEEE Trans. Robotics and Automation 10(4), 549-554, 1994.
//
// Their A X = Y B is our A_i X = Z B_i (problem.h) term by term: their A_i
// (the tool pose in the world frame; the tool is our camera) is our
// A_i = world_from_camera, their B_i (flange pose in the robot base frame)
// our B_i = base_from_flange, their X (tool/flange) our X =
// camera_from_flange, and their Y (robot/world) our Z = world_from_base.
//
// Rotations, with unit quaternions (Hamilton, scalar first): a_i of R_Ai,
// b_i of R_Bi, x of R_X, y of R_Z. R_A R_X = R_Z R_B (equation (3) of
// docs/paper.md) is a_i x = y b_i. Its scalar part gives
//     x0 = (a_i . x_v + y0 b0_i - b_i . y_v) / a0_i,                    (Z1)
// and substituted into the vector part, 3 linear equations in the 6
// unknowns w = (x_v, y_v) / y0:
//     [ a0 I + [a]x + a a^T / a0 ,  -b0 I + [b]x - a b^T / a0 ] w
//         = b - (b0 / a0) a                                             (Z2)
// ([v]x the cross-product matrix; a, b the vector parts of a_i, b_i).
//  1. (Z2) stacked over the pairs is solved by linear least squares
//     (Householder QR).
//  2. y0 = (1 + |w_y|^2)^(-1/2), y_v = y0 w_y, x_v = y0 w_x, and x0 the
//     least-squares solution of (Z1) over all pairs; x is then normalized
//     (on noisy data |(x0, x_v)| is not exactly 1). Taking |x0| from
//     sqrt(1 - |x_v|^2) instead fails when X is near a half-turn, as in the
//     paper's simulation (x0 = 0.03): noise pushes |x_v| above 1 and x0 to 0,
//     a 4.6 degree error. x and y are unit quaternions, so R_X and R_Z are
//     rotations to rounding: no SO(3) projection is needed.
//  3. Translations by linear least squares given R_Z (equation (4) of
//     docs/paper.md; numerics/translations.h).
//
// The published singularity: (Z1) and (Z2) divide by a0_i = cos(theta_i / 2),
// so a pair whose A_i has rotation angle theta_i = pi is rejected with
// kDegenerate naming the pair (within angle_pi_tolerance_rad; near pi the
// pair's equations are scaled by ~1 / a0_i and its noise amplified alike).
// The method equally divides by y0: a Z whose rotation angle is pi is
// rejected too (then use `dornaika` or `kronecker`). The paper's own data
// come close: its Z is a 177.4 degree rotation (y0 = 0.02).
// On noisy data the division is the method's weakness: the least squares
// weighs pair i by 1 / a0_i^2 and the pairs nearest a half-turn, whose a0_i
// is itself noisy, dominate; the smallest a0_i shrinks as pairs are added,
// so the error does not fall with n (docs/results.md, "The paper's
// experiment"). Kept as published, for the paper's comparison.
//
// Signs: a_i x = y b_i holds only for one sign of each b_i relative to a_i,
// which the paper does not discuss; they are chosen from the data
// (solvers/internal/quaternions.h).
//
// Minimum data: 3 pairs whose relative rotations are about at least two axes
// (CheckObservable). Units: rotations come from rotations alone and the
// translations from a linear system, so the answer is independent of the
// length unit (mm to m changes t_X, t_Z by exactly 1/1000).
#ifndef AXZB_SOLVERS_ZHUANG_H_
#define AXZB_SOLVERS_ZHUANG_H_

#include <string>
#include <vector>

#include "axzb/core/problem.h"
#include "axzb/solvers/solution.h"

namespace axzb {

struct ZhuangOptions {
  // A pair is rejected when the rotation angle of its A_i is within this of
  // pi (|a0_i| < sin(tolerance / 2)); likewise the solution when Z's is.
  double angle_pi_tolerance_rad = 1e-6;
  // Passed to CheckObservable (validate.h).
  double observability_tolerance_rad = 1e-7;

  bool IsValid(std::string* error) const;
};

struct ZhuangSummary {
  double min_abs_scalar_a = 0.0;  // min_i |a0_i|, the weakest division
  double scalar_z = 0.0;          // y0
  std::vector<SummaryField> Fields() const;
};

Solution<ZhuangSummary> SolveZhuang(const Problem& problem, const ZhuangOptions& options = {});

}  // namespace axzb

#endif  // AXZB_SOLVERS_ZHUANG_H_
