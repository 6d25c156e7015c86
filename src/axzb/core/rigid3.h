// A rigid transform of 3-space, the only pose type of the library.
//
// Naming, as in COLMAP: a variable holding the transform that maps
// coordinates of frame `b` into frame `a` is called `a_from_b`, so that
// products cancel visibly: world_from_base * base_from_flange is
// world_from_flange. As a 4x4 homogeneous matrix it is
//     [ R t ]
//     [ 0 1 ]      p_a = R p_b + t.
// Invariant: `rotation` is in SO(3) (orthonormal, det +1) to rounding.
#ifndef AXZB_CORE_RIGID3_H_
#define AXZB_CORE_RIGID3_H_

#include <Eigen/Core>

namespace axzb {

struct Rigid3 {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3() = default;
  Rigid3(const Eigen::Matrix3d& r, const Eigen::Vector3d& t)
      : rotation(r), translation(t) {}

  // From a 4x4 homogeneous matrix; the bottom row is not checked here
  // (validation does that, see validate.h).
  static Rigid3 FromMatrix(const Eigen::Matrix4d& m) {
    return Rigid3(m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>());
  }
  Eigen::Matrix4d ToMatrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = rotation;
    m.topRightCorner<3, 1>() = translation;
    return m;
  }

  Rigid3 Inverse() const {
    const Eigen::Matrix3d rt = rotation.transpose();
    return Rigid3(rt, -(rt * translation));
  }

  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const {
    return rotation * p + translation;
  }
};

inline Rigid3 operator*(const Rigid3& a_from_b, const Rigid3& b_from_c) {
  return Rigid3(a_from_b.rotation * b_from_c.rotation,
                a_from_b.rotation * b_from_c.translation +
                    a_from_b.translation);
}

}  // namespace axzb

#endif  // AXZB_CORE_RIGID3_H_
