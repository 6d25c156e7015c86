#include "axzb/model/metrics.h"

#include <algorithm>
#include <cmath>

#include "axzb/core/so3.h"

namespace axzb {

TruthError CompareToTruth(const Rigid3& X, const Rigid3& Z,
                          const Rigid3& X_true, const Rigid3& Z_true) {
  TruthError e;
  e.paper_error = (X.ToMatrix() - X_true.ToMatrix()).squaredNorm() +
                  (Z.ToMatrix() - Z_true.ToMatrix()).squaredNorm();
  e.rot_err_x_deg = kDegPerRad * RotationAngle(X.rotation, X_true.rotation);
  e.trans_err_x = (X.translation - X_true.translation).norm();
  e.rot_err_z_deg = kDegPerRad * RotationAngle(Z.rotation, Z_true.rotation);
  e.trans_err_z = (Z.translation - Z_true.translation).norm();
  return e;
}

Eigen::Matrix<double, 12, 1> ErrorVector(const Rigid3& X, const Rigid3& Z,
                                         const Rigid3& X_true, const Rigid3& Z_true) {
  Eigen::Matrix<double, 12, 1> e;
  e.segment<3>(0) = LogSO3(X_true.rotation.transpose() * X.rotation);
  e.segment<3>(3) = X.translation - X_true.translation;
  e.segment<3>(6) = LogSO3(Z_true.rotation.transpose() * Z.rotation);
  e.segment<3>(9) = Z.translation - Z_true.translation;
  return e;
}

std::vector<PairResidual> PairResiduals(const std::vector<PosePair>& pairs,
                                        const Rigid3& X, const Rigid3& Z) {
  std::vector<PairResidual> residuals;
  residuals.reserve(pairs.size());
  for (const PosePair& pair : pairs) {
    const Rigid3 ax = pair.A * X;
    const Rigid3 zb = Z * pair.B;
    PairResidual r;
    r.rotation_deg = kDegPerRad * RotationAngle(ax.rotation, zb.rotation);
    r.translation = (ax.translation - zb.translation).norm();
    residuals.push_back(r);
  }
  return residuals;
}

PairResidual RmsResidual(const std::vector<PairResidual>& residuals) {
  PairResidual rms;
  if (residuals.empty()) return rms;
  for (const PairResidual& r : residuals) {
    rms.rotation_deg += r.rotation_deg * r.rotation_deg;
    rms.translation += r.translation * r.translation;
  }
  rms.rotation_deg = std::sqrt(rms.rotation_deg / residuals.size());
  rms.translation = std::sqrt(rms.translation / residuals.size());
  return rms;
}

}  // namespace axzb
