#include "axzb/certify/internal/rotation_constraints.h"

#include <algorithm>

namespace axzb::internal {
namespace {

// The entry of a symmetric matrix whose quadratic form has the term
// coefficient * r_p r_q.
SymmetricEntry Term(int p, int q, double coefficient) {
  if (p == q) return {p, p, coefficient};
  return {std::min(p, q), std::max(p, q), 0.5 * coefficient};
}

}  // namespace

std::vector<SparseSymmetric> RotationConstraints(int num_rotations) {
  const int h = 9 * num_rotations;
  std::vector<SparseSymmetric> out;
  for (int k = 0; k < num_rotations; ++k) {
    auto at = [k](int row, int col) { return 9 * k + 3 * row + col; };  // R(row, col) in r
    for (int j = 0; j < 3; ++j) {
      for (int l = j; l < 3; ++l) {
        SparseSymmetric A;
        for (int i = 0; i < 3; ++i) A.entries.push_back(Term(at(i, j), at(i, l), 1.0));
        if (j == l) A.entries.push_back(Term(h, h, -1.0));
        out.push_back(A);
      }
    }
    for (int i = 0; i < 3; ++i) {
      for (int l = i; l < 3; ++l) {
        if (i == 2 && l == 2) continue;
        SparseSymmetric A;
        for (int j = 0; j < 3; ++j) A.entries.push_back(Term(at(i, j), at(l, j), 1.0));
        if (i == l) A.entries.push_back(Term(h, h, -1.0));
        out.push_back(A);
      }
    }
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      for (int l = 0; l < 3; ++l) {
        const int l1 = (l + 1) % 3, l2 = (l + 2) % 3;
        SparseSymmetric A;
        A.entries.push_back(Term(at(l1, a), at(l2, b), 1.0));
        A.entries.push_back(Term(at(l2, a), at(l1, b), -1.0));
        A.entries.push_back(Term(at(l, c), h, -1.0));
        out.push_back(A);
      }
    }
  }
  out.push_back(SparseSymmetric{{{h, h, 1.0}}});
  return out;
}

}  // namespace axzb::internal
