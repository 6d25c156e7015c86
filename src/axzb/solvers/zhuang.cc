#include "axzb/solvers/zhuang.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Geometry>
#include <Eigen/QR>

#include "axzb/core/so3.h"
#include "axzb/numerics/translations.h"
#include "axzb/solvers/internal/cores.h"
#include "axzb/solvers/internal/input.h"
#include "axzb/solvers/internal/quaternions.h"

namespace axzb {

bool ZhuangOptions::IsValid(std::string* error) const {
  if (!(angle_pi_tolerance_rad >= 0.0 && angle_pi_tolerance_rad < kPi)) {
    *error = "zhuang: angle_pi_tolerance_rad must be in [0, pi)";
    return false;
  }
  if (!(observability_tolerance_rad >= 0.0)) {
    *error = "zhuang: observability_tolerance_rad must be >= 0";
    return false;
  }
  return true;
}

std::vector<SummaryField> ZhuangSummary::Fields() const {
  return {{"min_abs_scalar_a", min_abs_scalar_a}, {"scalar_z", scalar_z}};
}

Solution<ZhuangSummary> SolveZhuang(const Problem& problem, const ZhuangOptions& options) {
  const Check check = internal::CheckSolverInput(Method::kZhuang, problem, options,
                                                     options.observability_tolerance_rad);
  if (!check.ok()) return check;
  return internal::ZhuangCore(problem, options);
}

Solution<ZhuangSummary> internal::ZhuangCore(const Problem& problem, const ZhuangOptions& options) {
  const std::vector<PosePair>& pairs = problem.pairs;

  const double min_scalar = std::sin(0.5 * options.angle_pi_tolerance_rad);
  const PairQuaternions q = ConsistentQuaternions(pairs);
  const size_t n = pairs.size();
  double min_abs_a0 = 1.0;
  for (size_t i = 0; i < n; ++i) {
    const double a0 = q.a[i].w();
    min_abs_a0 = std::min(min_abs_a0, a0);
    if (a0 < min_scalar) {
      std::ostringstream s;
      s << "pairs[" << i << "].A: rotation angle is pi (" << 2.0 * std::acos(a0) * kDegPerRad
        << " deg, within " << options.angle_pi_tolerance_rad
        << " rad); Zhuang's method divides by the quaternion's scalar part "
           "cos(angle / 2) = 0 there (use dornaika or kronecker)";
      return Failure(Status::kDegenerate, s.str());
    }
  }

  // Step 1: equation (Z2) for every pair, stacked.
  Eigen::MatrixXd G(3 * n, 6);
  Eigen::VectorXd c(3 * n);
  for (size_t i = 0; i < n; ++i) {
    const double a0 = q.a[i].w(), b0 = q.b[i].w();
    const Eigen::Vector3d a = q.a[i].vec(), b = q.b[i].vec();
    G.block<3, 3>(3 * i, 0) = a0 * Eigen::Matrix3d::Identity() + Hat(a) + a * a.transpose() / a0;
    G.block<3, 3>(3 * i, 3) = -b0 * Eigen::Matrix3d::Identity() + Hat(b) - a * b.transpose() / a0;
    c.segment<3>(3 * i) = b - (b0 / a0) * a;
  }
  const Eigen::Matrix<double, 6, 1> w = G.householderQr().solve(c);

  // Step 2: the quaternions from w.
  const double y0 = 1.0 / std::sqrt(1.0 + w.tail<3>().squaredNorm());
  if (!w.allFinite() || !(y0 >= min_scalar)) {
    std::ostringstream s;
    s << "the rotation angle of Z is pi (within " << options.angle_pi_tolerance_rad
      << " rad); Zhuang's method divides by the scalar part of its quaternion, "
         "0 there (use dornaika or kronecker)";
    return Failure(Status::kDegenerate, s.str());
  }
  Solution<ZhuangSummary> result;
  result.summary.min_abs_scalar_a = min_abs_a0;
  result.summary.scalar_z = y0;
  const Eigen::Vector3d y_v = y0 * w.tail<3>();
  const Eigen::Vector3d x_v = y0 * w.head<3>();
  // x0: (Z1) in the least-squares sense over all pairs.
  double num = 0.0, den = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double a0 = q.a[i].w();
    num += a0 * (q.a[i].vec().dot(x_v) + y0 * q.b[i].w() - q.b[i].vec().dot(y_v));
    den += a0 * a0;
  }
  const double x0 = num / den;
  const Eigen::Quaterniond x(x0, x_v.x(), x_v.y(), x_v.z());
  const Eigen::Quaterniond y(y0, y_v.x(), y_v.y(), y_v.z());
  result.X.rotation = x.normalized().toRotationMatrix();
  result.Z.rotation = y.normalized().toRotationMatrix();

  // Step 3: translations.
  const Check t = SolveTranslationsInto(pairs, &result.X, &result.Z);
  if (!t.ok()) return t;
  result.status = Status::kOk;
  return result;
}

}  // namespace axzb
