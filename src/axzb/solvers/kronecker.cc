#include "axzb/solvers/kronecker.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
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

namespace {

using Matrix25 = Eigen::Matrix<double, kKronCols, kKronCols>;
using Vector25 = Eigen::Matrix<double, kKronCols, 1>;

constexpr int kMaxBalanceRounds = 4;

Eigen::Matrix3d Unvec(const Vector25& y, int start) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M(r, c) = y(start + 3 * r + c);
  }
  return M;
}

// Steps 2-4 with translations divided by `length`, in the units of the
// accumulation; returns X, Z in those units. A `rough` solve (only to size
// |t_X| for the balance of a given noise model) skips the eigenvalues and
// the rank test: inverse iteration on M + eps I, M positive semidefinite,
// converges as (lambda_1 / lambda_2)^k, far below the 2% that |t_X| needs.
CalibrationResult SolveBalanced(const KroneckerNormalEquations& normal,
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

  CalibrationResult result;
  result.info["length_scale"] = length;
  result.info["smallest_singular_value"] = std::sqrt(std::max(0.0, lambda(0)));
  result.info["second_singular_value"] = std::sqrt(std::max(0.0, lambda(1)));
  result.info["homogeneous_weight"] = std::abs(v(kKronColB));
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
  result.X.rotation = ProjectToSO3(Unvec(y, kKronColRx));
  result.Z.rotation = ProjectToSO3(Unvec(y, kKronColRz));
  if (options.resolve_translations) {
    Eigen::Matrix<double, 6, 1> t;
    if (!normal.SolveTranslations(result.Z.rotation, &t)) {
      return Failure(Status::kDegenerate,
                     "degenerate motion: all rotations of A are equal; the "
                     "translations are not determined");
    }
    result.X.translation = t.head<3>();
    result.Z.translation = t.tail<3>();
  } else {
    result.X.translation = y.segment<3>(kKronColTx) / f;
    result.Z.translation = y.segment<3>(kKronColTz) / f;
  }
  result.status = Status::kOk;
  return result;
}

// y = [1; vec R_X; vec R_Z; t_X; t_Z] of a solution.
Vector25 Stack(const CalibrationResult& r) {
  Vector25 u;
  u(kKronColB) = 1.0;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      u(kKronColRx + 3 * i + k) = r.X.rotation(i, k);
      u(kKronColRz + 3 * i + k) = r.Z.rotation(i, k);
    }
  }
  u.segment<3>(kKronColTx) = r.X.translation;
  u.segment<3>(kKronColTz) = r.Z.translation;
  return u;
}

}  // namespace

CalibrationResult SolveKronecker(const Problem& problem, const KroneckerOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Failure(Status::kInvalidOptions, error);
  const std::vector<PosePair>& pairs = problem.pairs;
  Check check = CheckPairs(pairs, 3);
  if (check.ok() && problem.noise) check = CheckNoise(*problem.noise);
  if (check.ok()) check = CheckObservable(pairs, options.observability_tolerance_rad);
  if (!check.ok()) return Failure(check.status, check.message);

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

  const double first_length = options.balance == KroneckerBalance::kNone ? 1.0 / L0 : 1.0;
  // With a noise model the first solve only sizes |t_X| for step 1, and the
  // balanced solve follows: a rough one (SolveBalanced), redone in full if it
  // fails or if no balanced solve follows after all (a zero model).
  bool rough = options.balance == KroneckerBalance::kNoiseRatio && problem.noise.has_value();
  CalibrationResult result =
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
      double s_r2 = 0.0, s_t2 = 0.0;
      if (problem.noise) {
        const NoiseModel& nm = *problem.noise;
        const double ra2 = nm.A.rotation_rad * nm.A.rotation_rad;
        s_r2 = 2.0 / 3.0 * (ra2 + nm.B.rotation_rad * nm.B.rotation_rad);
        s_t2 = (nm.A.translation * nm.A.translation + nm.B.translation * nm.B.translation) /
                   (L0 * L0) +
               2.0 / 3.0 * ra2 * result.X.translation.squaredNorm();
      } else {
        const Vector25 u = Stack(result);
        const double n = static_cast<double>(pairs.size());
        s_r2 = std::max(0.0, u.dot(rot_rows * u)) / (9.0 * n);
        s_t2 = std::max(0.0, u.dot(trans_rows * u)) / (3.0 * n);
      }
      // Exact data (or a model saying so) keep L0; extreme ratios are capped.
      if (!(s_r2 > 1e-24 && s_t2 > 1e-24)) break;
      const double next = std::clamp(std::sqrt(s_t2 / s_r2), 1e-4, 1e4);
      if (round > 0 && std::abs(next / length - 1.0) < 0.02) break;
      length = next;
      CalibrationResult balanced = SolveBalanced(normal, rot_rows, trans_rows, length, options);
      if (!balanced.ok()) return balanced;
      result = balanced;
      rough = false;
      if (problem.noise) break;  // |t_X| from the first solve is enough
    }
  }
  if (rough) result = SolveBalanced(normal, rot_rows, trans_rows, first_length, options);
  if (!result.ok()) return result;
  result.X.translation *= L0;
  result.Z.translation *= L0;
  result.info["length_scale"] *= L0;
  return result;
}

}  // namespace axzb
