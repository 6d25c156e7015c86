#include "axzb/solvers/kronecker.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "axzb/core/so3.h"
#include "axzb/model/noise.h"
#include "axzb/numerics/vec.h"
#include "axzb/solvers/internal/cores.h"
#include "axzb/solvers/internal/input.h"
#include "axzb/solvers/internal/kronecker_system.h"

namespace axzb {

bool KroneckerOptions::IsValid(std::string* error) const {
  if (!(rank_tolerance >= 0.0 && rank_tolerance < 1.0)) {
    *error = "kronecker: rank_tolerance must be in [0, 1)";
    return false;
  }
  if (!(min_homogeneous_weight >= 0.0 && min_homogeneous_weight < 1.0)) {
    *error = "kronecker: min_homogeneous_weight must be in [0, 1)";
    return false;
  }
  if (!(observability_tolerance_rad >= 0.0)) {
    *error = "kronecker: observability_tolerance_rad must be >= 0";
    return false;
  }
  return true;
}

std::vector<SummaryField> KroneckerSummary::Fields() const {
  return {{"length_scale", length_scale},
          {"smallest_singular_value", smallest_singular_value},
          {"second_singular_value", second_singular_value},
          {"homogeneous_weight", homogeneous_weight}};
}

namespace {

using Matrix25 = Eigen::Matrix<double, kKronCols, kKronCols>;
using Vector25 = Eigen::Matrix<double, kKronCols, 1>;

constexpr int kMaxBalanceRounds = 4;

// Steps 2-4 with translations divided by `length`, in the units of the
// accumulation; returns X, Z in those units. A `rough` solve (only to size
// |t_X| for the balance of a given noise model) skips the eigenvalues and
// the rank test: inverse iteration on M + eps I, M positive semidefinite,
// converges as (lambda_1 / lambda_2)^k, far below the 2% that |t_X| needs.
Solution<KroneckerSummary> SolveBalanced(const KroneckerNormalEquations& normal,
                                         const Matrix25& rot_rows, const Matrix25& trans_rows,
                                         double length, const KroneckerOptions& options,
                                         bool rough = false) {
  // Dividing translations by `length` scales the translation rows by
  // f = 1 / length and the translation unknowns by 1 / f:
  // D_L = diag(I, f I) D diag(1, I, I / f).
  const double f = 1.0 / length;
  Vector25 col_scale = Vector25::Ones();
  col_scale.segment<6>(kKronColTx).setConstant(1.0 / f);
  const Matrix25 M = col_scale.asDiagonal() * (rot_rows + (f * f) * trans_rows) *
                     col_scale.asDiagonal() / static_cast<double>(normal.num_pairs());
  // Eigenvalues alone cost half of a full decomposition; the one
  // eigenvector needed comes from inverse iteration with a shift just below
  // lambda_1, which gains a factor ~1e-6 per step.
  Vector25 lambda = Vector25::Zero();  // ascending
  double shift = -1e-12 * M.trace();
  if (!rough) {
    lambda = Eigen::SelfAdjointEigenSolver<Matrix25>(M, Eigen::EigenvaluesOnly).eigenvalues();
    shift = lambda(0) - 1e-6 * std::max(lambda(1) - lambda(0), 1e-300);
  }
  const Eigen::LDLT<Matrix25> ldlt(M - shift * Matrix25::Identity());
  Vector25 v = Vector25::Ones().normalized();
  for (int k = 0; k < 8; ++k) {
    Vector25 next = ldlt.solve(v).normalized();
    if (next.dot(v) < 0.0) next = -next;
    const double change = (next - v).norm();
    v = next;
    if (change < 1e-15) break;
  }

  Solution<KroneckerSummary> result;
  result.summary.length_scale = length;
  result.summary.smallest_singular_value = std::sqrt(std::max(0.0, lambda(0)));
  result.summary.second_singular_value = std::sqrt(std::max(0.0, lambda(1)));
  result.summary.homogeneous_weight = std::abs(v(kKronColB));
  if (!rough && lambda(1) < options.rank_tolerance * lambda(kKronCols - 1)) {
    return Failure(Status::kDegenerate,
                   "degenerate motion: the linear system of equation (10) is "
                   "rank-deficient; X and Z are not determined");
  }
  if (std::abs(v(kKronColB)) < options.min_homogeneous_weight) {
    return Failure(Status::kDegenerate,
                   "degenerate data: total least squares gives v[0] ~ 0, so the "
                   "translations are not determined");
  }
  const Vector25 y = v / v(kKronColB);
  result.X.rotation = ProjectToSO3(RowMajorUnvec(y.segment<9>(kKronColRx)));
  result.Z.rotation = ProjectToSO3(RowMajorUnvec(y.segment<9>(kKronColRz)));
  if (options.resolve_translations) {
    const Check t = normal.translations().SolveInto(&result.X, &result.Z);
    if (!t.ok()) return t;
  } else {
    result.X.translation = y.segment<3>(kKronColTx) / f;
    result.Z.translation = y.segment<3>(kKronColTz) / f;
  }
  result.status = Status::kOk;
  return result;
}

}  // namespace

Solution<KroneckerSummary> SolveKronecker(const Problem& problem, const KroneckerOptions& options) {
  const Check check = internal::CheckSolverInput(Method::kKronecker, problem, options,
                                                     options.observability_tolerance_rad);
  if (!check.ok()) return check;
  return internal::KroneckerCore(problem, options);
}

Solution<KroneckerSummary> internal::KroneckerCore(const Problem& problem,
                                                   const KroneckerOptions& options) {
  const std::vector<PosePair>& pairs = problem.pairs;
  // One pass over the data, in units of the characteristic length L0 so that
  // the sums are well scaled.
  const double L0 = CharacteristicLength(pairs);
  KroneckerNormalEquations normal;
  for (const PosePair& pair : pairs) {
    PosePair scaled = pair;
    scaled.A.translation /= L0;
    scaled.B.translation /= L0;
    normal.Add(scaled);
  }
  const Matrix25 rot_rows = normal.RotationRows();
  const Matrix25 trans_rows = normal.TranslationRows();
  const std::optional<NoiseModel> noise = GivenNoise(problem);

  const double first_length = options.balance == KroneckerBalance::kNone ? 1.0 / L0 : 1.0;
  // With a noise model the first solve only sizes |t_X| for step 1, and the
  // balanced solve follows: a rough one (SolveBalanced), redone in full if it
  // fails or if no balanced solve follows after all.
  bool rough = options.balance == KroneckerBalance::kNoiseRatio && noise.has_value();
  Solution<KroneckerSummary> result =
      SolveBalanced(normal, rot_rows, trans_rows, first_length, options, rough);
  if (rough && !result.ok()) {
    rough = false;
    result = SolveBalanced(normal, rot_rows, trans_rows, first_length, options);
  }
  if (result.ok() && options.balance == KroneckerBalance::kNoiseRatio) {
    // Step 1. The residual estimate is biased by the error of the solve it
    // comes from (an error in R_Z shows in the translation rows through
    // R_Z t_B), so it is iterated to a fixed point; the model's needs |t_X|
    // only. A few rounds suffice: L moves by less than 2 % after two or three.
    double length = 1.0;
    for (int round = 0; round < kMaxBalanceRounds; ++round) {
      RowNoise row;
      if (noise) {
        NoiseModel internal_units = *noise;  // translations in units of L0
        internal_units.A.translation /= L0;
        internal_units.B.translation /= L0;
        row = RowNoiseOf(internal_units, result.X.translation.norm());
      } else {
        row = RowNoiseAt(rot_rows, trans_rows, normal.num_pairs(), result.X, result.Z);
      }
      const std::optional<double> next = BalanceLength(row, 1.0);
      if (!next) break;  // exact data (or a model saying so) keep L0
      if (round > 0 && std::abs(*next / length - 1.0) < 0.02) break;
      length = *next;
      Solution<KroneckerSummary> balanced =
          SolveBalanced(normal, rot_rows, trans_rows, length, options);
      if (!balanced.ok()) return balanced;
      result = balanced;
      rough = false;
      if (noise) break;  // |t_X| from the first solve is enough
    }
  }
  if (rough) result = SolveBalanced(normal, rot_rows, trans_rows, first_length, options);
  if (!result.ok()) return result;
  result.X.translation *= L0;
  result.Z.translation *= L0;
  result.summary.length_scale *= L0;
  return result;
}

}  // namespace axzb
