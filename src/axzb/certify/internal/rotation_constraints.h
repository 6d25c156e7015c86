// Step 2 of certificate.h: the quadratic constraints that make each 3 x 3
// block of r = [vec R_1; ...; vec R_K; h] a rotation, as symmetric matrices
// A_c with r^T A_c r = b_c (b_c = 0, but 1 for the last, h^2 = 1). Per
// rotation R (columns c_j, rows q_i), in this order:
//     c_j . c_l - delta_jl h^2 = 0       j <= l        (6, R^T R = I)
//     q_i . q_l - delta_il h^2 = 0       i <= l, not (3, 3)   (5, R R^T = I;
//                                        q_3 . q_3 follows from the traces)
//     (c_a x c_b)_l - (c_c)_l h = 0      (a, b, c) cyclic, l = 1..3   (9)
// then h^2 = 1. They are linearly independent; together with h = 1 they
// hold exactly when every block is in SO(3).
#ifndef AXZB_CERTIFY_INTERNAL_ROTATION_CONSTRAINTS_H_
#define AXZB_CERTIFY_INTERNAL_ROTATION_CONSTRAINTS_H_

#include <vector>

#include "axzb/numerics/sdp.h"

namespace axzb::internal {

constexpr int kConstraintsPerRotation = 20;

// The 20 K + 1 matrices, each (9K + 1) x (9K + 1); the last is h^2.
std::vector<SparseSymmetric> RotationConstraints(int num_rotations);

}  // namespace axzb::internal

#endif  // AXZB_CERTIFY_INTERNAL_ROTATION_CONSTRAINTS_H_
