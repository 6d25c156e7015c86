// `kronecker-paper`: the paper's algorithm 1 exactly as printed, for
// reproducing its figure (SPEC.md section 2).
//
// Forms the 12n x 25 matrix D = [-b, C] of equation (10) (kronecker_system.h)
// in the data's own units, takes its SVD, the right singular vector v of the
// smallest singular value, y = v[1..24] / v[0] (11), and
// projects the R_X and R_Z blocks of y onto SO(3) (ProjectToSO3: SVD,
// det +1; the paper stops before this step, CONTRACT.md asks for it). The
// translations are y's, not re-solved.
//
// The SVD of the tall D is taken as that of its 25 x 25 triangular factor R
// (D = Q R; Eigen::JacobiSVD of R): the same singular values and right
// singular vectors. R is built by Householder QR over blocks of 32 pairs,
// each block's rows stacked under the R of the blocks before (a
// tall-skinny QR, as stable as one QR of D): O(n) time, O(1) working memory,
// and no 12n x 25 matrix, whose SVD (Eigen's BDCSVD) grew from 0.6 ms at
// n = 100 to 22 ms at n = 1000 and 333 ms at n = 10000 on this machine. Q
// is never formed.
//
// Depends on the length unit: the TLS weighs translation rows (in the user's
// unit) against rotation rows (O(1)), so the same data in mm and in m give
// different answers under noise. Use `kronecker` for an answer that does not.
// On noise-free data both are exact.
//
// Needs n >= 3 pairs with relative rotations about two axes or more;
// degenerate data (CheckObservable, v[0] ~ 0) is reported, not solved.
#ifndef AXZB_SOLVERS_KRONECKER_PAPER_H_
#define AXZB_SOLVERS_KRONECKER_PAPER_H_

#include <vector>

#include "axzb/core/problem.h"
#include "axzb/solvers/result.h"

namespace axzb {

// info keys: "smallest_singular_value", "second_singular_value" (of D),
// "homogeneous_weight" (|v[0]|).
CalibrationResult SolveKroneckerPaper(const std::vector<PosePair>& pairs);

}  // namespace axzb

#endif  // AXZB_SOLVERS_KRONECKER_PAPER_H_
