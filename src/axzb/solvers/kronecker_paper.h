// `kronecker-paper`: the paper's algorithm 1 exactly as printed, for
// reproducing its figure (docs/paper.md section 2).
//
// Forms the 12n x 25 matrix D = [-b, C] of equation (10) (kronecker_system.h)
// in the data's own units, takes its SVD, the right singular vector v of the
// smallest singular value, y = v[1..24] / v[0] (11), and
// projects the R_X and R_Z blocks of y onto SO(3) (ProjectToSO3: SVD,
// det +1; the paper stops before this step, docs/formats.md asks for it). The
// translations are y's, not re-solved.
//
// The SVD of the tall D is taken as that of its 25 x 25 triangular factor R
// (D = Q R; Eigen::JacobiSVD of R): the same singular values and right
// singular vectors. R is built by Householder QR over blocks of 32 pairs,
// each block's rows stacked under the R of the blocks before (a
// tall-skinny QR, as stable as one QR of D): O(n) time, O(1) working memory,
// no 12n x 25 matrix; Q is never formed.
//
// Depends on the length unit: the TLS weighs translation rows (in the user's
// unit) against rotation rows (O(1)), so the same data in mm and in m give
// different answers under noise. Use `kronecker` for an answer that does not.
// On noise-free data both are exact.
//
// Needs n >= 3 pairs with relative rotations about two axes or more;
// degenerate data (CheckObservable, |v[0]| < min_homogeneous_weight) is
// reported, not solved.
#ifndef AXZB_SOLVERS_KRONECKER_PAPER_H_
#define AXZB_SOLVERS_KRONECKER_PAPER_H_

#include <string>
#include <vector>

#include "axzb/core/problem.h"
#include "axzb/solvers/solution.h"

namespace axzb {

struct KroneckerPaperOptions {
  // Degenerate when |v[0]| < this (v has unit norm): y = v / v[0] is
  // undefined, the translations carry no scale.
  double min_homogeneous_weight = 1e-9;
  // Passed to CheckObservable (validate.h).
  double observability_tolerance_rad = 1e-7;

  bool IsValid(std::string* error) const;
};

struct KroneckerPaperSummary {
  // The smallest two singular values of D.
  double smallest_singular_value = 0.0;
  double second_singular_value = 0.0;
  double homogeneous_weight = 0.0;  // |v[0]| of (11)
  std::vector<SummaryField> Fields() const;
};

// The noise model, if any, is not used (the paper has none).
Solution<KroneckerPaperSummary> SolveKroneckerPaper(const Problem& problem,
                                                    const KroneckerPaperOptions& options = {});

}  // namespace axzb

#endif  // AXZB_SOLVERS_KRONECKER_PAPER_H_
