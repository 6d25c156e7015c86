#include "axzb/core/matrices.h"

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
  Eigen::Matrix3d scaled;
  scaled << w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y),
      2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x),
      2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z;
  const Check check = CheckRigid(Rigid3(scaled, Eigen::Vector3d::Zero()), where);
  if (!check.ok()) return check;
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
