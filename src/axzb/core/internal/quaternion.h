// Unit quaternions as Ceres parameter blocks, in Eigen's storage order
// (x, y, z, w), tied to the library's right-perturbation convention
// R (+) w = R Exp(w) (so3.h). Shared by the solvers that optimize poses
// with Ceres (ml, the image refinement).
#ifndef AXZB_CORE_INTERNAL_QUATERNION_H_
#define AXZB_CORE_INTERNAL_QUATERNION_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "axzb/core/rigid3.h"
#include "axzb/core/so3.h"

namespace axzb {

// d Rotation / d quaternion for Eigen's (x, y, z, w) storage: with a right
// perturbation R(q + dq) = R(q) Exp(delta), delta = 2 Im(q* (x) dq)
// = 2 (w dv - dw v - v x dv); the radial direction of dq gives 0, matching
// the normalization. So d r / d q = (d r / d delta) G.
inline Eigen::Matrix<double, 3, 4> QuaternionToTangent(const double* q) {
  const Eigen::Vector3d v(q[0], q[1], q[2]);
  const double w = q[3];
  Eigen::Matrix<double, 3, 4> G;
  G.leftCols<3>() = 2.0 * (w * Eigen::Matrix3d::Identity() - Hat(v));
  G.col(3) = -2.0 * v;
  return G;
}

// The pose of a quaternion (normalized here) and a translation.
inline Rigid3 ToRigid(const double* q, const double* t) {
  const Eigen::Quaterniond quat = Eigen::Map<const Eigen::Quaterniond>(q).normalized();
  return Rigid3(quat.toRotationMatrix(), Eigen::Map<const Eigen::Vector3d>(t));
}

}  // namespace axzb

#endif  // AXZB_CORE_INTERNAL_QUATERNION_H_
