#include "axzb/core/matrices.h"

#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Geometry>

#include "axzb/core/validate.h"

namespace axzb {

StatusOr<Problem> ProblemFromMatrices(const Matrix4dList& A, const Matrix4dList& B,
                                      const std::optional<NoiseModel>& noise) {
  Problem out;
  if (A.size() != B.size()) {
    return Check::Fail(Status::kInvalidInput,
                            "A has " + std::to_string(A.size()) + " matrices, B has " +
                                std::to_string(B.size()) + ": one A and one B per pair");
  }
  out.pairs.reserve(A.size());
  for (size_t i = 0; i < A.size(); ++i) {
    const std::string where = "pairs[" + std::to_string(i) + "].";
    for (const Check& c : {CheckHomogeneous(A[i], where + "A"), CheckHomogeneous(B[i], where + "B")}) {
      if (!c.ok()) {
        return c;
      }
    }
    out.pairs.push_back({Rigid3::FromMatrix(A[i]), Rigid3::FromMatrix(B[i])});
  }
  if (noise) {
    const Check c = CheckNoise(*noise);
    if (!c.ok()) {
      return c;
    }
    out.noise = noise;
  }
  return out;
}

StatusOr<Eigen::Matrix3d> QuaternionToRotation(double w, double x, double y, double z,
                                               const std::string& where) {
  if (!(std::isfinite(w) && std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) {
    return Failure(Status::kInvalidInput, where + ": must be four finite numbers");
  }
  // |q|^2 R(q / |q|) passes CheckRigid exactly when sqrt(3) | |q|^4 - 1 | is
  // within kRotationTolerance (its R^T R is |q|^4 I).
  const double norm2 = w * w + x * x + y * y + z * z;
  if (!(norm2 > 0.0)) {
    return Failure(Status::kInvalidInput, where + ": all zero, which is not a rotation (give a unit quaternion)");
  }
  if (!(std::sqrt(3.0) * std::abs(norm2 * norm2 - 1.0) <= kRotationTolerance)) {
    char norm[32];
    std::snprintf(norm, sizeof(norm), "%.6g", std::sqrt(norm2));
    return Failure(Status::kInvalidInput,
                   where + ": not a unit quaternion (norm " + norm +
                       "); normalise it (divide each component by the norm)");
  }
  return Eigen::Matrix3d(Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix());
}

StatusOr<Eigen::Vector4d> RotationToQuaternion(const Eigen::Matrix3d& R, const std::string& where) {
  const Check check = CheckRigid(Rigid3(R, Eigen::Vector3d::Zero()), where);
  if (!check.ok()) return check;
  Eigen::Quaterniond q(R);
  q.normalize();
  Eigen::Vector4d wxyz(q.w(), q.x(), q.y(), q.z());
  if (wxyz(0) < 0.0) wxyz = -wxyz;
  return wxyz;
}

}  // namespace axzb
