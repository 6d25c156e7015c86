#include "axzb/numerics/orthonormalize.h"

#include <cfloat>
#include <cmath>

#include <Eigen/LU>

#include "axzb/core/so3.h"

namespace axzb {

StatusOr<Eigen::Matrix3d> OrthonormalizeBlock(const Eigen::Matrix3d& M, const std::string& what) {
  const double det = M.determinant();
  if (!(std::abs(det) >= FLT_EPSILON)) {
    return Check::Fail(Status::kDegenerate,
                        "degenerate data: a rotation block of " + what +
                            " has determinant ~ 0; X and Z are not determined");
  }
  return ProjectToSO3(std::copysign(1.0, det) * M);
}

}  // namespace axzb
