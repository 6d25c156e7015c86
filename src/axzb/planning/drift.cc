#include "axzb/planning/drift.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/noise.h"
#include "axzb/model/uncertainty.h"
#include "axzb/numerics/information.h"
#include "axzb/numerics/statistics.h"

namespace axzb {

namespace {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector12d = Eigen::Matrix<double, 12, 1>;

Check Invalid(const std::string& message) { return Check::Fail(Status::kInvalidInput, message); }

std::string Amount(double rotation_deg, double translation, const std::string& unit) {
  char text[96];
  std::snprintf(text, sizeof(text), "%.2f deg / %.2f%s%s", rotation_deg, translation,
                unit.empty() ? "" : " ", unit.c_str());
  return text;
}

ChangeTest TestBlock(const Vector12d& change, const Matrix12d& V, int start, double alpha) {
  ChangeTest t;
  t.change = change.segment<6>(start);
  t.covariance = V.block<6, 6>(start, start);
  t.rotation_deg = kDegPerRad * t.change.head<3>().norm();
  t.translation = t.change.tail<3>().norm();
  const InformationInverse<6> inverse = InvertInformation<6>(t.covariance);  // V_bb^-1
  t.statistic = inverse.singular ? 0.0 : t.change.dot(inverse.covariance * t.change);
  t.threshold = ChiSquareQuantile(6, 1.0 - alpha / 2.0);
  t.p_value = 1.0 - ChiSquareCdf(6, t.statistic);
  t.changed = t.statistic > t.threshold;
  return t;
}

}  // namespace

bool DriftOptions::IsValid(std::string* error) const {
  if (!(alpha > 0.0 && alpha < 1.0) || !(station_alpha > 0.0 && station_alpha < 1.0)) {
    *error = "drift options: alpha and station_alpha must be in (0, 1)";
    return false;
  }
  return true;
}

StatusOr<DriftReport> CheckDrift(const CalibrationEstimate& calibration,
                                 const std::vector<PosePair>& new_pairs,
                                 const DriftOptions& options) {
  DriftReport out;
  std::string error;
  if (!options.IsValid(&error)) {
    return Check::Fail(Status::kInvalidOptions, error);
  }
  Check check = CheckPairs(new_pairs, 1);
  if (check.ok()) check = CheckRigid(calibration.X, "X");
  if (check.ok()) check = CheckRigid(calibration.Z, "Z");
  if (check.ok()) check = CheckNoise(calibration.noise);
  if (check.ok() && !HasNoiseScale(calibration.noise)) {
    check = Invalid("noise: the check needs a noise model with at least one level above zero");
  }
  Matrix12d C = Matrix12d::Zero();
  if (check.ok() && calibration.covariance) {
    C = *calibration.covariance;
    const double scale = std::max(1e-300, C.cwiseAbs().maxCoeff());
    if (!C.allFinite() || (C - C.transpose()).cwiseAbs().maxCoeff() > 1e-6 * scale) {
      check = Invalid("uncertainty.covariance: must be a finite symmetric 12 x 12 matrix");
    } else {
      C = (0.5 * (C + C.transpose())).eval();
      const Eigen::SelfAdjointEigenSolver<Matrix12d> eig(C);
      if (eig.eigenvalues()(0) < -1e-9 * scale) {
        check = Invalid("uncertainty.covariance: must be positive semidefinite");
      }
    }
  }
  if (!check.ok()) {
    return check;
  }

  DriftReport& report = out;
  const size_t m = new_pairs.size();
  const double station_threshold_p = options.station_alpha / static_cast<double>(m);
  Matrix12d F = Matrix12d::Zero();
  Vector12d b = Vector12d::Zero();
  double sum_r2 = 0.0;
  for (size_t i = 0; i < m; ++i) {
    const PairLinearization lin = LinearizePair(new_pairs[i], calibration.X, calibration.Z);
    const Matrix6d S = ResidualCovariance(lin.noise_b_jacobian, calibration.noise);
    const Matrix6d Q = S + lin.jacobian * C * lin.jacobian.transpose();
    StationDrift s;
    s.mahalanobis_squared = lin.residual.dot(Eigen::LLT<Matrix6d>(Q).solve(lin.residual));
    s.p_value = 1.0 - ChiSquareCdf(6, s.mahalanobis_squared);
    s.consistent = s.p_value >= station_threshold_p;
    s.rotation_deg = kDegPerRad * lin.residual.head<3>().norm();
    s.translation = lin.residual.tail<3>().norm();
    report.stations.push_back(s);
    const WhitenedPair w = WhitenPair(new_pairs[i], calibration.X, calibration.Z, calibration.noise);
    F.noalias() += w.jacobian.transpose() * w.jacobian;
    b.noalias() += w.jacobian.transpose() * w.residual;
    sum_r2 += w.residual.squaredNorm();
  }
  // Joint: e^T (S + J C J^T)^-1 e = sum |r|^2 - b^T C (I + F C)^-1 b (Woodbury).
  const Matrix12d IFC = Matrix12d::Identity() + F * C;
  report.joint_statistic = std::max(0.0, sum_r2 - b.dot(C * IFC.lu().solve(b)));
  const int joint_dof = static_cast<int>(6 * m);
  report.joint_p_value = 1.0 - ChiSquareCdf(joint_dof, report.joint_statistic);

  // The GLS change (header); e = -J (delta - eps) + n.
  const InformationInverse<12> inverse = InvertInformation<12>(F);
  const std::string& unit = options.length_unit;
  if (!inverse.singular) {
    report.change_estimated = true;
    const Vector12d change = -(inverse.covariance * b);
    const Matrix12d V = inverse.covariance + C;
    report.X = TestBlock(change, V, 0, options.alpha);
    report.Z = TestBlock(change, V, 6, options.alpha);
    report.consistent = !report.X.changed && !report.Z.changed;
    if (report.consistent) {
      report.verdict = "consistent: the " + std::to_string(m) +
                       " new stations agree with the calibration (estimated change of X " +
                       Amount(report.X.rotation_deg, report.X.translation, unit) + ", of Z " +
                       Amount(report.Z.rotation_deg, report.Z.translation, unit) +
                       ", within the noise)";
    } else {
      std::string what;
      if (report.X.changed) {
        what = "X (the hand-eye transform: the camera or tool mount on the flange) has moved by about " +
               Amount(report.X.rotation_deg, report.X.translation, unit);
      }
      if (report.Z.changed) {
        if (!what.empty()) what += ", and ";
        what += "Z (the robot-world transform: the target, the fixed camera or the robot base) "
                "has moved by about " +
                Amount(report.Z.rotation_deg, report.Z.translation, unit);
      }
      report.verdict = "the calibration no longer holds: " + what + " since the calibration";
    }
  } else {
    report.consistent = report.joint_p_value >= options.alpha;
    report.verdict =
        std::string(report.consistent ? "consistent" : "the calibration no longer holds") +
        ": the " + std::to_string(m) +
        " new stations do not determine a change of X and Z (too few or too similar); the joint "
        "test of their residuals " +
        (report.consistent ? "finds nothing" : "rejects the calibration");
  }
  int flagged = 0;
  for (const StationDrift& s : report.stations) flagged += s.consistent ? 0 : 1;
  if (flagged > 0 && report.consistent) {
    report.verdict += "; but " + std::to_string(flagged) +
                      " station(s) disagree on their own (a wrong pose or detection?)";
  }
  return out;
}

}  // namespace axzb
