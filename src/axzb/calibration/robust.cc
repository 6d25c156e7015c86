#include "axzb/calibration/robust.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <Eigen/Cholesky>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/metrics.h"
#include "axzb/model/uncertainty.h"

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
  if (!(std::isfinite(loss_scale) && loss_scale > 0.0)) {
    *error = "robust: loss_scale must be a finite number > 0";
    return false;
  }
  return true;
}

double ChiSquare6Quantile(double p) {
  const auto cdf = [](double x) {
    return 1.0 - std::exp(-0.5 * x) * (1.0 + 0.5 * x + 0.125 * x * x);
  };
  double lo = 0.0, hi = 1.0;
  while (cdf(hi) < p) hi *= 2.0;
  for (int k = 0; k < 200 && hi - lo > 1e-14 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

bool IsExactNoise(const NoiseModel& noise) {
  return noise.A.rotation_rad == 0.0 && noise.A.translation == 0.0 &&
         noise.B.rotation_rad == 0.0 && noise.B.translation == 0.0;
}

std::vector<double> SquaredWhitenedResiduals(const std::vector<PosePair>& pairs,
                                             const Rigid3& X, const Rigid3& Z,
                                             const NoiseModel& noise) {
  std::vector<double> d2(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    const Matrix6d S = ResidualCovariance(NoiseBJacobian(pairs[i], X, Z), noise);
    const Vector6d e = PairError(pairs[i], X, Z);
    d2[i] = e.dot(Eigen::LLT<Matrix6d>(S).solve(e));
  }
  return d2;
}

namespace {

constexpr double kChiSquare3Median = 2.365973884375338;

NoiseModel IsotropicOnA(double rotation_rad, double translation, double length) {
  NoiseModel model;
  model.A.rotation_rad = std::max(rotation_rad, 1e-12);
  model.A.translation = std::max(translation, 1e-12 * length);
  return model;
}

// The RMS counterpart of MedianNoiseEstimate for the final classification:
// per component sum |e|^2 / (3 k - 6) over the k used pairs (12 parameters).
NoiseModel RmsNoiseEstimate(const std::vector<PosePair>& pairs, const Rigid3& X,
                            const Rigid3& Z, const std::vector<bool>& use) {
  double rot2 = 0.0, trans2 = 0.0;
  int k = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (!use[i]) continue;
    const Vector6d e = PairError(pairs[i], X, Z);
    rot2 += e.head<3>().squaredNorm();
    trans2 += e.tail<3>().squaredNorm();
    ++k;
  }
  const double dof = std::max(1.0, 3.0 * k - 6.0);
  return IsotropicOnA(std::sqrt(rot2 / dof), std::sqrt(trans2 / dof),
                      CharacteristicLength(pairs));
}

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
      : problem_(problem),
        threshold_(threshold),
        model_given_(problem.noise && !IsExactNoise(*problem.noise)) {}

  Hypothesis Score(const Rigid3& X, const Rigid3& Z) const {
    Hypothesis h;
    h.X = X;
    h.Z = Z;
    const NoiseModel model =
        model_given_ ? *problem_.noise : MedianNoiseEstimate(problem_.pairs, X, Z);
    const std::vector<double> d2 = SquaredWhitenedResiduals(problem_.pairs, X, Z, model);
    h.inliers.resize(d2.size());
    double msac = 0.0;
    for (size_t i = 0; i < d2.size(); ++i) {
      h.inliers[i] = d2[i] <= threshold_;
      msac += std::min(d2[i], threshold_);
    }
    h.score = model_given_ ? msac : model.A.rotation_rad * model.A.translation;
    if (!std::isfinite(h.score)) h.score = std::numeric_limits<double>::infinity();
    return h;
  }

 private:
  const Problem& problem_;
  const double threshold_;
  const bool model_given_;
};

// `kronecker` on the flagged pairs; nullopt-like failure as !ok().
CalibrationResult KroneckerOn(const Problem& problem, const std::vector<bool>& use,
                              const KroneckerOptions& options) {
  Problem sub;
  sub.pairs = Subset(problem.pairs, use);
  sub.noise = problem.noise;
  if (sub.pairs.size() < 3) return Failure(Status::kTooFewPairs, "fewer than 3 pairs");
  return SolveKronecker(sub, options);
}

}  // namespace

NoiseModel MedianNoiseEstimate(const std::vector<PosePair>& pairs, const Rigid3& X,
                               const Rigid3& Z, const std::vector<bool>& use) {
  std::vector<double> rot2, trans2;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (!use.empty() && !use[i]) continue;
    const Vector6d e = PairError(pairs[i], X, Z);
    rot2.push_back(e.head<3>().squaredNorm());
    trans2.push_back(e.tail<3>().squaredNorm());
  }
  if (rot2.empty()) return IsotropicOnA(0.0, 0.0, CharacteristicLength(pairs));
  return IsotropicOnA(std::sqrt(Median(rot2) / kChiSquare3Median),
                      std::sqrt(Median(trans2) / kChiSquare3Median),
                      CharacteristicLength(pairs));
}

CalibrationResult SolveRobust(Method method, const Problem& problem,
                              const SolverOptions& solver, const RobustOptions& options) {
  std::string error;
  if (!options.IsValid(&error) || !solver.IsValid(&error)) {
    return Failure(Status::kInvalidOptions, error);
  }
  const std::vector<PosePair>& pairs = problem.pairs;
  const int n = static_cast<int>(pairs.size());
  Check check = CheckPairs(pairs, std::max(kRobustMinPairs, GetMethodInfo(method).min_pairs));
  if (check.ok() && problem.noise) check = CheckNoise(*problem.noise);
  if (check.ok()) check = CheckObservable(pairs, solver.kronecker.observability_tolerance_rad);
  if (!check.ok()) {
    if (check.status == Status::kTooFewPairs) check.message = "robust: " + check.message;
    return Failure(check.status, check.message);
  }

  const double threshold = ChiSquare6Quantile(options.inlier_probability);
  const Scorer scorer(problem, threshold);
  Rng rng(options.seed);
  Hypothesis best;
  int samples = 0;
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
    const CalibrationResult h = KroneckerOn(problem, sample, solver.kronecker);
    if (!h.ok()) continue;
    Hypothesis candidate = scorer.Score(h.X, h.Z);
    if (!(candidate.score < best.score)) continue;
    for (int step = 0; step < options.local_steps; ++step) {
      const CalibrationResult refined = KroneckerOn(problem, candidate.inliers, solver.kronecker);
      if (!refined.ok()) break;
      Hypothesis better = scorer.Score(refined.X, refined.Z);
      if (!(better.score < candidate.score)) break;
      candidate = std::move(better);
    }
    best = std::move(candidate);
    const double k = Count(best.inliers);
    const double p_clean = Choose3(k) / Choose3(n);
    if (p_clean >= 1.0) break;
    if (p_clean > 0.0) {
      const double want = std::ceil(std::log(1.0 - options.confidence) / std::log1p(-p_clean));
      needed = static_cast<int>(std::clamp(want, double(options.min_samples), double(options.max_samples)));
    }
  }
  if (best.inliers.empty() || Count(best.inliers) < 3) {
    return Failure(Status::kDegenerate,
                   "robust: no consensus: no X, Z agrees with 3 or more of the " +
                       std::to_string(n) + " pairs within the noise (is the noise model too "
                       "small, or the convention wrong?)");
  }

  const bool model_given = problem.noise && !IsExactNoise(*problem.noise);
  MlOptions ml = solver.ml;
  ml.loss = options.loss;
  ml.loss_scale = options.loss_scale;
  const auto fit_on = [&](const std::vector<bool>& use, bool with_ml) {
    Problem sub;
    sub.pairs = Subset(pairs, use);
    sub.noise = problem.noise;
    CalibrationResult fit = with_ml ? SolveKronecker(sub, ml.start) : Solve(method, sub, solver);
    if (with_ml && fit.ok()) fit = RefineMl(sub, fit.X, fit.Z, ml);
    if (!fit.ok()) {
      fit.message = "robust: on the " + std::to_string(sub.pairs.size()) + " inlier pairs: " + fit.message;
    }
    return fit;
  };
  std::vector<bool> fitted = best.inliers, classified;
  CalibrationResult fit;
  NoiseModel model;
  int rounds = 0;
  while (rounds < options.refit_rounds) {
    ++rounds;
    fit = fit_on(fitted, true);
    if (!fit.ok()) return fit;
    model = model_given ? *problem.noise : RmsNoiseEstimate(pairs, fit.X, fit.Z, fitted);
    const std::vector<double> d2 = SquaredWhitenedResiduals(pairs, fit.X, fit.Z, model);
    classified.assign(n, false);
    for (int i = 0; i < n; ++i) classified[i] = d2[i] <= threshold;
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
  result.info["robust_inliers"] = inliers;
  result.info["robust_outliers"] = n - inliers;
  result.info["robust_samples"] = samples;
  result.info["robust_rounds"] = rounds;
  result.info["robust_threshold"] = threshold;
  result.info["robust_noise_estimated"] = model_given ? 0.0 : 1.0;
  if (!model_given) {
    result.info["robust_rotation_sigma_deg"] = model.A.rotation_rad * kDegPerRad;
    result.info["robust_translation_sigma"] = model.A.translation;
  }
  if (inliers < n) {
    std::string list;
    int listed = 0;
    for (int i = 0; i < n; ++i) {
      if (classified[i]) continue;
      if (listed == 10) {
        list += ", ...";
        break;
      }
      list += (listed++ ? ", pairs[" : "pairs[") + std::to_string(i) + "]";
    }
    result.warnings.push_back("robust: " + std::to_string(n - inliers) + " of " + std::to_string(n) +
                              " pairs judged outliers and left out: " + list);
  }
  if (2 * inliers < n) {
    result.warnings.push_back("robust: only " + std::to_string(inliers) + " of " + std::to_string(n) +
                              " pairs agree on X and Z: check the data, the convention and the "
                              "noise model before trusting this result");
  }
  return result;
}

}  // namespace axzb
