// Step 5 of certificate.h: the semidefinite relaxation of the rotation QCQP
//     min <Q, Y>  s.t.  <A_c, Y> = 0 (rotation_constraints.h),  Y_hh = 1,  Y PSD,
// solved by numerics/sdp.h from the dual-feasible start (every column
// constraint's multiplier -alpha, lambda_h = -3K alpha - alpha: S = Q +
// alpha I, positive definite for alpha > 0 as Q is PSD), and rounded: the
// leading eigenvector v of Y scaled to v_h = 1, each 3 x 3 block projected
// onto SO(3) (ProjectToSO3, core/so3.h: SVD, det +1). Tight relaxations have
// Y = r* r*^T, of rank one, and the rounding returns r*.
#ifndef AXZB_CERTIFY_INTERNAL_RELAXATION_H_
#define AXZB_CERTIFY_INTERNAL_RELAXATION_H_

#include <vector>

#include <Eigen/Core>

#include "axzb/certify/certificate.h"
#include "axzb/certify/internal/dual_bound.h"
#include "axzb/certify/internal/reduced_cost.h"

namespace axzb::internal {

struct Relaxation {
  DualBound bound;  // from the relaxation's dual multipliers
  std::vector<Eigen::Matrix3d> rounded;
  int iterations = 0;
  bool converged = false;
  // lambda_2 / lambda_1 of Y: 0 for a rank-one (tight) solution.
  double second_eigenvalue_ratio = 0.0;
};

Relaxation SolveRelaxation(const ReducedCost& cost, const std::vector<SparseSymmetric>& constraints,
                           const CertifyOptions& options);

}  // namespace axzb::internal

#endif  // AXZB_CERTIFY_INTERNAL_RELAXATION_H_
