#include "axzb/solvers/ml.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <Eigen/Cholesky>

#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/noise.h"
#include "axzb/model/observability.h"
#include "axzb/model/residual.h"
#include "axzb/model/uncertainty.h"
#include "axzb/numerics/information.h"
#include "axzb/solvers/internal/cores.h"
#include "axzb/solvers/internal/input.h"
#include "axzb/solvers/internal/ml_objective.h"

namespace axzb {

bool MlOptions::IsValid(std::string* error) const {
  if (max_iterations < 1) {
    *error = "ml: max_iterations must be at least 1";
    return false;
  }
  if (max_noise_rounds < 1) {
    *error = "ml: max_noise_rounds must be at least 1";
    return false;
  }
  if (!(std::isfinite(loss_scale) && loss_scale > 0.0)) {
    *error = "ml: loss_scale must be a finite number > 0";
    return false;
  }
  return start.IsValid(error);
}

const char* MlLossToString(MlLoss loss) {
  switch (loss) {
    case MlLoss::kNone: return "none";
    case MlLoss::kHuber: return "huber";
    case MlLoss::kCauchy: return "cauchy";
  }
  return "";
}

std::optional<MlLoss> StringToMlLoss(const std::string& name) {
  for (MlLoss loss : {MlLoss::kNone, MlLoss::kHuber, MlLoss::kCauchy}) {
    if (name == MlLossToString(loss)) return loss;
  }
  return std::nullopt;
}

std::vector<SummaryField> MlSummary::Fields() const {
  std::vector<SummaryField> fields = {{"start_cost", start_cost},
                                      {"final_cost", final_cost},
                                      {"iterations", static_cast<double>(iterations)},
                                      {"starts", static_cast<double>(starts)},
                                      {"refined_starts", static_cast<double>(refined_starts)},
                                      {"minima", static_cast<double>(minima)},
                                      {"decrement", decrement},
                                      {"noise_estimated", noise_estimated ? 1.0 : 0.0}};
  if (noise_estimated) {
    fields.push_back({"estimated_rotation_sigma_deg", estimated_rotation_sigma_deg});
    fields.push_back({"estimated_rotation_sigma_b_deg", estimated_rotation_sigma_b_deg});
    fields.push_back({"estimated_translation_sigma", estimated_translation_sigma});
    fields.push_back({"noise_rounds", static_cast<double>(noise_rounds)});
  }
  return fields;
}

namespace {

// A closed-form start.
struct Start {
  std::string method;
  Rigid3 X, Z;
};

std::vector<Start> StartsOf(const Problem& problem, const MlOptions& options) {
  std::vector<Start> starts;
  const auto add = [&](const char* name, const auto& solution) {
    if (!solution.ok()) return;
    starts.push_back({name, Rigid3(ProjectToSO3(solution.X.rotation), solution.X.translation),
                      Rigid3(ProjectToSO3(solution.Z.rotation), solution.Z.translation)});
  };
  add("kronecker", internal::KroneckerCore(problem, options.start));
  if (!options.all_starts) return starts;
  add("shah", internal::ShahCore(problem, ShahOptions()));
  add("zhuang", internal::ZhuangCore(problem, ZhuangOptions()));
  add("dornaika", internal::DornaikaCore(problem, DornaikaOptions()));
  add("li", internal::LiCore(problem, LiOptions()));
  return starts;
}

// One refinement from one start, with its noise rounds.
struct Fit {
  std::string method;
  internal::MlMinimization minimization;
  NoiseModel model;
  int rounds = 0;
  // What starts are compared by: the objective with a given model; with an
  // estimated one, the Gaussian negative log-likelihood with its
  // log-determinants (header).
  double score = 0.0;
};

internal::MlRho RhoOf(const MlOptions& options) {
  internal::MlRho rho;
  rho.loss = options.loss;
  rho.scale = options.loss_scale;
  return rho;
}

bool Settled(const NoiseModel& a, const NoiseModel& b) {
  const auto close = [](double x, double y) { return std::abs(x - y) <= 1e-6 * std::max(x, y); };
  return close(a.A.rotation_rad, b.A.rotation_rad) && close(a.A.translation, b.A.translation) &&
         close(a.B.rotation_rad, b.B.rotation_rad) && close(a.B.translation, b.B.translation);
}

// 1/2 sum_i log det S_i under `model` at the estimate (the part of the
// Gaussian likelihood the objective leaves out).
double HalfLogDeterminants(const std::vector<PosePair>& pairs, const Rigid3& X, const Rigid3& Z,
                           const NoiseModel& model) {
  double sum = 0.0;
  for (const PosePair& pair : pairs) {
    const Eigen::LLT<Matrix6d> llt(ResidualCovariance(NoiseBJacobian(pair, X, Z), model));
    sum += llt.matrixLLT().diagonal().array().log().sum();
  }
  return sum;
}

// All rotation noise on A: the estimated model when the data do not
// determine B's share (header).
NoiseModel FoldedOnA(NoiseModel model) {
  model.A.rotation_rad = std::hypot(model.A.rotation_rad, model.B.rotation_rad);
  model.B.rotation_rad = 0.0;
  return model;
}

// B's share of the rotation noise is told apart through the lever arm
// p = R_X^T t_X (EstimateNoise), so it counts only where the estimate
// determines |t_X| to 10%: otherwise the weights would follow an uncertain
// lever arm.
bool LeverArmDetermined(const std::vector<PosePair>& pairs, const Rigid3& X, const Rigid3& Z,
                        const NoiseModel& model) {
  const InformationInverse<12> inverse = InvertInformation(InformationMatrix(pairs, X, Z, model));
  if (inverse.singular) return false;
  const double sigma = std::sqrt(inverse.covariance.block<3, 3>(3, 3).trace());
  return sigma <= 0.1 * X.translation.norm();
}

Fit FitFromStart(const Problem& problem, const std::optional<NoiseModel>& given, const Start& start,
                 const MlOptions& options) {
  const std::vector<PosePair>& pairs = problem.pairs;
  Fit fit;
  fit.method = start.method;
  bool split = true;  // B's share of the rotation noise estimated, while the lever arm allows
  const auto estimate = [&](const Rigid3& X, const Rigid3& Z) {
    const NoiseModel m = EstimateNoise(pairs, X, Z);
    return split ? m : FoldedOnA(m);
  };
  fit.model = given ? *given : estimate(start.X, start.Z);
  internal::MlState state = internal::StartState(internal::TermsOf(pairs, fit.model), {{start.X}, {start.Z}});
  const int rounds = given ? 1 : options.max_noise_rounds;
  for (fit.rounds = 1; fit.rounds <= rounds; ++fit.rounds) {
    const std::vector<internal::MlTerm> terms = internal::TermsOf(pairs, fit.model);
    fit.minimization = internal::MinimizeMlObjective(terms, RhoOf(options), state, options.max_iterations);
    state = fit.minimization.state;
    if (given) break;
    const Rigid3& X = state.unknowns.X[0];
    const Rigid3& Z = state.unknowns.Z[0];
    if (split && fit.model.B.rotation_rad > 0.0 && !LeverArmDetermined(pairs, X, Z, fit.model)) {
      split = false;
    }
    const NoiseModel next = estimate(X, Z);
    if (Settled(next, fit.model)) break;
    fit.model = next;
  }
  fit.rounds = std::min(fit.rounds, rounds);
  fit.score = fit.minimization.objective;
  if (!given) {
    fit.score += HalfLogDeterminants(pairs, state.unknowns.X[0], state.unknowns.Z[0], fit.model);
  }
  return fit;
}

Eigen::Matrix<double, 12, 1> Difference(const Rigid3& X, const Rigid3& Z, const Rigid3& X0,
                                        const Rigid3& Z0) {
  Eigen::Matrix<double, 12, 1> d;
  d << LogSO3(X.rotation.transpose() * X0.rotation), X0.translation - X.translation,
      LogSO3(Z.rotation.transpose() * Z0.rotation), Z0.translation - Z.translation;
  return d;
}

// The start lies in the basin of `fit`'s minimum: one Gauss-Newton step
// from it lands within one standard deviation of that minimum (header).
bool InBasinOf(const Fit& fit, const Eigen::MatrixXd& information, const Problem& problem,
               const Start& start, const MlOptions& options) {
  const std::vector<internal::MlTerm> terms = internal::TermsOf(problem.pairs, fit.model);
  const internal::MlUnknowns landing = internal::GaussNewtonLanding(
      terms, RhoOf(options), internal::StartState(terms, {{start.X}, {start.Z}}));
  const internal::MlState& minimum = fit.minimization.state;
  const Eigen::Matrix<double, 12, 1> d =
      Difference(minimum.unknowns.X[0], minimum.unknowns.Z[0], landing.X[0], landing.Z[0]);
  return d.dot(information * d) <= 1.0;
}

Solution<MlSummary> RefineStarts(const Problem& problem, const std::vector<Start>& starts,
                           const MlOptions& options) {
  const std::optional<NoiseModel> given = GivenNoise(problem);
  std::vector<Fit> fits;
  std::vector<Eigen::MatrixXd> information;
  for (const Start& start : starts) {
    bool known = false;
    for (size_t k = 0; k < fits.size() && !known; ++k) {
      known = InBasinOf(fits[k], information[k], problem, start, options);
    }
    if (known) continue;
    fits.push_back(FitFromStart(problem, given, start, options));
    const internal::MlState& s = fits.back().minimization.state;
    information.push_back(internal::MlInformation(internal::TermsOf(problem.pairs, fits.back().model), s));
  }
  // Distinct minima among the refinements: farther apart than 1e-6 of their
  // scale in the information metric.
  size_t best = 0;
  for (size_t k = 1; k < fits.size(); ++k) {
    const bool usable = fits[k].minimization.converged || !fits[best].minimization.converged;
    if (usable && fits[k].score < fits[best].score) best = k;
  }
  int minima = 0;
  for (size_t k = 0; k < fits.size(); ++k) {
    bool same = false;
    for (size_t j = 0; j < k && !same; ++j) {
      const Eigen::Matrix<double, 12, 1> d =
          Difference(fits[j].minimization.state.unknowns.X[0], fits[j].minimization.state.unknowns.Z[0],
                     fits[k].minimization.state.unknowns.X[0], fits[k].minimization.state.unknowns.Z[0]);
      same = d.dot(information[j] * d) <= 1e-6;
    }
    if (!same) ++minima;
  }

  const Fit& fit = fits[best];
  const internal::MlMinimization& m = fit.minimization;
  if (!m.converged) {
    // A cost that keeps falling along a direction the data do not fix is
    // named as such.
    const Check determined =
        CheckDetermined(problem.pairs, m.state.unknowns.X[0], m.state.unknowns.Z[0], fit.model);
    if (!determined.ok()) return Failure(Status::kDegenerate, "ml: " + determined.message);
    char message[240];
    std::snprintf(message, sizeof(message),
                  "ml: did not reach a minimum in %d iterations (the cost would still fall by %.3g "
                  "by a Newton step); the data may not determine X and Z",
                  m.iterations, m.decrement);
    return Failure(Status::kNoConvergence, message);
  }
  Solution<MlSummary> result;
  result.MarkOk();
  result.X = m.state.unknowns.X[0];
  result.Z = m.state.unknowns.Z[0];
  MlSummary& summary = result.summary;
  summary.start_cost = m.start_objective;
  summary.final_cost = m.objective;
  summary.iterations = m.iterations;
  summary.starts = static_cast<int>(starts.size());
  summary.refined_starts = static_cast<int>(fits.size());
  summary.minima = minima;
  summary.start_method = fit.method;
  summary.decrement = m.decrement;
  summary.noise_estimated = !given.has_value();
  if (minima > 1) {
    result.warnings.push_back("ml: the cost has " + std::to_string(minima) +
                              " local minima among the closed-form starts; the lowest (from " +
                              fit.method + ") is returned");
  }
  if (!given) {
    summary.estimated_rotation_sigma_deg = fit.model.A.rotation_rad * kDegPerRad;
    summary.estimated_rotation_sigma_b_deg = fit.model.B.rotation_rad * kDegPerRad;
    summary.estimated_translation_sigma = fit.model.A.translation;
    summary.noise_rounds = fit.rounds;
    char note[260];
    std::snprintf(note, sizeof(note),
                  "%s: weights estimated from the residuals (rotation %.3g deg on A and %.3g deg on B, "
                  "translation %.3g per axis)",
                  problem.noise ? "the noise model is all zero, which gives no weights"
                                : "no noise model given",
                  summary.estimated_rotation_sigma_deg, summary.estimated_rotation_sigma_b_deg,
                  summary.estimated_translation_sigma);
    result.warnings.push_back(note);
  }
  if (options.compute_uncertainty) {
    const StatusOr<Uncertainty> u =
        UncertaintyFromInformation(InformationMatrix(problem.pairs, result.X, result.Z, fit.model));
    if (u.ok()) {
      result.uncertainty = u.value;
    } else {
      result.warnings.push_back("ml: no uncertainty: " + u.check.message);
    }
  }
  return result;
}

}  // namespace

Solution<MlSummary> SolveMl(const Problem& problem, const MlOptions& options) {
  const Check check = internal::CheckSolverInput(Method::kMl, problem, options,
                                                 options.start.observability_tolerance_rad);
  if (!check.ok()) return check;
  return internal::MlCore(problem, options);
}

Solution<MlSummary> internal::MlCore(const Problem& problem, const MlOptions& options) {
  const std::vector<Start> starts = StartsOf(problem, options);
  if (starts.empty()) {
    const Solution<KroneckerSummary> kronecker = KroneckerCore(problem, options.start);
    return Failure(kronecker.ok() ? Status::kDegenerate : kronecker.status,
                   kronecker.ok() ? "ml: no closed form gave a start" : kronecker.message);
  }
  return RefineStarts(problem, starts, options);
}

Solution<MlSummary> RefineMl(const Problem& problem, const Rigid3& X0, const Rigid3& Z0,
                             const MlOptions& options) {
  Check check = internal::CheckSolverInput(Method::kMl, problem, options,
                                           options.start.observability_tolerance_rad);
  if (check.ok()) check = CheckRigid(X0, "initial X");
  if (check.ok()) check = CheckRigid(Z0, "initial Z");
  if (!check.ok()) return check;
  return internal::RefineMlCore(problem, X0, Z0, options);
}

Solution<MlSummary> internal::RefineMlCore(const Problem& problem, const Rigid3& X0,
                                           const Rigid3& Z0, const MlOptions& options) {
  return RefineStarts(problem,
                {{"given", Rigid3(ProjectToSO3(X0.rotation), X0.translation),
                  Rigid3(ProjectToSO3(Z0.rotation), Z0.translation)}},
                options);
}

}  // namespace axzb
