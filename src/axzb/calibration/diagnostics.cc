#include "axzb/calibration/diagnostics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "axzb/calibration/internal/diagnostics_core.h"
#include "axzb/calibration/internal/text.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/metrics.h"
#include "axzb/model/noise.h"
#include "axzb/model/observability.h"
#include "axzb/model/residual.h"
#include "axzb/model/uncertainty.h"
#include "axzb/numerics/information.h"
#include "axzb/numerics/statistics.h"
#include "axzb/solvers/internal/cores.h"

namespace axzb {

bool DiagnosticsOptions::IsValid(std::string* error) const {
  const double ratios[] = {min_rotation_deg, max_axis_ratio, outlier_ratio, noise_ratio,
                           convention_ratio};
  for (double r : ratios) {
    if (!(std::isfinite(r) && r > 0.0)) {
      *error = "diagnostics: thresholds must be finite numbers > 0";
      return false;
    }
  }
  if (min_pairs < 3) {
    *error = "diagnostics: min_pairs must be at least 3";
    return false;
  }
  if (!(outlier_probability > 0.5 && outlier_probability < 1.0)) {
    *error = "diagnostics: outlier_probability must be in (0.5, 1)";
    return false;
  }
  return kronecker.IsValid(error);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Fmt(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, v);
  return buffer;
}

std::string AxisText(const Eigen::Vector3d& a) {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), "[%.2f, %.2f, %.2f]", a.x(), a.y(), a.z());
  return buffer;
}

// A unit vector with its largest component positive, so that signs of
// eigenvectors do not depend on the eigen solver.
Eigen::Vector3d Canonical(const Eigen::Vector3d& v) {
  int k = 0;
  v.cwiseAbs().maxCoeff(&k);
  return v(k) < 0.0 ? Eigen::Vector3d(-v) : v;
}

void MeasureMotion(const std::vector<PosePair>& used, Diagnostics* d) {
  std::vector<Eigen::Matrix3d> flange_rotations;
  for (const PosePair& pair : used) flange_rotations.push_back(pair.B.rotation);
  const MotionSummary motion = SummarizeMotion(flange_rotations);
  d->max_relative_rotation_deg = motion.max_relative_rotation_deg;
  d->min_relative_rotation_deg = motion.min_relative_rotation_deg;
  d->rotation_spread_deg = motion.rotation_spread_deg;
  d->axis_spread_deg = motion.axis_spread_deg;
  d->dominant_axis = motion.dominant_axis;
}

RotationDetermination Determination(const Eigen::Matrix3d& C_w) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C_w);
  RotationDetermination r;
  const double worst = std::max(eig.eigenvalues()(2), 0.0), best = std::max(eig.eigenvalues()(0), 0.0);
  r.worst_sigma_deg = kDegPerRad * std::sqrt(worst);
  r.best_sigma_deg = kDegPerRad * std::sqrt(best);
  r.worst_axis = Canonical(eig.eigenvectors().col(2));
  r.ratio = best > 0.0 ? std::sqrt(worst / best) : kInf;
  return r;
}

void MeasureInformation(const std::vector<PosePair>& used, const Rigid3& X, const Rigid3& Z,
                        const NoiseModel& noise, Diagnostics* d) {
  const InformationInverse<12> inverse = InvertInformation(InformationMatrix(used, X, Z, noise));
  d->information_condition = inverse.condition;
  if (inverse.singular) return;
  d->X = Determination(inverse.covariance.block<3, 3>(0, 0));
  d->Z = Determination(inverse.covariance.block<3, 3>(6, 6));
}

// sqrt(median(|e_rot|^2 + |e_t|^2 / L^2)) of `kronecker` on `pairs`
// (valid, as the inverse of valid poses; a degenerate system fails).
double ConventionScore(const Problem& problem, const KroneckerOptions& options, double length) {
  const Solution<KroneckerSummary> fit = internal::KroneckerCore(problem, options);
  if (!fit.ok()) return kInf;
  std::vector<double> s;
  for (const PosePair& pair : problem.pairs) {
    const Vector6d e = PairError(pair, fit.X, fit.Z);
    s.push_back(e.head<3>().squaredNorm() + e.tail<3>().squaredNorm() / (length * length));
  }
  return std::sqrt(Median(s));
}

std::string ConventionAdvice(char side, bool already) {
  const std::string option = std::string("--invert-") + side;
  return already ? "drop " + option : "try " + option;
}

}  // namespace

StatusOr<Diagnostics> ComputeDiagnostics(const Problem& problem, const Rigid3& X,
                                         const Rigid3& Z, const DiagnosticsOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Check::Fail(Status::kInvalidOptions, error);
  const std::vector<PosePair>& pairs = problem.pairs;
  Check check = CheckPairs(pairs, 3);
  if (check.ok() && problem.noise) check = CheckNoise(*problem.noise);
  if (check.ok()) check = CheckRigid(X, "X");
  if (check.ok()) check = CheckRigid(Z, "Z");
  if (check.ok() && !options.use.empty() && options.use.size() != pairs.size()) {
    check = Check::Fail(Status::kInvalidInput, "diagnostics: one `use` flag per pair is needed, got " +
                                                   std::to_string(options.use.size()) + " for " +
                                                   std::to_string(pairs.size()) + " pairs");
  }
  if (check.ok() && !options.use.empty() &&
      std::count(options.use.begin(), options.use.end(), true) < 3) {
    check = Check::Fail(Status::kTooFewPairs,
                        "diagnostics: need at least 3 used pairs, got " +
                            std::to_string(std::count(options.use.begin(), options.use.end(), true)));
  }
  if (!check.ok()) return check;
  return internal::DiagnosticsCore(problem, X, Z, options);
}

Diagnostics internal::DiagnosticsCore(const Problem& problem, const Rigid3& X, const Rigid3& Z,
                                      const DiagnosticsOptions& options) {
  const std::vector<PosePair>& pairs = problem.pairs;
  const std::vector<bool> use =
      options.use.empty() ? std::vector<bool>(pairs.size(), true) : options.use;
  std::vector<PosePair> used;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (use[i]) used.push_back(pairs[i]);
  }
  Diagnostics d;
  const int n = static_cast<int>(used.size());
  d.num_pairs = static_cast<int>(pairs.size());
  d.num_used = n;
  const std::optional<NoiseModel> given = GivenNoise(problem);
  const bool model_given = given.has_value();
  d.noise_estimated = !model_given;
  d.noise = model_given ? *given : MedianNoiseEstimate(pairs, X, Z, use);
  MeasureMotion(used, &d);
  MeasureInformation(used, X, Z, d.noise, &d);
  d.residuals = PairResiduals(pairs, X, Z);
  std::vector<PairResidual> used_residuals;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (use[i]) used_residuals.push_back(d.residuals[i]);
  }
  d.rms = RmsResidual(used_residuals);
  const std::vector<double> d2 = SquaredWhitenedResiduals(pairs, X, Z, d.noise);
  std::vector<double> used_d, used_d2;
  for (size_t i = 0; i < pairs.size(); ++i) {
    d.whitened.push_back(std::sqrt(d2[i]));
    if (use[i]) {
      used_d.push_back(d.whitened.back());
      used_d2.push_back(d2[i]);
    }
  }
  d.median_whitened = Median(used_d);

  // Rule 1.
  if (n < options.min_pairs) {
    d.warnings.push_back("only " + std::to_string(n) +
                         " pairs: too few to tell a wrong pair from noise; use 10 or more");
  }
  // Rule 2.
  if (d.max_relative_rotation_deg < options.min_rotation_deg) {
    d.warnings.push_back("rotations are small: the largest rotation between two stations is " +
                         Fmt("%.2g", d.max_relative_rotation_deg) + " deg (below " +
                         Fmt("%g", options.min_rotation_deg) +
                         "): X and Z, their translations above all, are poorly determined; rotate "
                         "the flange by 30 deg or more between stations");
  }
  // Rule 3 (a noise estimate from fewer than min_pairs pairs is no scale).
  const bool judge_information = model_given || n >= options.min_pairs;
  const std::string spread = " (the motion axes spread " + Fmt("%.2g", d.axis_spread_deg) + " deg)";
  if (judge_information && !std::isfinite(d.information_condition)) {
    d.warnings.push_back("rotations are about nearly one axis" + spread +
                         ": the data barely determine X and Z; add stations rotating about other axes");
  } else if (judge_information) {
    const struct {
      const char* name;
      const char* frame;
      const RotationDetermination& r;
    } unknowns[] = {{"X", "flange", d.X}, {"Z", "base", d.Z}};
    for (const auto& u : unknowns) {
      if (!(u.r.ratio > options.max_axis_ratio)) continue;
      d.warnings.push_back("rotations are about nearly one axis" + spread + ": the rotation of " +
                           u.name + " about " + AxisText(u.r.worst_axis) + " (" + u.frame +
                           " frame) is determined " + Fmt("%.0f", u.r.ratio) +
                           "x worse than about the others (+-" + Fmt("%.2g", u.r.worst_sigma_deg) +
                           " deg); add stations rotating about other axes");
    }
  }
  // Rule 4.
  int flagged = 0;
  if (n >= options.min_pairs && d.median_whitened > 0.0) {
    const double q = ChiSquareQuantile(6, options.outlier_probability);
    std::vector<std::string> items;
    for (size_t i = 0; i < pairs.size(); ++i) {
      const double ratio = d.whitened[i] / d.median_whitened;
      if (!use[i] || !(ratio > options.outlier_ratio && d2[i] > q)) continue;
      ++flagged;
      items.push_back("pairs[" + std::to_string(i) + "] (" + Fmt("%.0f", ratio) + "x)");
    }
    if (flagged > 0) {
      d.warnings.push_back(internal::ListFirst(items) + (flagged == 1 ? ": residual" : ": residuals") +
                           " far above the median (" + Fmt("%g", options.outlier_ratio) +
                           "x or more): likely outliers (a mis-detected target, a pose recorded at "
                           "the wrong moment); check them or use --robust");
    }
  }
  // Rule 5.
  if (model_given && n >= options.min_pairs && flagged == 0) {
    const double expected = ChiSquareQuantile(6, 0.5) * (1.0 - 2.0 / n);
    d.noise_model_ratio = std::sqrt(Median(used_d2) / expected);
    if (d.noise_model_ratio > options.noise_ratio) {
      d.warnings.push_back("the residuals are " + Fmt("%.2g", d.noise_model_ratio) +
                           "x what the noise model predicts: the noise model is too optimistic, or "
                           "the data have a systematic error (a wrong convention, a time offset, a bad "
                           "camera calibration); the uncertainty is understated");
    } else if (d.noise_model_ratio < 1.0 / options.noise_ratio) {
      d.warnings.push_back("the residuals are " + Fmt("%.2g", 1.0 / d.noise_model_ratio) +
                           "x smaller than the noise model predicts: the noise model is too "
                           "pessimistic; the uncertainty is overstated");
    }
  }
  // Rule 6, where it can decide.
  if (pairs.size() < 4) {
    d.convention = {kNaN, kNaN, kNaN};
    return d;
  }
  const double length = CharacteristicLength(pairs);
  Problem inverted_A = problem, inverted_B = problem;
  for (PosePair& pair : inverted_A.pairs) pair.A = pair.A.Inverse();
  for (PosePair& pair : inverted_B.pairs) pair.B = pair.B.Inverse();
  d.convention.as_given = ConventionScore(problem, options.kronecker, length);
  d.convention.invert_A = ConventionScore(inverted_A, options.kronecker, length);
  d.convention.invert_B = ConventionScore(inverted_B, options.kronecker, length);
  const double inverted = std::min(d.convention.invert_A, d.convention.invert_B);
  if (inverted < options.convention_ratio * d.convention.as_given) {
    d.warnings.push_back(
        "the A_i or the B_i look inverted: with every A_i (or every B_i) inverted the data fit " +
        Fmt("%.0f", d.convention.as_given / inverted) +
        "x better; which side cannot be told from the data (the two fixes give X and Z swapped): " +
        ConventionAdvice('A', options.inverted_A) +
        " if the A_i are camera_from_target (OpenCV, PnP), or " + ConventionAdvice('B', options.inverted_B) +
        " if the B_i are flange_from_base");
  }
  return d;
}

}  // namespace axzb
