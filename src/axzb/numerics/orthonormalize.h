// The orthonormalization of a least-squares 3 x 3 block that Shah (2013) and
// Li, Wang, Wu (2010) apply, as OpenCV's calibrateRobotWorldHandEye does: M
// is scaled by sign(det M) (Shah also scales it to unit determinant, which
// does not change the projection), then projected onto SO(3)
// (ProjectToSO3: SVD, U V^T, det +1; the polar factor OpenCV's
// normalizeRotation takes). |det M| < FLT_EPSILON, OpenCV's own failure
// test, means the block carries no rotation: kDegenerate, the message naming
// `what` ("the Kronecker solution").
#ifndef AXZB_NUMERICS_ORTHONORMALIZE_H_
#define AXZB_NUMERICS_ORTHONORMALIZE_H_

#include <string>

#include <Eigen/Core>

#include "axzb/core/status.h"

namespace axzb {

StatusOr<Eigen::Matrix3d> OrthonormalizeBlock(const Eigen::Matrix3d& M, const std::string& what);

}  // namespace axzb

#endif  // AXZB_NUMERICS_ORTHONORMALIZE_H_
