#include "axzb/calibration/diagnostics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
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
  return kronecker.IsValid(error) && limits.IsValid(error);
}

namespace {

constexpr double kInfinite = std::numeric_limits<double>::infinity();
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
Eigen::Vector3d CanonicalAxis(const Eigen::Vector3d& v) {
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
  d->undetermined_reason = MotionReason(motion);
}

RotationDetermination Determination(const Eigen::Matrix3d& C_w) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C_w);
  RotationDetermination r;
  const double worst = std::max(eig.eigenvalues()(2), 0.0), best = std::max(eig.eigenvalues()(0), 0.0);
  r.worst_sigma_deg = kDegPerRad * std::sqrt(worst);
  r.best_sigma_deg = kDegPerRad * std::sqrt(best);
  r.worst_axis = CanonicalAxis(eig.eigenvectors().col(2));
  r.ratio = best > 0.0 ? std::sqrt(worst / best) : kInfinite;
  return r;
}

void MeasureInformation(const std::vector<PosePair>& used, const Rigid3& X, const Rigid3& Z,
                        const NoiseModel& noise, const ObservabilityLimits& limits, Diagnostics* d) {
  const Eigen::Matrix<double, 12, 12> F = InformationMatrix(used, X, Z, noise);
  d->observability = AssessObservability(F, CharacteristicLength(used), limits);
  const InformationInverse<12> inverse = InvertInformation(F);
  d->information_condition = inverse.condition;
  if (inverse.singular) return;
  d->X = Determination(inverse.covariance.block<3, 3>(0, 0));
  d->Z = Determination(inverse.covariance.block<3, 3>(6, 6));
}

void MeasureResiduals(const std::vector<PosePair>& pairs, const std::vector<bool>& use,
                      const Rigid3& X, const Rigid3& Z, Diagnostics* d) {
  d->residuals = PairResiduals(pairs, X, Z);
  std::vector<PairResidual> used_residuals;
  const std::vector<double> d2 = SquaredWhitenedResiduals(pairs, X, Z, d->noise);
  std::vector<double> used_d;
  for (size_t i = 0; i < pairs.size(); ++i) {
    d->whitened.push_back(std::sqrt(d2[i]));
    if (!use[i]) continue;
    used_residuals.push_back(d->residuals[i]);
    used_d.push_back(d->whitened.back());
  }
  d->rms = RmsResidual(used_residuals);
  d->median_whitened = Median(used_d);
}

// sqrt(median(|e_rot|^2 + |e_t|^2 / L^2)) of `kronecker` on `pairs`
// (valid, as the inverse of valid poses; a degenerate system fails), L the
// characteristic length of the pairs as given.
double ConventionScore(const Problem& problem, const KroneckerOptions& options, double length) {
  const Solution<KroneckerSummary> fit = internal::KroneckerCore(problem, options);
  if (!fit.ok()) return kInfinite;
  std::vector<double> s;
  for (const PosePair& pair : problem.pairs) {
    const Vector6d e = PairError(pair, fit.X, fit.Z);
    s.push_back(e.head<3>().squaredNorm() + e.tail<3>().squaredNorm() / (length * length));
  }
  return std::sqrt(Median(s));
}

std::string ConventionAdvice(const char* option, bool already, Caller caller) {
  return already ? std::string("drop ") + FlagName(option, caller) : "try " + FlagName(option, caller);
}

// The rotation of a quaternion read in the wrong order (rule 7): R was
// built from q' = the file's four numbers taken as (w, x, y, z) when they
// were (x, y, z, w), or the other way round.
Eigen::Matrix3d Reordered(const Eigen::Matrix3d& R, bool w_was_last) {
  const Eigen::Quaterniond q(R);
  const Eigen::Quaterniond truth = w_was_last ? Eigen::Quaterniond(q.z(), q.w(), q.x(), q.y())
                                              : Eigen::Quaterniond(q.x(), q.y(), q.z(), q.w());
  return truth.normalized().toRotationMatrix();
}

// A way the user may have given every A_i or every B_i wrongly, its repair
// on one pose, and the advice when the repair fits far better (rule 7).
struct Misreading {
  const char* what;
  char side;  // 'A' or 'B'
  Rigid3 (*repair)(const Rigid3&);
  double scale;  // for unit mix-ups: the factor A's translations take
};

Rigid3 Transposed(const Rigid3& t) { return Rigid3(t.rotation.transpose(), t.translation); }
Rigid3 WWasLast(const Rigid3& t) { return Rigid3(Reordered(t.rotation, true), t.translation); }
Rigid3 WWasFirst(const Rigid3& t) { return Rigid3(Reordered(t.rotation, false), t.translation); }

Problem Repaired(const Problem& problem, const Misreading& m) {
  Problem out = problem;
  for (PosePair& pair : out.pairs) {
    Rigid3& pose = m.side == 'A' ? pair.A : pair.B;
    if (m.repair) pose = m.repair(pose);
    if (m.scale != 1.0) pose.translation *= m.scale;
  }
  return out;
}

std::string MisreadingAdvice(const Misreading& m, double factor) {
  const std::string side(1, m.side);
  const std::string better = " (with that repaired the data fit " + Fmt("%.0f", factor) + "x better)";
  if (m.scale != 1.0) {
    return "the translations of the A_i and of the B_i look like different length units" + better +
           ": with every A_i translation multiplied by " + Fmt("%g", m.scale) +
           "; give both in one unit (e.g. millimetres for both)";
  }
  if (m.repair == Transposed) {
    return "the rotation blocks of the " + side + "_i look transposed" + better +
           ": a 3x3 written column by column, or R given where R^T is meant; transpose every " +
           side + "_i rotation block";
  }
  return "the rotations of the " + side + "_i look like quaternions read in the wrong order" + better +
         ": " + (m.repair == WWasLast ? "(x, y, z, w) read as (w, x, y, z)" : "(w, x, y, z) read as (x, y, z, w)") +
         "; give the quaternion order your source uses";
}

// ------------------------------------------------------------ the rules ---

struct Judged {
  const Problem& problem;
  const std::vector<bool>& use;
  const std::vector<double>& d2;  // every pair
  int n = 0;                      // used pairs
  bool model_given = false;
};

void RuleFewPairs(const Judged& j, const DiagnosticsOptions& options, Diagnostics* d) {
  if (j.n >= options.min_pairs) return;
  d->warnings.push_back("only " + std::to_string(j.n) +
                        " pairs: too few to tell a wrong pair from noise; use 10 or more");
}

void RuleSmallRotations(const DiagnosticsOptions& options, Diagnostics* d) {
  if (!(d->max_relative_rotation_deg < options.min_rotation_deg)) return;
  d->warnings.push_back("rotations are small: the largest rotation between two stations is " +
                        Fmt("%.2g", d->max_relative_rotation_deg) + " deg (below " +
                        Fmt("%g", options.min_rotation_deg) +
                        "): X and Z, their translations above all, are poorly determined; rotate "
                        "the flange by 30 deg or more between stations");
}

void RuleOneAxis(const Judged& j, const DiagnosticsOptions& options, Diagnostics* d) {
  const std::string spread = " (the motion axes spread " + Fmt("%.2g", d->axis_spread_deg) + " deg)";
  const std::string advice = "; add stations rotating about other axes";
  // A noise estimate from fewer than min_pairs pairs is no scale.
  const bool judge_information = j.model_given || j.n >= options.min_pairs;
  if (judge_information && !std::isfinite(d->information_condition)) {
    d->warnings.push_back("rotations are about nearly one axis" + spread +
                          ": the data barely determine X and Z" + advice);
    return;
  }
  if (judge_information) {
    const struct {
      const char* name;
      const char* frame;
      const RotationDetermination& r;
    } unknowns[] = {{"X", "flange", d->X}, {"Z", "base", d->Z}};
    for (const auto& u : unknowns) {
      if (!(u.r.ratio > options.max_axis_ratio)) continue;
      d->warnings.push_back("rotations are about nearly one axis" + spread + ": the rotation of " +
                            u.name + " about " + AxisText(u.r.worst_axis) + " (" + u.frame +
                            " frame) is determined " + Fmt("%.0f", u.r.ratio) +
                            "x worse than about the others (+-" + Fmt("%.2g", u.r.worst_sigma_deg) +
                            " deg)" + advice);
    }
  }
}

int RuleOutliers(const Judged& j, const DiagnosticsOptions& options, Diagnostics* d) {
  if (!(j.n >= options.min_pairs && d->median_whitened > 0.0)) return 0;
  const double q = ChiSquareQuantile(6, options.outlier_probability);
  std::vector<std::string> items;
  for (size_t i = 0; i < j.d2.size(); ++i) {
    const double ratio = d->whitened[i] / d->median_whitened;
    if (!j.use[i] || !(ratio > options.outlier_ratio && j.d2[i] > q)) continue;
    items.push_back("pairs[" + std::to_string(i) + "] (" + Fmt("%.0f", ratio) + "x)");
  }
  if (!items.empty()) {
    d->warnings.push_back(internal::ListFirst(items) + (items.size() == 1 ? ": residual" : ": residuals") +
                          " far above the median (" + Fmt("%g", options.outlier_ratio) +
                          "x or more): likely outliers (a mis-detected target, a pose recorded at "
                          "the wrong moment); check them or use " + FlagName("robust", options.caller));
  }
  return static_cast<int>(items.size());
}

void RuleNoiseModel(const Judged& j, const DiagnosticsOptions& options, int flagged, Diagnostics* d) {
  if (!(j.model_given && j.n >= options.min_pairs && flagged == 0)) return;
  std::vector<double> used_d2;
  for (size_t i = 0; i < j.d2.size(); ++i) {
    if (j.use[i]) used_d2.push_back(j.d2[i]);
  }
  const double expected = ChiSquareQuantile(6, 0.5) * (1.0 - 2.0 / j.n);
  d->noise_model_ratio = std::sqrt(Median(used_d2) / expected);
  if (d->noise_model_ratio > options.noise_ratio) {
    d->warnings.push_back("the residuals are " + Fmt("%.2g", d->noise_model_ratio) +
                          "x what the noise model predicts: the noise model is too optimistic, or "
                          "the data have a systematic error (a wrong convention, a time offset, a bad "
                          "camera calibration); the uncertainty is understated");
  } else if (d->noise_model_ratio < 1.0 / options.noise_ratio) {
    d->warnings.push_back("the residuals are " + Fmt("%.2g", 1.0 / d->noise_model_ratio) +
                          "x smaller than the noise model predicts: the noise model is too "
                          "pessimistic; the uncertainty is overstated");
  }
}

// Rules 6 and 7: conventions and misreadings of the input.
void RuleConventions(const Problem& problem, const DiagnosticsOptions& options, Diagnostics* d) {
  const std::vector<PosePair>& pairs = problem.pairs;
  const double length = CharacteristicLength(pairs);
  Problem inverted_A = problem, inverted_B = problem;
  for (PosePair& pair : inverted_A.pairs) pair.A = pair.A.Inverse();
  for (PosePair& pair : inverted_B.pairs) pair.B = pair.B.Inverse();
  d->convention.as_given = ConventionScore(problem, options.kronecker, length);
  d->convention.invert_A = ConventionScore(inverted_A, options.kronecker, length);
  d->convention.invert_B = ConventionScore(inverted_B, options.kronecker, length);
  const double inverted = std::min(d->convention.invert_A, d->convention.invert_B);
  const double threshold = options.convention_ratio * d->convention.as_given;
  if (inverted < threshold) {
    d->warnings.push_back(
        "the A_i or the B_i look inverted: with every A_i (or every B_i) inverted the data fit " +
        Fmt("%.0f", d->convention.as_given / inverted) +
        "x better; which side cannot be told from the data (the two fixes give X and Z swapped): " +
        ConventionAdvice("invert_A", options.inverted_A, options.caller) +
        " if the A_i are camera_from_target (OpenCV, PnP), or " +
        ConventionAdvice("invert_B", options.inverted_B, options.caller) + " if the B_i are flange_from_base");
    return;
  }
  static const Misreading misreadings[] = {
      {"transpose_A", 'A', Transposed, 1.0},    {"transpose_B", 'B', Transposed, 1.0},
      {"quaternion_A_w_last", 'A', WWasLast, 1.0}, {"quaternion_A_w_first", 'A', WWasFirst, 1.0},
      {"quaternion_B_w_last", 'B', WWasLast, 1.0}, {"quaternion_B_w_first", 'B', WWasFirst, 1.0},
      {"units_A_x1000", 'A', nullptr, 1000.0},  {"units_A_x0.001", 'A', nullptr, 0.001},
      {"units_A_x100", 'A', nullptr, 100.0},    {"units_A_x0.01", 'A', nullptr, 0.01},
  };
  const Misreading* best = nullptr;
  double best_score = kInfinite;
  for (const Misreading& m : misreadings) {
    const Problem repaired = Repaired(problem, m);
    const double score = ConventionScore(repaired, options.kronecker, CharacteristicLength(repaired.pairs));
    d->convention.misreadings.push_back({m.what, score});
    if (score < best_score) {
      best_score = score;
      best = &m;
    }
  }
  if (best && best_score < threshold) {
    d->warnings.push_back(MisreadingAdvice(*best, d->convention.as_given / best_score));
  }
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
  d.num_pairs = static_cast<int>(pairs.size());
  d.num_used = static_cast<int>(used.size());
  const std::optional<NoiseModel> given = GivenNoise(problem);
  d.noise_estimated = !given.has_value();
  d.noise = given ? *given : MedianNoiseEstimate(pairs, X, Z, use);
  MeasureMotion(used, &d);
  MeasureInformation(used, options.information_X.value_or(X), options.information_Z.value_or(Z),
                     options.information_noise.value_or(d.noise), options.limits, &d);
  MeasureResiduals(pairs, use, X, Z, &d);
  const std::vector<double> d2 = SquaredWhitenedResiduals(pairs, X, Z, d.noise);
  const Judged judged{problem, use, d2, d.num_used, given.has_value()};

  RuleFewPairs(judged, options, &d);
  RuleSmallRotations(options, &d);
  RuleOneAxis(judged, options, &d);
  const int flagged = RuleOutliers(judged, options, &d);
  RuleNoiseModel(judged, options, flagged, &d);
  // Rules 6 and 7 where they can decide (3 pairs fit nearly anything).
  if (pairs.size() < 4) {
    d.convention.as_given = d.convention.invert_A = d.convention.invert_B = kNaN;
  } else {
    RuleConventions(problem, options, &d);
  }
  return d;
}

}  // namespace axzb
