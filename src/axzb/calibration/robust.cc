#include "axzb/calibration/robust.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "axzb/calibration/internal/dispatch.h"
#include "axzb/calibration/internal/robust_core.h"
#include "axzb/calibration/internal/text.h"
#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/noise.h"
#include "axzb/model/residual.h"
#include "axzb/numerics/statistics.h"
#include "axzb/solvers/internal/cores.h"

namespace axzb {

bool RobustOptions::IsValid(std::string* error) const {
  if (!(inlier_probability > 0.5 && inlier_probability < 1.0)) {
    *error = "robust: inlier_probability must be in (0.5, 1)";
    return false;
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    *error = "robust: confidence must be in (0, 1)";
    return false;
  }
  if (min_samples < 1 || max_samples < min_samples) {
    *error = "robust: need 1 <= min_samples <= max_samples";
    return false;
  }
  if (local_steps < 0 || refit_rounds < 1) {
    *error = "robust: local_steps must be >= 0 and refit_rounds >= 1";
    return false;
  }
  if (!(min_sample_rotation_deg >= 0.0 && min_sample_rotation_deg < 180.0 && min_sample_axis_deg >= 0.0 &&
        min_sample_axis_deg <= 90.0)) {
    *error = "robust: need 0 <= min_sample_rotation_deg < 180 and 0 <= min_sample_axis_deg <= 90";
    return false;
  }
  if (!(std::isfinite(loss_scale) && loss_scale > 0.0)) {
    *error = "robust: loss_scale must be a finite number > 0";
    return false;
  }
  return true;
}

namespace {

std::vector<PosePair> Subset(const std::vector<PosePair>& pairs, const std::vector<bool>& use) {
  std::vector<PosePair> out;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (use[i]) out.push_back(pairs[i]);
  }
  return out;
}

int Count(const std::vector<bool>& flags) {
  return static_cast<int>(std::count(flags.begin(), flags.end(), true));
}

double Choose3(double n) { return n * (n - 1.0) * (n - 2.0) / 6.0; }

struct Hypothesis {
  Rigid3 X, Z;
  double score = std::numeric_limits<double>::infinity();
  std::vector<bool> inliers;
};

// Scores (X, Z) on every pair (header, step 2) and classifies them.
class Scorer {
 public:
  Scorer(const Problem& problem, double threshold)
      : problem_(problem), threshold_(threshold), given_(GivenNoise(problem)) {}

  Hypothesis Score(const Rigid3& X, const Rigid3& Z) const {
    Hypothesis h;
    h.X = X;
    h.Z = Z;
    const NoiseModel model = given_ ? *given_ : MedianNoiseEstimate(problem_.pairs, X, Z);
    const std::vector<double> d2 = SquaredWhitenedResiduals(problem_.pairs, X, Z, model);
    h.inliers.resize(d2.size());
    double msac = 0.0;
    for (size_t i = 0; i < d2.size(); ++i) {
      h.inliers[i] = d2[i] <= threshold_;
      msac += std::min(d2[i], threshold_);
    }
    h.score = given_ ? msac : model.A.rotation_rad * model.A.translation;
    if (!std::isfinite(h.score)) h.score = std::numeric_limits<double>::infinity();
    return h;
  }

 private:
  const Problem& problem_;
  const double threshold_;
  const std::optional<NoiseModel> given_;
};

// The motion test of the sample and the consensus (header, step 1): the
// rotations r_i = Log(R_B0^T R_Bi) of the flagged stations relative to the
// first; `largest` the largest |r_i|, `axis` the largest angle (folded into
// [0, 90 deg]) between its axis and that of any other r_j of at least
// `min_rotation_rad`. Rotations about one axis give axis = 0 (all r_i are
// parallel exactly when every relative rotation is about one axis).
struct MotionSpan {
  double largest = 0.0, axis = 0.0;
};

MotionSpan SpanOf(const std::vector<PosePair>& pairs, const std::vector<bool>& use, double min_rotation_rad) {
  MotionSpan span;
  std::vector<Eigen::Vector3d> r;
  const Eigen::Matrix3d* first = nullptr;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (!use[i]) continue;
    if (first == nullptr) {
      first = &pairs[i].B.rotation;
      continue;
    }
    r.push_back(LogSO3(first->transpose() * pairs[i].B.rotation));
  }
  size_t a = 0;
  for (size_t j = 0; j < r.size(); ++j) {
    if (r[j].norm() > r[a].norm()) a = j;
  }
  if (r.empty()) return span;
  span.largest = r[a].norm();
  if (span.largest < min_rotation_rad) return span;
  const Eigen::Vector3d axis_a = r[a] / span.largest;
  for (const Eigen::Vector3d& v : r) {
    if (v.norm() < min_rotation_rad) continue;
    const double c = std::min(1.0, std::abs(axis_a.dot(v.normalized())));
    span.axis = std::max(span.axis, std::acos(c));
  }
  return span;
}

// The sample and consensus thresholds (header, step 1): the options', at
// most half of what the whole data offer.
struct MotionThresholds {
  double rotation_rad = 0.0, axis_rad = 0.0;
  bool Determine(const std::vector<PosePair>& pairs, const std::vector<bool>& use) const {
    const MotionSpan span = SpanOf(pairs, use, rotation_rad);
    return span.largest >= rotation_rad && span.axis >= axis_rad;
  }
};

MotionThresholds ThresholdsFor(const std::vector<PosePair>& pairs, const RobustOptions& options) {
  const std::vector<bool> all(pairs.size(), true);
  MotionThresholds t;
  t.rotation_rad = std::min(options.min_sample_rotation_deg * kRadPerDeg, 0.5 * SpanOf(pairs, all, 0.0).largest);
  t.axis_rad = std::min(options.min_sample_axis_deg * kRadPerDeg, 0.5 * SpanOf(pairs, all, t.rotation_rad).axis);
  return t;
}

// `kronecker` on the flagged pairs (validated here: a subset of valid pairs
// may still be degenerate); a failure as !ok().
Solution<KroneckerSummary> KroneckerOn(const Problem& problem, const std::vector<bool>& use,
                                       const KroneckerOptions& options) {
  Problem sub;
  sub.pairs = Subset(problem.pairs, use);
  sub.noise = problem.noise;
  if (sub.pairs.size() < 3) return Failure(Status::kTooFewPairs, "fewer than 3 pairs");
  const Check check = CheckObservable(sub.pairs, options.observability_tolerance_rad);
  if (!check.ok()) return check;
  return internal::KroneckerCore(sub, options);
}

// The scale c >= 1 of the whitened residuals under the consensus's fit
// (header, step 6): the median of d_i^2 over every pair against the median
// of a chi-square-6, so that c = 1 when the noise model holds.
double ConsensusScale(const std::vector<double>& d2) {
  const double c = Median(d2) / ChiSquareQuantile(6, 0.5);
  return std::isfinite(c) ? std::max(1.0, c) : 1.0;
}

}  // namespace

Check internal::CheckRobustInput(Method method, const Problem& problem) {
  Check check = CheckPairs(problem.pairs, std::max(kRobustMinPairs, GetMethodInfo(method).min_pairs));
  if (check.status == Status::kTooFewPairs) check.message = "robust: " + check.message;
  return check;
}

CalibrationResult SolveRobust(Method method, const Problem& problem,
                              const SolverOptions& solver, const RobustOptions& options) {
  std::string error;
  if (!options.IsValid(&error) || !solver.IsValid(&error)) {
    return Failure(Status::kInvalidOptions, error);
  }
  Check check = internal::CheckRobustInput(method, problem);
  if (check.ok()) {
    check = CheckProblem(problem, 0, internal::ObservabilityTolerance(method, solver));
  }
  if (!check.ok()) return check;
  return internal::RobustCore(method, problem, solver, options);
}

CalibrationResult internal::RobustCore(Method method, const Problem& problem,
                                       const SolverOptions& solver, const RobustOptions& options) {
  const std::vector<PosePair>& pairs = problem.pairs;
  const int n = static_cast<int>(pairs.size());

  const double threshold = ChiSquareQuantile(6, options.inlier_probability);
  const Scorer scorer(problem, threshold);
  const MotionThresholds motion = ThresholdsFor(pairs, options);
  Rng rng(options.seed);
  Hypothesis best;
  int samples = 0;
  // A hypothesis, refined on its inliers (step 3), replaces the best one
  // when it scores lower and its inliers determine X and Z (step 2).
  const auto offer = [&](Hypothesis candidate) {
    if (!(candidate.score < best.score) || !motion.Determine(pairs, candidate.inliers)) return false;
    for (int step = 0; step < options.local_steps; ++step) {
      const Solution<KroneckerSummary> refined =
          KroneckerOn(problem, candidate.inliers, solver.kronecker);
      if (!refined.ok()) break;
      Hypothesis better = scorer.Score(refined.X, refined.Z);
      if (!(better.score < candidate.score) || !motion.Determine(pairs, better.inliers)) break;
      candidate = std::move(better);
    }
    best = std::move(candidate);
    return true;
  };
  for (int needed = options.min_samples; samples < needed && samples < options.max_samples;) {
    ++samples;
    std::vector<bool> sample(n, false);
    for (int drawn = 0; drawn < 3;) {
      const int i = std::min(n - 1, static_cast<int>(rng.Uniform() * n));
      if (!sample[i]) {
        sample[i] = true;
        ++drawn;
      }
    }
    if (!motion.Determine(pairs, sample)) continue;
    const Solution<KroneckerSummary> h = KroneckerOn(problem, sample, solver.kronecker);
    if (!h.ok() || !offer(scorer.Score(h.X, h.Z))) continue;
    const double k = Count(best.inliers);
    const double p_clean = Choose3(k) / Choose3(n);
    if (p_clean >= 1.0) break;
    if (p_clean > 0.0) {
      const double want = std::ceil(std::log(1.0 - options.confidence) / std::log1p(-p_clean));
      needed = static_cast<int>(std::clamp(want, double(options.min_samples), double(options.max_samples)));
    }
  }
  // The plain fit on every pair (step 5's fit without a robust loss) keeps
  // every pair it explains as well as the best consensus does.
  {
    MlOptions plain_options = solver.ml;
    plain_options.compute_uncertainty = false;
    const Solution<MlSummary> plain = internal::MlCore(problem, plain_options);
    if (plain.ok()) {
      Hypothesis candidate = scorer.Score(plain.X, plain.Z);
      if (best.inliers.empty() || Count(candidate.inliers) >= Count(best.inliers)) {
        Hypothesis sampled = std::move(best);
        best = Hypothesis();
        if (!offer(std::move(candidate))) best = std::move(sampled);
      }
    }
  }
  if (best.inliers.empty() || Count(best.inliers) < 3) {
    return Failure(Status::kDegenerate,
                   "robust: no consensus: no X, Z agrees with 3 or more of the " +
                       std::to_string(n) + " pairs within the noise (is the noise model too "
                       "small, or the convention wrong?)");
  }

  const std::optional<NoiseModel> given = GivenNoise(problem);
  MlOptions ml = solver.ml;
  ml.loss = options.loss;
  ml.loss_scale = options.loss_scale;
  // A subset of valid pairs is valid, but may be degenerate or too small.
  const auto fit_on = [&](const std::vector<bool>& use, bool with_ml) -> CalibrationResult {
    Problem sub;
    sub.pairs = Subset(pairs, use);
    sub.noise = problem.noise;
    const Method fitted = with_ml ? Method::kMl : method;
    CalibrationResult fit;
    Check check = CheckPairs(sub.pairs, GetMethodInfo(fitted).min_pairs);
    if (check.ok()) check = CheckObservable(sub.pairs, internal::ObservabilityTolerance(fitted, solver));
    if (!check.ok()) {
      fit = check;
    } else if (with_ml) {
      const Solution<KroneckerSummary> start = KroneckerCore(sub, ml.start);
      fit = start.ok() ? CalibrationResult(RefineMlCore(sub, start.X, start.Z, ml))
                       : CalibrationResult(Failure(start.status, start.message));
    } else {
      fit = SolveCore(method, sub, solver);
    }
    if (!fit.ok()) {
      fit.message = "robust: on the " + std::to_string(sub.pairs.size()) + " inlier pairs: " + fit.message;
    }
    return fit;
  };
  std::vector<bool> fitted = best.inliers, classified;
  CalibrationResult fit;
  NoiseModel model;
  double scale = 1.0;
  int rounds = 0;
  while (rounds < options.refit_rounds) {
    ++rounds;
    fit = fit_on(fitted, true);
    if (!fit.ok()) return fit;
    model = given ? *given : EstimateNoise(pairs, fit.X, fit.Z, fitted);
    const std::vector<double> d2 = SquaredWhitenedResiduals(pairs, fit.X, fit.Z, model);
    scale = ConsensusScale(d2);
    classified.assign(n, false);
    for (int i = 0; i < n; ++i) classified[i] = d2[i] <= threshold * scale;
    if (classified == fitted || Count(classified) < 3) break;
    fitted = classified;
  }
  if (Count(classified) < 3) {
    return Failure(Status::kDegenerate,
                   "robust: no consensus: the fit on the inliers agrees with fewer than 3 of the " +
                       std::to_string(n) + " pairs within the noise");
  }
  if (method != Method::kMl || classified != fitted) {
    fit = fit_on(classified, method == Method::kMl);
    if (!fit.ok()) return fit;
  }

  CalibrationResult result = fit;
  result.inliers = classified;
  const int inliers = Count(classified);
  RobustSummary& summary = result.robust.emplace();
  summary.inliers = inliers;
  summary.outliers = n - inliers;
  summary.samples = samples;
  summary.rounds = rounds;
  summary.threshold = threshold * scale;
  summary.scale = scale;
  summary.noise_estimated = !given;
  if (!given) {
    summary.rotation_sigma_deg = model.A.rotation_rad * kDegPerRad;
    summary.translation_sigma = model.A.translation;
  }
  if (inliers < n) {
    std::vector<std::string> outliers;
    for (int i = 0; i < n; ++i) {
      if (!classified[i]) outliers.push_back("pairs[" + std::to_string(i) + "]");
    }
    result.warnings.push_back("robust: " + std::to_string(n - inliers) + " of " + std::to_string(n) +
                              " pairs judged outliers and left out: " + internal::ListFirst(outliers));
  }
  if (2 * inliers < n) {
    result.warnings.push_back("robust: only " + std::to_string(inliers) + " of " + std::to_string(n) +
                              " pairs agree on X and Z: check the data, the convention and the "
                              "noise model before trusting this result");
  }
  return result;
}

}  // namespace axzb
