// Rotations: the few SO(3) operations every solver needs.
//
// Conventions, once for the whole library:
//  - Hat(w) is the skew-symmetric matrix with Hat(w) v = w x v.
//  - Exp(w) = exp(Hat(w)) is the rotation by angle |w| about the axis w/|w|
//    (Rodrigues' formula); Log is its inverse on angles in [0, pi].
//  - A perturbation of a rotation is applied on the right: R (+) w = R Exp(w),
//    as in the noise model of docs/formats.md.
//  - Quaternions are Eigen's (w, x, y, z) with unit norm; q and -q are the
//    same rotation.
#ifndef AXZB_CORE_SO3_H_
#define AXZB_CORE_SO3_H_

#include <Eigen/Core>

namespace axzb {

// Skew-symmetric matrix of w: Hat(w) v = w.cross(v).
Eigen::Matrix3d Hat(const Eigen::Vector3d& w);

// Rotation vector to rotation matrix (Rodrigues), accurate for all |w|,
// including |w| -> 0 (Taylor series below 1e-8 rad).
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w);

// Rotation matrix to rotation vector with angle in [0, pi]. R must be a
// rotation (orthonormal, det +1) to about 1e-9; the angle-pi case is handled
// from the symmetric part, so the result is accurate over the whole range.
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);

// Right Jacobian of Exp: Exp(w + d) ~= Exp(w) Exp(RightJacobianSO3(w) d).
Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& w);
// Its inverse: Log(Exp(w) Exp(d)) ~= w + InverseRightJacobianSO3(w) d.
Eigen::Matrix3d InverseRightJacobianSO3(const Eigen::Vector3d& w);

// Nearest rotation in the Frobenius norm (orthogonal Procrustes): with the
// SVD M = U S V^T, returns U diag(1, 1, det(U V^T)) V^T. This is how every
// solver of the library projects an estimated 3x3 block onto SO(3).
// M must be finite; for rank < 2 the result is a valid but arbitrary rotation
// (callers detect that case through their own degeneracy checks).
Eigen::Matrix3d ProjectToSO3(const Eigen::Matrix3d& M);

// Geodesic distance between two rotations, in radians: |Log(R1^T R2)|.
double RotationAngle(const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R2);

// ||R^T R - I||_F, the measure of non-orthonormality used by validation.
double OrthonormalityError(const Eigen::Matrix3d& R);

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;
constexpr double kRadPerDeg = kPi / 180.0;

}  // namespace axzb

#endif  // AXZB_CORE_SO3_H_
