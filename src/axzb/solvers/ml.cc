#include "axzb/solvers/ml.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <ceres/ceres.h>

#include "axzb/core/internal/quaternion.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/noise.h"
#include "axzb/model/residual.h"
#include "axzb/model/uncertainty.h"
#include "axzb/solvers/internal/cores.h"
#include "axzb/solvers/internal/input.h"

namespace axzb {

bool MlOptions::IsValid(std::string* error) const {
  if (max_iterations < 1) {
    *error = "ml: max_iterations must be at least 1";
    return false;
  }
  if (polish_steps < 0) {
    *error = "ml: polish_steps must be >= 0";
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
                                      {"polish_steps", static_cast<double>(polish_steps)},
                                      {"noise_estimated", noise_estimated ? 1.0 : 0.0}};
  if (noise_estimated) {
    fields.push_back({"estimated_rotation_sigma_deg", estimated_rotation_sigma_deg});
    fields.push_back({"estimated_translation_sigma", estimated_translation_sigma});
  }
  return fields;
}

namespace {

// The whitened residuals L_i^-1 e_i of all pairs (ML), as one Ceres
// residual block of 6n rows: X and Z are converted once per evaluation and
// Ceres' per-block bookkeeping is paid once, not n times. Under a robust
// loss (applied per block) each pair is its own block: `count` pairs from
// `first`.
class AllPairsCost final : public ceres::CostFunction {
 public:
  AllPairsCost(const std::vector<PosePair>& pairs, const std::vector<Matrix6d>& whitening,
               size_t first, size_t count)
      : pairs_(pairs), whitening_(whitening), first_(first), count_(count) {
    set_num_residuals(6 * static_cast<int>(count));
    *mutable_parameter_block_sizes() = {4, 3, 4, 3};
  }

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const Rigid3 X = ToRigid(params[0], params[1]);
    const Rigid3 Z = ToRigid(params[2], params[3]);
    const int n = static_cast<int>(count_);
    const std::vector<PosePair>::const_iterator pairs = pairs_.begin() + first_;
    const std::vector<Matrix6d>::const_iterator whitening = whitening_.begin() + first_;
    Eigen::Map<Eigen::VectorXd> r(residuals, 6 * n);
    if (jacobians == nullptr) {
      for (int i = 0; i < n; ++i) r.segment<6>(6 * i) = whitening[i] * PairError(pairs[i], X, Z);
      return true;
    }
    const Eigen::Matrix<double, 3, 4> Gx = QuaternionToTangent(params[0]);
    const Eigen::Matrix<double, 3, 4> Gz = QuaternionToTangent(params[2]);
    using Rows4 = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>>;
    using Rows3 = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>;
    for (int i = 0; i < n; ++i) {
      const PairLinearization lin = LinearizePair(pairs[i], X, Z);
      r.segment<6>(6 * i) = whitening[i] * lin.residual;
      const Matrix6x12d J = whitening[i].lazyProduct(lin.jacobian);
      if (jacobians[0]) Rows4(jacobians[0], 6 * n, 4).middleRows<6>(6 * i) = J.leftCols<3>() * Gx;
      if (jacobians[1]) Rows3(jacobians[1], 6 * n, 3).middleRows<6>(6 * i) = J.middleCols<3>(3);
      if (jacobians[2]) Rows4(jacobians[2], 6 * n, 4).middleRows<6>(6 * i) = J.middleCols<3>(6) * Gz;
      if (jacobians[3]) Rows3(jacobians[3], 6 * n, 3).middleRows<6>(6 * i) = J.rightCols<3>();
    }
    return true;
  }

 private:
  const std::vector<PosePair>& pairs_;
  const std::vector<Matrix6d>& whitening_;
  const size_t first_, count_;
};

// L_i^-1 with S_i = L_i L_i^T, by forward substitution (Eigen's
// triangular solve with a matrix right-hand side takes its dynamic-size path).
Matrix6d Whitening(const Matrix6d& S) {
  const Eigen::LLT<Matrix6d> llt(S);
  const Matrix6d L = llt.matrixL();
  Matrix6d W = Matrix6d::Zero();
  for (int j = 0; j < 6; ++j) {
    W(j, j) = 1.0 / L(j, j);
    for (int i = j + 1; i < 6; ++i) {
      double sum = 0.0;
      for (int k = j; k < i; ++k) sum += L(i, k) * W(k, j);
      W(i, j) = -sum / L(i, i);
    }
  }
  return W;
}

// rho(s) and rho'(s) of a Ceres loss.
double Rho(const ceres::LossFunction& loss, double s, int derivative) {
  double rho[3];
  loss.Evaluate(s, rho);
  return rho[derivative];
}

// Half the objective: sum_i s_i, or sum_i rho(s_i) with a loss.
double Cost(const std::vector<PosePair>& pairs, const std::vector<Matrix6d>& whitening,
            const Rigid3& X, const Rigid3& Z, const ceres::LossFunction* loss) {
  double cost = 0.0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    const double s = (whitening[i] * PairError(pairs[i], X, Z)).squaredNorm();
    cost += loss ? Rho(*loss, s, 0) : s;
  }
  return 0.5 * cost;
}

// One Gauss-Newton step of (ML) in the tangent parametrization
// (w_X, v_X, w_Z, v_Z), in one pass over the pairs; with a `reweight` model,
// the whitening of every pair is first re-evaluated at (X, Z); with a loss,
// each pair is weighted by rho'(s_i) (IRLS).
Eigen::Matrix<double, 12, 1> GaussNewtonStep(const std::vector<PosePair>& pairs,
                                             const NoiseModel* reweight,
                                             std::vector<Matrix6d>& whitening,
                                             const Rigid3& X, const Rigid3& Z,
                                             const ceres::LossFunction* loss) {
  Eigen::Matrix<double, 12, 12> F = Eigen::Matrix<double, 12, 12>::Zero();
  Eigen::Matrix<double, 12, 1> g = Eigen::Matrix<double, 12, 1>::Zero();
  for (size_t i = 0; i < pairs.size(); ++i) {
    const PairLinearization lin = LinearizePair(pairs[i], X, Z);
    if (reweight) whitening[i] = Whitening(ResidualCovariance(lin.noise_b_jacobian, *reweight));
    const Matrix6x12d J = whitening[i].lazyProduct(lin.jacobian);
    if (loss) {
      const Vector6d r = whitening[i] * lin.residual;
      const double weight = Rho(*loss, r.squaredNorm(), 1);
      F.noalias() += weight * J.transpose().lazyProduct(J);
      g.noalias() += weight * (J.transpose() * r);
      continue;
    }
    F.noalias() += J.transpose().lazyProduct(J);
    g.noalias() += J.transpose() * (whitening[i] * lin.residual);
  }
  return -F.ldlt().solve(g);
}

Rigid3 Retract(const Rigid3& T, const Eigen::Matrix<double, 6, 1>& d) {
  return Rigid3(T.rotation * ExpSO3(d.head<3>()), T.translation + d.tail<3>());
}

}  // namespace

Solution<MlSummary> SolveMl(const Problem& problem, const MlOptions& options) {
  const Check check = internal::CheckSolverInput(Method::kMl, problem, options,
                                                 options.start.observability_tolerance_rad);
  if (!check.ok()) return check;
  return internal::MlCore(problem, options);
}

Solution<MlSummary> internal::MlCore(const Problem& problem, const MlOptions& options) {
  const Solution<KroneckerSummary> start = KroneckerCore(problem, options.start);
  if (!start.ok()) return Failure(start.status, start.message);
  return RefineMlCore(problem, start.X, start.Z, options);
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
  const std::vector<PosePair>& pairs = problem.pairs;
  struct {
    Rigid3 X, Z;
  } start;
  start.X = Rigid3(ProjectToSO3(X0.rotation), X0.translation);
  start.Z = Rigid3(ProjectToSO3(Z0.rotation), Z0.translation);

  const std::optional<NoiseModel> given = GivenNoise(problem);
  const bool estimated = !given.has_value();
  NoiseModel model = estimated ? EstimateNoise(pairs, start.X, start.Z) : *given;
  const bool reweight = estimated || model.B.rotation_rad > 0.0 || model.B.translation > 0.0;

  // Parameter blocks, Eigen quaternion order (x, y, z, w).
  double qx[4], tx[3], qz[4], tz[3];
  Eigen::Map<Eigen::Quaterniond>{qx} = Eigen::Quaterniond(start.X.rotation);
  Eigen::Map<Eigen::Vector3d>{tx} = start.X.translation;
  Eigen::Map<Eigen::Quaterniond>{qz} = Eigen::Quaterniond(start.Z.rotation);
  Eigen::Map<Eigen::Vector3d>{tz} = start.Z.translation;

  std::vector<Matrix6d> whitening(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    whitening[i] = Whitening(ResidualCovariance(NoiseBJacobian(pairs[i], start.X, start.Z), model));
  }

  std::unique_ptr<ceres::LossFunction> loss;
  if (options.loss == MlLoss::kHuber) loss = std::make_unique<ceres::HuberLoss>(options.loss_scale);
  if (options.loss == MlLoss::kCauchy) loss = std::make_unique<ceres::CauchyLoss>(options.loss_scale);

  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  ceres::EigenQuaternionManifold quaternion_manifold;
  if (loss) {
    for (size_t i = 0; i < pairs.size(); ++i) {
      ceres_problem.AddResidualBlock(new AllPairsCost(pairs, whitening, i, 1), loss.get(), qx, tx, qz, tz);
    }
  } else {
    ceres_problem.AddResidualBlock(new AllPairsCost(pairs, whitening, 0, pairs.size()), nullptr, qx, tx,
                                   qz, tz);
  }
  ceres_problem.SetManifold(qx, &quaternion_manifold);
  ceres_problem.SetManifold(qz, &quaternion_manifold);

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  // Loose enough to stop once the cost is flat to rounding; the
  // Gauss-Newton polish below takes the estimate the rest of the way.
  solver_options.function_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-10;

  // Levenberg-Marquardt from the closed form, at the start's weights.
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &ceres_problem, &summary);
  if (summary.termination_type == ceres::FAILURE) {
    return Failure(Status::kNoConvergence, "ml: the solver failed: " + summary.message);
  }
  const int iterations = static_cast<int>(summary.iterations.size()) - 1;
  Rigid3 X = ToRigid(qx, tx), Z = ToRigid(qz, tz);

  // Gauss-Newton from there, re-evaluating S_i (and an estimated noise
  // model) at every step when they depend on X and Z. LM accepts steps by
  // the cost, which rounding makes flat within ~1e-10 of the minimum; the
  // gradient is still exact there, so these steps reach the fixed point to
  // rounding (and the answer stops depending on the pair order or the length
  // unit beyond that). A step that raises the cost ends the polish.
  const double length = CharacteristicLength(pairs);
  int polish_steps = 0;
  for (; polish_steps < options.polish_steps; ++polish_steps) {
    if (estimated) model = EstimateNoise(pairs, X, Z);
    const Eigen::Matrix<double, 12, 1> step =
        GaussNewtonStep(pairs, reweight ? &model : nullptr, whitening, X, Z, loss.get());
    if (!step.allFinite()) break;
    const Rigid3 X_new = Retract(X, step.head<6>()), Z_new = Retract(Z, step.tail<6>());
    const double before = Cost(pairs, whitening, X, Z, loss.get());
    if (Cost(pairs, whitening, X_new, Z_new, loss.get()) > before * (1.0 + 1e-12) + 1e-300) break;
    X = X_new;
    Z = Z_new;
    const double moved = std::max(step.segment<3>(0).norm(), step.segment<3>(6).norm()) +
                         (step.segment<3>(3).norm() + step.segment<3>(9).norm()) / length;
    if (moved < 1e-14) break;
  }

  Solution<MlSummary> result;
  // The final objective, and the start measured by it.
  const double final_cost = Cost(pairs, whitening, X, Z, loss.get());
  const double start_cost = Cost(pairs, whitening, start.X, start.Z, loss.get());
  result.status = Status::kOk;
  result.X = X;
  result.Z = Z;
  if (start_cost < final_cost) {
    result.X = start.X;
    result.Z = start.Z;
    result.warnings.push_back("ml: the search ended above its start's cost; returning the start");
  }
  result.summary.start_cost = start_cost;
  result.summary.final_cost = std::min(final_cost, start_cost);
  result.summary.iterations = iterations;
  result.summary.polish_steps = polish_steps;
  result.summary.noise_estimated = estimated;
  if (estimated) {
    model = EstimateNoise(pairs, result.X, result.Z);
    result.summary.estimated_rotation_sigma_deg = model.A.rotation_rad * kDegPerRad;
    result.summary.estimated_translation_sigma = model.A.translation;
    char note[200];
    std::snprintf(note, sizeof(note),
                  "%s: weights estimated from the residuals (%.3g deg, %.3g per axis, attributed to A)",
                  problem.noise ? "the noise model is all zero, which gives no weights"
                                : "no noise model given",
                  model.A.rotation_rad * kDegPerRad, model.A.translation);
    result.warnings.push_back(note);
  }
  if (options.compute_uncertainty) {
    const StatusOr<Uncertainty> u =
        UncertaintyFromInformation(InformationMatrix(pairs, result.X, result.Z, model));
    if (u.ok()) {
      result.uncertainty = u.value;
    } else {
      result.warnings.push_back("ml: no uncertainty: " + u.check.message);
    }
  }
  return result;
}

}  // namespace axzb
