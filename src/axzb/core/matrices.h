// A problem from 4x4 homogeneous matrices held in memory (the Python
// bindings' arrays, any caller with Eigen matrices): the same checks and the
// same messages as the JSON reader (app/pose_json.h), so that a bad pair is
// reported alike whichever way it arrives.
#ifndef AXZB_CORE_MATRICES_H_
#define AXZB_CORE_MATRICES_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

#include "axzb/core/problem.h"
#include "axzb/core/status.h"

namespace axzb {

using Matrix4dList = std::vector<Eigen::Matrix4d, Eigen::aligned_allocator<Eigen::Matrix4d>>;

// Pairs (A[i], B[i]) with `noise`: as many A as B (else "A has n matrices,
// B has m"), each CheckHomogeneous (validate.h) with the name "pairs[i].A"
// / "pairs[i].B", the noise model (if any) CheckNoise. Like the JSON reader
// it does not check the number of pairs (that depends on the method).
StatusOr<Problem> ProblemFromMatrices(const Matrix4dList& A, const Matrix4dList& B,
                                      const std::optional<NoiseModel>& noise = std::nullopt);

// Quaternions, Eigen's order of components (w, x, y, z) here; the Python
// helpers name the order the caller uses.
// The rotation of q / |q|, when q is a unit quaternion to
// kRotationTolerance (its homogeneous form |q|^2 R(q / |q|) would pass
// CheckRigid, validate.h); otherwise kInvalidInput "<where>: not a unit
// quaternion (norm 1.1); normalise it (...)", "all zero, which is not a
// rotation", or "must be four finite numbers".
StatusOr<Eigen::Matrix3d> QuaternionToRotation(double w, double x, double y, double z,
                                               const std::string& where);
// The unit quaternion (w, x, y, z) of a rotation, w >= 0; R must pass
// CheckRigid (named `where`).
StatusOr<Eigen::Vector4d> RotationToQuaternion(const Eigen::Matrix3d& R, const std::string& where);

}  // namespace axzb

#endif  // AXZB_CORE_MATRICES_H_
