// Step 4 of certificate.h, first half: a candidate's rotations refined to a
// local minimum of f = r^T Q r on SO(3)^K (the translations eliminated).
//
// Riemannian Newton with Levenberg damping, R_k <- R_k Exp(w_k) (so3.h's
// perturbation on the right). With g = Q r, G_k the 3 x 3 block k of g and
// J_k = (R_k (x) I) E the derivative of vec(R_k Exp(w_k)) at w = 0 (E w =
// vec Hat(w)), to second order
//     f(w) = f + grad^T w + 1/2 w^T H w,  grad = 2 J^T g,
//     H = 2 J^T Q J + 2 blockdiag(sym(B_k) - trace(B_k) I),  B_k = G_k^T R_k,
// the exact Riemannian Hessian (the second term from the curvature of Exp).
// Steps that raise f are damped; the iteration stops when a step is below
// 1e-14 rad, or after `max_iterations`.
#ifndef AXZB_CERTIFY_INTERNAL_LOCAL_REFINE_H_
#define AXZB_CERTIFY_INTERNAL_LOCAL_REFINE_H_

#include <vector>

#include <Eigen/Core>

namespace axzb::internal {

struct RotationLocalMinimum {
  std::vector<Eigen::Matrix3d> rotations;
  double cost = 0.0;  // r^T Q r
  int iterations = 0;
};

// `start`: K rotations (projected onto SO(3) first).
RotationLocalMinimum RefineRotations(const Eigen::MatrixXd& Q, const std::vector<Eigen::Matrix3d>& start,
                                     int max_iterations);

}  // namespace axzb::internal

#endif  // AXZB_CERTIFY_INTERNAL_LOCAL_REFINE_H_
