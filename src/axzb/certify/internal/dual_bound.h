// Steps 3 and 4 of certificate.h: the lower bound of any multipliers, and
// the fast path's multipliers at a local minimum.
//
// Bound (step 3): S = Q - sum_c lambda_c A_c (rotation_constraints.h; the
// last multiplier is lambda_h of h^2 = 1), formed and decomposed in the
// extended precision of ReducedCost::Q_extended (eps its epsilon), and
//     bound = lambda_h + min(0, lambda_min(S)) (3K + 1) - (3K + 1) e,
//     e = Q's rounding allowance + 2 eps (||Q||_F + sum |lambda_c| ||A_c||_F)
//         + 4 N eps ||S||_2,
// the second term for forming S (each entry a short sum) and the third for
// the computed eigenvalue (backward stable: exact for a matrix within
// ~N eps ||S|| of S).
//
// Multipliers (step 4): at r* the first-order conditions S(lambda) r* = 0
// are linear, L lambda = Q r* with L = [A_1 r*, ..., A_m r*]: the least-norm
// solution lambda_0 (SVD of L) plus N mu, N a basis of the null space of L
// (the constraints are redundant: 20 K + 1 multipliers, rank 6K + 1). Every
// member has the same lambda_h and the same S r*, so what mu chooses is S on
// the complement of r*: with P an orthonormal basis of it,
//     max t  s.t.  P^T S(lambda_0 + N mu) P - t I  PSD,
// solved by numerics/sdp.h from the dual-feasible start mu = 0 and stopped
// as soon as t is large enough for the bound to certify (t >= 4 |b|^2 /
// tol, b = P^T S r*^, tol the slack of the relative gap), or as soon as its
// primal value shows that max t is below -tol (no member certifies), or at
// the optimum.
#ifndef AXZB_CERTIFY_INTERNAL_DUAL_BOUND_H_
#define AXZB_CERTIFY_INTERNAL_DUAL_BOUND_H_

#include <vector>

#include <Eigen/Core>

#include "axzb/certify/certificate.h"
#include "axzb/certify/internal/reduced_cost.h"
#include "axzb/numerics/sdp.h"

namespace axzb::internal {

struct DualBound {
  double lower_bound = 0.0;
  double min_eigenvalue = 0.0;  // of S
  double multiplier_h = 0.0;    // lambda_h
};

DualBound BoundFromMultipliers(const ReducedCost& cost, const std::vector<SparseSymmetric>& constraints,
                               const Eigen::VectorXd& multipliers);

struct FastCertificate {
  DualBound bound;
  int sdp_iterations = 0;  // 0 when lambda_0 already certified
};

// `objective`: C at `rotations` (the relative gap's scale).
FastCertificate CertifyLocalMinimum(const ReducedCost& cost,
                                    const std::vector<SparseSymmetric>& constraints,
                                    const std::vector<Eigen::Matrix3d>& rotations, double objective,
                                    const CertifyOptions& options);

// objective - lower_bound <= relative_gap max(1, |objective|).
bool WithinGap(double objective, double lower_bound, double relative_gap);

}  // namespace axzb::internal

#endif  // AXZB_CERTIFY_INTERNAL_DUAL_BOUND_H_
