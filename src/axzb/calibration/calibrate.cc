#include "axzb/calibration/calibrate.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include <Eigen/LU>

#include "axzb/calibration/internal/diagnostics_core.h"
#include "axzb/calibration/internal/dispatch.h"
#include "axzb/calibration/internal/robust_core.h"
#include "axzb/certify/internal/core.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/metrics.h"
#include "axzb/numerics/statistics.h"

namespace axzb {

bool CalibrateOptions::IsValid(std::string* error) const {
  if (repeat < 1) {
    *error = "repeat must be at least 1";
    return false;
  }
  return solver.IsValid(error) && robust_options.IsValid(error) && diagnostics.IsValid(error) &&
         certify_options.IsValid(error);
}

namespace {

void Snap(Rigid3* pose) {
  if (OrthonormalityError(pose->rotation) > 1e-12) {
    pose->rotation = ProjectToSO3(pose->rotation);
  }
}

bool IsProperRigid(const Rigid3& t) {
  return t.rotation.allFinite() && t.translation.allFinite() &&
         OrthonormalityError(t.rotation) <= 1e-9 &&
         std::abs(t.rotation.determinant() - 1.0) <= 1e-9;
}

}  // namespace

CalibrationReport Calibrate(const Problem& problem, const CalibrateOptions& options) {
  CalibrationReport report;
  std::string error;
  if (!options.IsValid(&error)) {
    report.result = Failure(Status::kInvalidOptions, error);
    return report;
  }
  const MethodInfo& info = GetMethodInfo(options.method);
  Check check = options.robust ? internal::CheckRobustInput(options.method, problem)
                               : CheckPairs(problem.pairs, info.min_pairs);
  if (check.ok() && problem.noise) check = CheckNoise(*problem.noise);
  if (!check.ok()) {
    report.result = check;
    return report;
  }

  Problem prepared = problem;
  for (PosePair& pair : prepared.pairs) {
    if (options.invert_A) pair.A = pair.A.Inverse();
    if (options.invert_B) pair.B = pair.B.Inverse();
    Snap(&pair.A);
    Snap(&pair.B);
  }
  check = CheckObservable(prepared.pairs, internal::ObservabilityTolerance(options.method, options.solver));
  if (!check.ok()) {
    report.result = check;
    return report;
  }

  std::vector<double> seconds;
  for (int k = 0; k < options.repeat; ++k) {
    const auto start = std::chrono::steady_clock::now();
    report.result = options.robust ? internal::RobustCore(options.method, prepared, options.solver,
                                                          options.robust_options)
                                   : internal::SolveCore(options.method, prepared, options.solver);
    const auto stop = std::chrono::steady_clock::now();
    seconds.push_back(std::chrono::duration<double>(stop - start).count());
    if (!report.result.ok()) break;
  }
  report.solve_seconds = Median(seconds);

  CalibrationResult& result = report.result;
  if (!result.ok()) return report;
  if (!IsProperRigid(result.X) || !IsProperRigid(result.Z)) {
    result = Failure(Status::kNoConvergence,
                     std::string(info.name) +
                         " returned a non-finite or improper X or Z; no solution");
    return report;
  }
  result.residuals = PairResiduals(prepared.pairs, result.X, result.Z);

  DiagnosticsOptions diagnostics = options.diagnostics;
  diagnostics.use = result.inliers.value_or(std::vector<bool>());
  diagnostics.inverted_A = options.invert_A;
  diagnostics.inverted_B = options.invert_B;
  report.diagnostics = internal::DiagnosticsCore(prepared, result.X, result.Z, diagnostics);
  result.warnings.insert(result.warnings.end(), report.diagnostics.warnings.begin(),
                         report.diagnostics.warnings.end());

  if (options.certify) {
    Problem used = prepared;
    if (result.inliers) {
      used.pairs.clear();
      for (size_t i = 0; i < prepared.pairs.size(); ++i) {
        if ((*result.inliers)[i]) used.pairs.push_back(prepared.pairs[i]);
      }
    }
    const StatusOr<Certificate> certificate =
        internal::CertifyCore(used, result.X, result.Z, options.certify_options);
    if (!certificate.ok()) {
      result = certificate.check;
      return report;
    }
    report.certificate = certificate.value;
  }
  return report;
}

}  // namespace axzb
