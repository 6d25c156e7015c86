#include "axzb/solvers/zhuang.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "axzb/core/so3.h"
#include "axzb/core/validate.h"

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

PairQuaternions ConsistentQuaternions(const std::vector<PosePair>& pairs) {
  const size_t n = pairs.size();
  PairQuaternions q;
  for (const PosePair& pair : pairs) {
    Eigen::Quaterniond a(pair.A.rotation), b(pair.B.rotation);
    a.normalize();
    b.normalize();
    if (a.w() < 0.0) a.coeffs() = -a.coeffs();
    q.a.push_back(a);
    q.b.push_back(b);
  }
  // A station's sign is fixed from an already fixed station j through
  // a_j . a_i = b_j . b_i, when that test is reliable: weight
  // min(|a_i . a_j|, |b_i . b_j|) >= kReliable, a relative rotation of at
  // most 120 degrees. Stations without such a partner wait for later ones;
  // when none is left, the waiting station with the best edge is fixed.
  constexpr double kReliable = 0.5;
  const auto weight = [&q](size_t i, size_t j) {
    return std::min(std::abs(q.a[i].dot(q.a[j])), std::abs(q.b[i].dot(q.b[j])));
  };
  const auto fix = [&q](size_t i, size_t j) {
    if (q.a[i].dot(q.a[j]) * q.b[i].dot(q.b[j]) < 0.0) q.b[i].coeffs() = -q.b[i].coeffs();
  };
  std::vector<size_t> fixed = {0};
  std::vector<size_t> pending;
  for (size_t i = 1; i < n; ++i) pending.push_back(i);
  while (!pending.empty()) {
    std::vector<size_t> waiting;
    for (size_t i : pending) {
      const auto partner = std::find_if(fixed.begin(), fixed.end(),
                                        [&](size_t j) { return weight(i, j) >= kReliable; });
      if (partner == fixed.end()) {
        waiting.push_back(i);
      } else {
        fix(i, *partner);
        fixed.push_back(i);
      }
    }
    if (!waiting.empty() && waiting.size() == pending.size()) {
      size_t best_i = 0, best_j = 0;
      double best = -1.0;
      for (size_t k = 0; k < waiting.size(); ++k) {
        for (size_t j : fixed) {
          if (weight(waiting[k], j) > best) {
            best = weight(waiting[k], j);
            best_i = k;
            best_j = j;
          }
        }
      }
      fix(waiting[best_i], best_j);
      fixed.push_back(waiting[best_i]);
      waiting.erase(waiting.begin() + best_i);
    }
    pending = waiting;
  }
  return q;
}

std::optional<Translations> SolveTranslations(const std::vector<PosePair>& pairs,
                                              const Eigen::Matrix3d& R_Z) {
  if (pairs.empty()) return std::nullopt;
  // Eliminating t_Z = mean(R_Ai) t_X - mean(d_i), d_i = R_Z t_Bi - t_Ai,
  // leaves sum_i (R_Ai - mean R_A)^T [(R_Ai - mean R_A) t_X - (d_i - mean d)] = 0.
  const double n = static_cast<double>(pairs.size());
  Eigen::Matrix3d mean_ra = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean_d = Eigen::Vector3d::Zero();
  for (const PosePair& pair : pairs) {
    mean_ra += pair.A.rotation / n;
    mean_d += (R_Z * pair.B.translation - pair.A.translation) / n;
  }
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const PosePair& pair : pairs) {
    const Eigen::Matrix3d dr = pair.A.rotation - mean_ra;
    const Eigen::Vector3d dd = R_Z * pair.B.translation - pair.A.translation - mean_d;
    normal += dr.transpose() * dr;
    rhs += dr.transpose() * dd;
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
  // The normal matrix is singular along an axis common to all relative
  // rotations of A; its scale is ~n.
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().cwiseAbs().minCoeff() > 1e-12 * n)) {
    return std::nullopt;
  }
  Translations t;
  t.t_X = ldlt.solve(rhs);
  t.t_Z = mean_ra * t.t_X - mean_d;
  return t;
}

CalibrationResult SolveZhuang(const Problem& problem, const ZhuangOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Failure(Status::kInvalidOptions, error);
  const std::vector<PosePair>& pairs = problem.pairs;
  Check check = CheckPairs(pairs, 3);
  if (check.ok()) check = CheckObservable(pairs, options.observability_tolerance_rad);
  if (!check.ok()) return Failure(check.status, check.message);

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
  CalibrationResult result;
  result.info["min_abs_scalar_a"] = min_abs_a0;
  result.info["scalar_z"] = y0;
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
  const std::optional<Translations> t = SolveTranslations(pairs, result.Z.rotation);
  if (!t) {
    return Failure(Status::kDegenerate,
                   "degenerate motion: the relative rotations of A share one axis; "
                   "the translations are not determined");
  }
  result.X.translation = t->t_X;
  result.Z.translation = t->t_Z;
  result.status = Status::kOk;
  return result;
}

}  // namespace axzb
