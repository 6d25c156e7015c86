#include "axzb/calibration/calibrate.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <Eigen/LU>

#include "axzb/calibration/internal/diagnostics_core.h"
#include "axzb/calibration/internal/dispatch.h"
#include "axzb/calibration/internal/robust_core.h"
#include "axzb/certify/internal/core.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/metrics.h"
#include "axzb/model/noise.h"
#include "axzb/model/observability.h"
#include "axzb/model/uncertainty.h"
#include "axzb/solvers/internal/cores.h"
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

namespace {

Check Validate(const Problem& problem, const CalibrateOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Failure(Status::kInvalidOptions, error);
  const MethodInfo& info = GetMethodInfo(options.method);
  Check check = options.robust ? internal::CheckRobustInput(options.method, problem)
                               : CheckPairs(problem.pairs, info.min_pairs);
  if (check.ok() && problem.noise) check = CheckNoise(*problem.noise);
  return check;
}

// Conventions applied, rotations snapped (steps 2 and 3).
Problem PrepareForSolve(const Problem& problem, const CalibrateOptions& options) {
  Problem prepared = problem;
  for (PosePair& pair : prepared.pairs) {
    if (options.invert_A) pair.A = pair.A.Inverse();
    if (options.invert_B) pair.B = pair.B.Inverse();
    Snap(&pair.A);
    Snap(&pair.B);
  }
  return prepared;
}

// Step 4, `repeat` times; the median time of one solve.
CalibrationResult SolveTimed(const Problem& prepared, const CalibrateOptions& options, double* seconds) {
  std::vector<double> times;
  CalibrationResult result;
  for (int k = 0; k < options.repeat; ++k) {
    const auto start = std::chrono::steady_clock::now();
    result = options.robust ? internal::RobustCore(options.method, prepared, options.solver,
                                                   options.robust_options)
                            : internal::SolveCore(options.method, prepared, options.solver);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (!result.ok()) break;
  }
  *seconds = Median(times);
  return result;
}

Problem UsedPairs(const Problem& prepared, const CalibrationResult& result) {
  Problem used = prepared;
  if (!result.inliers) return used;
  used.pairs.clear();
  for (size_t i = 0; i < prepared.pairs.size(); ++i) {
    if ((*result.inliers)[i]) used.pairs.push_back(prepared.pairs[i]);
  }
  return used;
}

// The maximum-likelihood estimate on the used pairs (the method's result
// when it is ml), with its noise model: what steps 8 and 9 judge by.
struct Reference {
  bool ok = false;
  Check failure;  // why ml failed, when it did
  Rigid3 X, Z;
  NoiseModel noise;
};

Reference ReferenceOf(const Problem& used, const CalibrationResult& result, const CalibrateOptions& options) {
  Reference ref;
  Solution<MlSummary> ml;
  if (options.method == Method::kMl) {
    ref.X = result.X;
    ref.Z = result.Z;
  } else {
    MlOptions ml_options = options.solver.ml;
    ml_options.compute_uncertainty = false;
    ml = internal::MlCore(used, ml_options);
    if (!ml.ok()) {
      ref.failure = Failure(ml.status, ml.message);
      return ref;
    }
    ref.X = ml.X;
    ref.Z = ml.Z;
  }
  const std::optional<NoiseModel> given = GivenNoise(used);
  ref.noise = given ? *given : EstimateNoise(used.pairs, ref.X, ref.Z);
  ref.ok = true;
  return ref;
}

// Step 8: a direction of X or Z the data leave undetermined is an error,
// judged at the maximum-likelihood estimate when there is one.
Check RequireDetermined(const Problem& used, const Reference& ref, const CalibrationResult& result,
                        const Diagnostics& diagnostics, const CalibrateOptions& options) {
  // Three pairs without a noise model: the residuals do not tell the noise
  // (a fit can put all of it on the rotations), so the information cannot
  // judge; Calibrate warns instead.
  if (!GivenNoise(used) && used.pairs.size() <= 3) return Check::Ok();
  const Check check = ref.ok ? CheckDetermined(used.pairs, ref.X, ref.Z, ref.noise, options.diagnostics.limits)
                             : CheckDetermined(used.pairs, result.X, result.Z, diagnostics.noise,
                                               options.diagnostics.limits);
  if (check.ok()) return check;
  return Failure(Status::kDegenerate, std::string(MethodToString(options.method)) + ": " + check.message);
}

// Step 9: a method whose answer lies far outside the maximum-likelihood
// estimate's uncertainty is named, with the method to use instead.
void CompareWithReference(const Problem& used, const Reference& ref, const CalibrateOptions& options,
                          CalibrationResult* result) {
  if (!ref.ok || options.method == Method::kMl) return;
  Eigen::Matrix<double, 12, 1> d;
  d << LogSO3(ref.X.rotation.transpose() * result->X.rotation), result->X.translation - ref.X.translation,
      LogSO3(ref.Z.rotation.transpose() * result->Z.rotation), result->Z.translation - ref.Z.translation;
  const double d2 = d.dot(InformationMatrix(used.pairs, ref.X, ref.Z, ref.noise) * d);
  if (!(d2 > ChiSquareQuantile(12, kDisagreementProbability))) return;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.3g", std::sqrt(d2));
  result->warnings.push_back(std::string(MethodToString(options.method)) + ": X and Z lie " + buffer +
                             " standard deviations from the maximum-likelihood estimate on these data "
                             "(the method ignores the noise model, or stopped in a poor solution); use " +
                             OptionWithValue("method", "ml", options.caller));
}

}  // namespace

CalibrationReport Calibrate(const Problem& problem, const CalibrateOptions& options) {
  CalibrationReport report;
  CalibrationResult& result = report.result;
  if (const Check check = Validate(problem, options); !check.ok()) {
    result = check;
    return report;
  }
  const Problem prepared = PrepareForSolve(problem, options);
  const Check observable =
      CheckObservable(prepared.pairs, internal::ObservabilityTolerance(options.method, options.solver));
  if (!observable.ok()) {
    result = observable;
    return report;
  }
  result = SolveTimed(prepared, options, &report.solve_seconds);
  if (!result.ok()) return report;
  if (!IsProperRigid(result.X) || !IsProperRigid(result.Z)) {
    result = Failure(Status::kNoConvergence, std::string(GetMethodInfo(options.method).name) +
                                                 " returned a non-finite or improper X or Z; no solution");
    return report;
  }
  result.residuals = PairResiduals(prepared.pairs, result.X, result.Z);

  const Problem used = UsedPairs(prepared, result);
  const Reference reference = ReferenceOf(used, result, options);
  if (reference.failure.status == Status::kDegenerate) {
    // The data, not the method, are at fault: said in the method's name.
    const std::string& why = reference.failure.message;
    const std::string ml_prefix = "ml: ";
    result = Failure(Status::kDegenerate,
                     std::string(MethodToString(options.method)) + ": " +
                         (why.compare(0, ml_prefix.size(), ml_prefix) == 0 ? why.substr(ml_prefix.size()) : why));
    return report;
  }
  DiagnosticsOptions diagnostics = options.diagnostics;
  diagnostics.use = result.inliers.value_or(std::vector<bool>());
  diagnostics.inverted_A = options.invert_A;
  diagnostics.inverted_B = options.invert_B;
  diagnostics.caller = options.caller;
  if (reference.ok) {
    diagnostics.information_X = reference.X;
    diagnostics.information_Z = reference.Z;
    diagnostics.information_noise = reference.noise;
  }
  report.diagnostics = internal::DiagnosticsCore(prepared, result.X, result.Z, diagnostics);
  result.warnings.insert(result.warnings.end(), report.diagnostics.warnings.begin(),
                         report.diagnostics.warnings.end());
  if (!GivenNoise(used) && used.pairs.size() <= 3) {
    result.warnings.push_back(
        "3 pairs without a noise model: the residuals cannot tell the noise apart from the fit, so the "
        "uncertainty and whether X and Z are determined are not judged; give a noise model or use 4 "
        "or more stations");
  }
  if (const Check determined = RequireDetermined(used, reference, result, report.diagnostics, options);
      !determined.ok()) {
    result = determined;
    return report;
  }
  CompareWithReference(used, reference, options, &result);

  if (options.certify) {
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
