#include "axzb/solvers/dornaika_lm.h"

#include <cmath>

#include <Eigen/Geometry>
#include <ceres/ceres.h>

#include "axzb/solvers/internal/cores.h"
#include "axzb/solvers/internal/input.h"

namespace axzb {

bool DornaikaLmOptions::IsValid(std::string* error) const {
  if (!(translation_weight > 0.0 && std::isfinite(translation_weight))) {
    *error = "dornaika-lm: translation_weight must be a finite number > 0";
    return false;
  }
  if (max_iterations < 1) {
    *error = "dornaika-lm: max_iterations must be >= 1";
    return false;
  }
  if (!(function_tolerance >= 0.0 && function_tolerance < 1.0)) {
    *error = "dornaika-lm: function_tolerance must be in [0, 1)";
    return false;
  }
  return zhuang.IsValid(error) && dornaika.IsValid(error);
}

std::vector<SummaryField> DornaikaLmSummary::Fields() const {
  return {{"initial_cost", initial_cost},
          {"final_cost", final_cost},
          {"iterations", static_cast<double>(iterations)},
          {"translation_weight", translation_weight}};
}

double DornaikaLmCost(const std::vector<PosePair>& pairs, const Rigid3& X, const Rigid3& Z,
                      double translation_weight) {
  double f = 0.0;
  for (const PosePair& p : pairs) {
    f += (p.A.rotation * X.rotation - Z.rotation * p.B.rotation).squaredNorm() +
         translation_weight * (p.A.rotation * X.translation + p.A.translation -
                               Z.rotation * p.B.translation - Z.translation)
                                  .squaredNorm();
  }
  return f;
}

namespace {

// The 12 residuals of one pair in (D1): the entries of R_A R_X - R_Z R_B,
// then sqrt(lambda) (R_A t_X + t_A - R_Z t_B - t_Z). Ceres minimizes half
// their sum of squares, f / 2.
struct PairCost {
  PairCost(const PosePair& pair, double sqrt_weight) : pair(pair), sqrt_weight(sqrt_weight) {}

  template <typename T>
  bool operator()(const T* q_x, const T* t_x, const T* q_z, const T* t_z, T* residuals) const {
    using Matrix3T = Eigen::Matrix<T, 3, 3>;
    using Vector3T = Eigen::Matrix<T, 3, 1>;
    const Matrix3T R_X = Eigen::Map<const Eigen::Quaternion<T>>(q_x).toRotationMatrix();
    const Matrix3T R_Z = Eigen::Map<const Eigen::Quaternion<T>>(q_z).toRotationMatrix();
    const Matrix3T R_A = pair.A.rotation.cast<T>();
    const Matrix3T rotation = R_A * R_X - R_Z * pair.B.rotation.cast<T>();
    const Vector3T translation = R_A * Eigen::Map<const Vector3T>(t_x) +
                                 pair.A.translation.cast<T>() -
                                 R_Z * pair.B.translation.cast<T>() - Eigen::Map<const Vector3T>(t_z);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) residuals[3 * r + c] = rotation(r, c);
      residuals[9 + r] = T(sqrt_weight) * translation(r);
    }
    return true;
  }

  PosePair pair;
  double sqrt_weight;
};

}  // namespace

Solution<DornaikaLmSummary> SolveDornaikaLm(const Problem& problem,
                                            const DornaikaLmOptions& options) {
  const Check check = internal::CheckSolverInput(Method::kDornaikaLm, problem, options,
                                                     options.zhuang.observability_tolerance_rad);
  if (!check.ok()) return check;
  return internal::DornaikaLmCore(problem, options);
}

Solution<DornaikaLmSummary> internal::DornaikaLmCore(const Problem& problem,
                                                     const DornaikaLmOptions& options) {
  const std::vector<PosePair>& pairs = problem.pairs;
  Rigid3 start_X, start_Z;
  std::vector<std::string> warnings;
  const Solution<ZhuangSummary> zhuang = ZhuangCore(problem, options.zhuang);
  if (zhuang.ok()) {
    start_X = zhuang.X;
    start_Z = zhuang.Z;
  } else if (zhuang.status == Status::kDegenerate) {
    // The data passed validation: this is zhuang's own singularity.
    const Solution<DornaikaSummary> dornaika = DornaikaCore(problem, options.dornaika);
    if (!dornaika.ok()) return Failure(dornaika.status, dornaika.message);
    start_X = dornaika.X;
    start_Z = dornaika.Z;
    warnings.push_back("started from the dornaika closed form: zhuang failed (" + zhuang.message + ")");
  } else {
    return Failure(zhuang.status, zhuang.message);
  }

  // Parameters: Eigen quaternions (x, y, z, w in memory) and translations.
  Eigen::Quaterniond q_x(start_X.rotation), q_z(start_Z.rotation);
  Eigen::Vector3d t_x = start_X.translation, t_z = start_Z.translation;
  ceres::Problem lm;
  const double sqrt_weight = std::sqrt(options.translation_weight);
  for (const PosePair& pair : pairs) {
    lm.AddResidualBlock(new ceres::AutoDiffCostFunction<PairCost, 12, 4, 3, 4, 3>(
                            new PairCost(pair, sqrt_weight)),
                        nullptr, q_x.coeffs().data(), t_x.data(), q_z.coeffs().data(),
                        t_z.data());
  }
  ceres::Manifold* unit_quaternion = new ceres::EigenQuaternionManifold;  // owned by lm
  lm.SetManifold(q_x.coeffs().data(), unit_quaternion);
  lm.SetManifold(q_z.coeffs().data(), unit_quaternion);

  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.num_threads = 1;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &lm, &summary);

  Solution<DornaikaLmSummary> result;
  result.status = Status::kOk;
  result.X = start_X;
  result.Z = start_Z;
  result.warnings = warnings;
  const double initial_cost = DornaikaLmCost(pairs, start_X, start_Z, options.translation_weight);
  result.summary.initial_cost = initial_cost;
  result.summary.final_cost = initial_cost;
  result.summary.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  result.summary.translation_weight = options.translation_weight;
  const Rigid3 X(q_x.normalized().toRotationMatrix(), t_x);
  const Rigid3 Z(q_z.normalized().toRotationMatrix(), t_z);
  const double final_cost = DornaikaLmCost(pairs, X, Z, options.translation_weight);
  if (final_cost < initial_cost) {
    result.X = X;
    result.Z = Z;
    result.summary.final_cost = final_cost;
  }
  if (summary.termination_type == ceres::NO_CONVERGENCE) {
    result.warnings.push_back("dornaika-lm: no convergence in " +
                              std::to_string(options.max_iterations) +
                              " iterations; returning the best iterate");
  } else if (summary.termination_type == ceres::FAILURE) {
    result.warnings.push_back("dornaika-lm: the minimizer failed (" + summary.message +
                              "); returning the best of its start and its iterates");
  }
  return result;
}

}  // namespace axzb
