#include "axzb/planning/incremental.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/noise.h"
#include "axzb/numerics/information.h"

namespace axzb {

namespace {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector12d = Eigen::Matrix<double, 12, 1>;

// X (+) delta, Z (+) delta (the perturbation of docs/formats.md).
void PerturbXZ(const Rigid3& X0, const Rigid3& Z0, const Vector12d& delta, Rigid3* X, Rigid3* Z) {
  *X = Rigid3(X0.rotation * ExpSO3(delta.segment<3>(0)), X0.translation + delta.segment<3>(3));
  *Z = Rigid3(Z0.rotation * ExpSO3(delta.segment<3>(6)), Z0.translation + delta.segment<3>(9));
}

Check CheckModel(const NoiseModel& noise) {
  Check check = CheckNoise(noise);
  if (check.ok() && !HasNoiseScale(noise)) {
    check = Check::Fail(Status::kInvalidInput,
                        "noise: incremental calibration needs a noise model with a level above zero");
  }
  return check;
}

}  // namespace

bool IncrementalOptions::IsValid(std::string* error) const {
  if (max_iterations < 1 || !(step_tolerance > 0.0)) {
    *error = "incremental options: need max_iterations >= 1 and step_tolerance > 0";
    return false;
  }
  return ml.IsValid(error);
}

StatusOr<IncrementalCalibration> IncrementalCalibration::Start(const Problem& problem,
                                                               const IncrementalOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Check::Fail(Status::kInvalidOptions, error);
  if (!problem.noise) {
    return Check::Fail(Status::kInvalidInput, "noise: incremental calibration needs a noise model");
  }
  if (const Check model = CheckModel(*problem.noise); !model.ok()) return model;
  const Solution<MlSummary> ml = SolveMl(problem, options.ml);
  if (!ml.ok()) return ml.check();
  IncrementalCalibration s;
  s.X_ = ml.X;
  s.Z_ = ml.Z;
  s.noise_ = *problem.noise;
  s.pairs_ = problem.pairs;
  s.options_ = options;
  s.information_ = InformationMatrix(s.pairs_, s.X_, s.Z_, s.noise_);
  return s;
}

StatusOr<IncrementalCalibration> IncrementalCalibration::FromCalibration(
    const Rigid3& X, const Rigid3& Z, const NoiseModel& noise,
    const Eigen::Matrix<double, 12, 12>& information, const IncrementalOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Check::Fail(Status::kInvalidOptions, error);
  Check check = CheckRigid(X, "X");
  if (check.ok()) check = CheckRigid(Z, "Z");
  if (check.ok()) check = CheckModel(noise);
  if (check.ok() && (!information.allFinite() ||
                     (information - information.transpose()).norm() >
                         1e-9 * std::max(1.0, information.norm()))) {
    check = Check::Fail(Status::kInvalidInput, "information: must be finite and symmetric");
  }
  if (!check.ok()) return check;
  IncrementalCalibration s;
  s.X_ = X;
  s.Z_ = Z;
  s.noise_ = noise;
  s.information_ = 0.5 * (information + information.transpose());
  s.has_all_pairs_ = false;
  s.options_ = options;
  return s;
}

StatusOr<IncrementalCalibration> IncrementalCalibration::FromCovariance(
    const Rigid3& X, const Rigid3& Z, const NoiseModel& noise,
    const Eigen::Matrix<double, 12, 12>& covariance, const IncrementalOptions& options) {
  // The inversion is symmetric: the "covariance" of C is F.
  const InformationInverse<12> inverse = InvertInformation<12>(covariance);
  if (inverse.singular) return Failure(Status::kInvalidInput, "covariance: singular");
  return FromCalibration(X, Z, noise, inverse.covariance, options);
}

Check IncrementalCalibration::Add(const std::vector<PosePair>& pairs) {
  Check check = CheckPairs(pairs, 1);
  if (!check.ok()) return check;
  // Gauss-Newton on delta^T F delta + sum_j |r_j|^2 (header).
  Vector12d delta = Vector12d::Zero();
  Rigid3 X = X_, Z = Z_;
  steps_ = 0;
  for (int it = 0; it < options_.max_iterations; ++it) {
    Matrix12d H = information_;
    Vector12d g = information_ * delta;
    for (const PosePair& pair : pairs) {
      const WhitenedPair w = WhitenPair(pair, X, Z, noise_);
      H.noalias() += w.jacobian.transpose() * w.jacobian;
      g.noalias() += w.jacobian.transpose() * w.residual;
    }
    const Eigen::LLT<Matrix12d> llt(H);
    if (llt.info() != Eigen::Success || !UncertaintyFromInformation(H).ok()) {
      return Check::Fail(Status::kDegenerate,
                         "the stations so far do not determine X and Z (singular information)");
    }
    const Vector12d step = -llt.solve(g);
    delta += step;
    PerturbXZ(X_, Z_, delta, &X, &Z);
    ++steps_;
    if (step.dot(H * step) < options_.step_tolerance * options_.step_tolerance) break;
  }
  X_ = X;
  Z_ = Z;
  information_ += InformationMatrix(pairs, X_, Z_, noise_);
  pairs_.insert(pairs_.end(), pairs.begin(), pairs.end());
  return Check::Ok();
}

Check IncrementalCalibration::Polish() {
  if (!has_all_pairs_) {
    return Check::Fail(Status::kInvalidInput,
                       "polish: the state was started from a calibration whose pairs it does not have");
  }
  Problem problem;
  problem.pairs = pairs_;
  problem.noise = noise_;
  const Solution<MlSummary> ml = RefineMl(problem, X_, Z_, options_.ml);
  if (!ml.ok()) return Check::Fail(ml.status, ml.message);
  X_ = ml.X;
  Z_ = ml.Z;
  information_ = InformationMatrix(pairs_, X_, Z_, noise_);
  return Check::Ok();
}

}  // namespace axzb
