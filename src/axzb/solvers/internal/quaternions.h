// Unit quaternions of the pairs' rotations with consistent signs, shared by
// `zhuang` and `dornaika` (their papers do not discuss signs).
//
// a_i x = y b_i (R_A R_X = R_Z R_B in quaternions) holds only for one sign
// of each b_i relative to a_i (q and -q are the same rotation). We take
// a0_i >= 0 and choose the sign of b_i from the data: the relative rotations
// R_Aj^T R_Ai and R_Bj^T R_Bi are conjugate (by R_X), so their quaternions
// have equal scalar parts a_j . a_i = b_j . b_i for consistent signs. Each
// sign is fixed from a station whose relative rotation to it is at most 120
// degrees (|a_j . a_i| >= 0.5), far from the half-turns where the test is
// undecided; only when no such station exists is the best available one
// used. Expected O(n) time.
#ifndef AXZB_SOLVERS_INTERNAL_QUATERNIONS_H_
#define AXZB_SOLVERS_INTERNAL_QUATERNIONS_H_

#include <vector>

#include <Eigen/Geometry>

#include "axzb/core/problem.h"

namespace axzb::internal {

// Pairs must be valid (CheckPairs); rotations are normalized, not projected.
struct PairQuaternions {
  std::vector<Eigen::Quaterniond> a;  // of R_Ai = world_from_camera rotations
  std::vector<Eigen::Quaterniond> b;  // of R_Bi = base_from_flange rotations
};
PairQuaternions ConsistentQuaternions(const std::vector<PosePair>& pairs);

}  // namespace axzb::internal

#endif  // AXZB_SOLVERS_INTERNAL_QUATERNIONS_H_
