// Row-major vectorization of 3 x 3 blocks (docs/paper.md section 2), the layout
// of every Kronecker-product system of the library:
//     vec(M) = [m11, m12, m13, m21, m22, m23, m31, m32, m33]^T,
//     vec(A B C) = (A (x) C^T) vec(B).
#ifndef AXZB_NUMERICS_VEC_H_
#define AXZB_NUMERICS_VEC_H_

#include <Eigen/Core>

namespace axzb {

using Vector9d = Eigen::Matrix<double, 9, 1>;

inline Vector9d RowMajorVec(const Eigen::Matrix3d& M) {
  Vector9d v;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) v(3 * r + c) = M(r, c);
  }
  return v;
}

// The inverse of RowMajorVec, from any 9 consecutive entries (a segment of
// a longer vector).
template <typename Derived>
Eigen::Matrix3d RowMajorUnvec(const Eigen::MatrixBase<Derived>& v) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M(r, c) = v(3 * r + c);
  }
  return M;
}

}  // namespace axzb

#endif  // AXZB_NUMERICS_VEC_H_
