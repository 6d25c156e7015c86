#include "axzb/core/validate.h"

#include <cmath>
#include <sstream>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "axzb/core/so3.h"

namespace axzb {
namespace {

std::string FormatValue(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

Check CheckRotation(const Eigen::Matrix3d& R, const std::string& where) {
  const double err = OrthonormalityError(R);
  if (!(err <= kRotationTolerance)) {
    return Check::Fail(Status::kInvalidInput,
                       where + ": rotation block is not a rotation (||R^T R - I|| = " +
                           FormatValue(err) + ", tolerance " + FormatValue(kRotationTolerance) + ")");
  }
  if (R.determinant() <= 0.0) {
    return Check::Fail(Status::kInvalidInput,
                       where + ": rotation block is a reflection (det = " +
                           FormatValue(R.determinant()) + ", must be +1)");
  }
  return Check::Ok();
}

}  // namespace

Check CheckHomogeneous(const Eigen::Matrix4d& m, const std::string& where) {
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (!std::isfinite(m(r, c))) {
        return Check::Fail(Status::kInvalidInput,
                           where + ": entry [" + std::to_string(r) + "][" +
                               std::to_string(c) + "] is not a finite number");
      }
    }
  }
  const Eigen::RowVector4d bottom(0.0, 0.0, 0.0, 1.0);
  if ((m.row(3) - bottom).cwiseAbs().maxCoeff() > 1e-12) {
    std::ostringstream s;
    s << where << ": bottom row is [" << m(3, 0) << ", " << m(3, 1) << ", "
      << m(3, 2) << ", " << m(3, 3) << "], must be [0, 0, 0, 1]";
    return Check::Fail(Status::kInvalidInput, s.str());
  }
  return CheckRotation(m.topLeftCorner<3, 3>(), where);
}

Check CheckRigid(const Rigid3& t, const std::string& where) {
  if (!t.rotation.allFinite() || !t.translation.allFinite()) {
    return Check::Fail(Status::kInvalidInput, where + ": contains a non-finite number");
  }
  return CheckRotation(t.rotation, where);
}

Check CheckPairs(const std::vector<PosePair>& pairs, int min_pairs) {
  for (size_t i = 0; i < pairs.size(); ++i) {
    const std::string where = "pairs[" + std::to_string(i) + "]";
    Check c = CheckRigid(pairs[i].A, where + ".A");
    if (!c.ok()) return c;
    c = CheckRigid(pairs[i].B, where + ".B");
    if (!c.ok()) return c;
  }
  if (static_cast<int>(pairs.size()) < min_pairs) {
    return Check::Fail(Status::kTooFewPairs,
                       "need at least " + std::to_string(min_pairs) +
                           " pairs, got " + std::to_string(pairs.size()));
  }
  return Check::Ok();
}

Check CheckNoise(const NoiseModel& noise) {
  const double v[4] = {noise.A.rotation_rad, noise.A.translation,
                       noise.B.rotation_rad, noise.B.translation};
  const char* names[4] = {"noise.A.rotation_deg", "noise.A.translation",
                          "noise.B.rotation_deg", "noise.B.translation"};
  for (int k = 0; k < 4; ++k) {
    if (!std::isfinite(v[k]) || v[k] < 0.0) {
      return Check::Fail(Status::kInvalidInput,
                         std::string(names[k]) + " must be a finite number >= 0");
    }
  }
  return Check::Ok();
}

Eigen::Vector3d RelativeRotationSpread(const std::vector<PosePair>& pairs,
                                       bool use_A) {
  if (pairs.size() < 2) return Eigen::Vector3d::Zero();
  Eigen::Matrix3Xd w(3, pairs.size() - 1);
  const Eigen::Matrix3d& R0 = use_A ? pairs[0].A.rotation : pairs[0].B.rotation;
  for (size_t i = 1; i < pairs.size(); ++i) {
    const Eigen::Matrix3d& Ri = use_A ? pairs[i].A.rotation : pairs[i].B.rotation;
    w.col(i - 1) = LogSO3(R0.transpose() * Ri);  // orthonormal to kRotationTolerance
  }
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::Matrix3Xd>(w).singularValues();
  for (int k = 0; k < sv.size() && k < 3; ++k) s(k) = sv(k);
  return s;
}

Check CheckObservable(const std::vector<PosePair>& pairs, double tolerance_rad) {
  for (bool use_A : {false, true}) {
    const Eigen::Vector3d s = RelativeRotationSpread(pairs, use_A);
    const char* side = use_A ? "A" : "B";
    if (s(0) <= tolerance_rad) {
      return Check::Fail(Status::kDegenerate,
                         std::string("degenerate motion: all pairs have the same rotation of ") +
                             side + " (pure translations); X and Z are not determined");
    }
    if (s(1) <= tolerance_rad) {
      return Check::Fail(Status::kDegenerate,
                         std::string("degenerate motion: all relative rotations of ") + side +
                             " are about one axis; X and Z are not determined "
                             "(rotate the robot about at least two different axes)");
    }
  }
  return Check::Ok();
}

Check CheckProblem(const Problem& problem, int min_pairs, double observability_tolerance_rad) {
  Check check = CheckPairs(problem.pairs, min_pairs);
  if (check.ok() && problem.noise) check = CheckNoise(*problem.noise);
  if (check.ok()) check = CheckObservable(problem.pairs, observability_tolerance_rad);
  return check;
}

}  // namespace axzb
