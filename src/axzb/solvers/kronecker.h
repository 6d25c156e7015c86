// `kronecker`: the paper's algorithm 1 (Kronecker product + total least
// squares, docs/paper.md section 2) with the improvements the paper leaves out.
//
// Solves A_i X = Z B_i (problem.h) for n >= 3 pairs whose relative rotations
// are about at least two different axes.
//
//  1. Balance: TLS weighs the 9 rotation rows (entries O(1)) of equation (10)
//     against the 3 translation rows (in the user's length unit), so its
//     answer depends on the unit. We divide every translation by a length
//     L before solving and multiply the result back, which makes the answer
//     independent of the unit (switching mm to m changes t_X, t_Z by exactly
//     1/1000 and nothing else, to rounding). L is chosen to whiten the rows:
//     L = s_t / s_r, the expected per-entry residual of a translation row over
//     that of a rotation row. With a noise model (problem.h) to first order
//       s_r^2 = 2/3 (sr_A^2 + sr_B^2),
//       s_t^2 = st_A^2 + st_B^2 + 2/3 sr_A^2 |t_X|^2
//     (sr rotation, st translation deviations; |t_X| from a first, rough
//     solve: inverse iteration without the eigenvalues, which |t_X| to 2%
//     does not need; RowNoiseOf, model/noise.h);
//     without a model (GivenNoise, model/noise.h), s_t and s_r are the RMS
//     residuals of the rows after a first solve (RowNoiseAt,
//     kronecker_system.h), iterated to a fixed point. L is clamped as
//     BalanceLength says. The first solve uses the characteristic length of
//     the data (problem.h).
//  2. TLS (11) on the balanced system, through the 25 x 25 normal matrix
//     D^T D accumulated once from the Kronecker structure, rotation and
//     translation rows apart (O(n) time, O(1) memory; kronecker_system.h),
//     and its eigenvector of the smallest eigenvalue; re-weighting is a
//     25 x 25 operation, not another pass over the data.
//  3. The R_X and R_Z blocks of y are projected onto SO(3) (ProjectToSO3:
//     SVD, det +1).
//  4. t_X and t_Z are re-solved by linear least squares given the projected
//     rotations (equation (4)), so that they are consistent with them.
//  5. Degeneracy is an error, not a number: fewer than 3 pairs, pure
//     translations or a single rotation axis (CheckObservable), a
//     rank-deficient system (second-smallest eigenvalue of D^T D below
//     rank_tolerance of the largest), or v[0] ~ 0 in (11).
//
// Paper: Zhang Xu, Li Aiguo, Ma Zi, Hu Ying, "Simultaneous calibration of the
// robot hand-eye relation and the robot base-to-world relation", section 3.1.
#ifndef AXZB_SOLVERS_KRONECKER_H_
#define AXZB_SOLVERS_KRONECKER_H_

#include <string>

#include <vector>

#include "axzb/core/problem.h"
#include "axzb/solvers/solution.h"

namespace axzb {

enum class KroneckerBalance {
  kNoiseRatio,            // L = s_t / s_r (step 1); the default
  kCharacteristicLength,  // L = RMS of the translation norms
  kNone,                  // L = 1: the data's own unit, as printed
};

struct KroneckerOptions {
  KroneckerBalance balance = KroneckerBalance::kNoiseRatio;
  // Re-solve translations given the projected rotations (step 4).
  bool resolve_translations = true;
  // Degenerate when lambda_2(D^T D) < rank_tolerance * lambda_max: the
  // solution space of the homogeneous system has more than one dimension.
  double rank_tolerance = 1e-13;
  // Degenerate when |v[0]| < this (v has unit norm): y = v / v[0] is
  // undefined, the translations carry no scale.
  double min_homogeneous_weight = 1e-9;
  // Passed to CheckObservable (validate.h).
  double observability_tolerance_rad = 1e-7;

  bool IsValid(std::string* error) const;
};

struct KroneckerSummary {
  double length_scale = 0.0;  // the balance length L used, data unit
  // The smallest two singular values of the balanced D / sqrt(n).
  double smallest_singular_value = 0.0;
  double second_singular_value = 0.0;
  double homogeneous_weight = 0.0;  // |v[0]| of (11)
  std::vector<SummaryField> Fields() const;
};

Solution<KroneckerSummary> SolveKronecker(const Problem& problem,
                                          const KroneckerOptions& options = {});

}  // namespace axzb

#endif  // AXZB_SOLVERS_KRONECKER_H_
