#include "axzb/solvers/li.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "axzb/numerics/orthonormalize.h"
#include "axzb/numerics/vec.h"
#include "axzb/solvers/internal/cores.h"
#include "axzb/solvers/internal/input.h"
#include "axzb/solvers/internal/kronecker_system.h"

namespace axzb {

bool LiOptions::IsValid(std::string* error) const {
  if (!(rank_tolerance >= 0.0 && rank_tolerance < 1.0)) {
    *error = "li: rank_tolerance must be in [0, 1)";
    return false;
  }
  if (!(refinement_steps >= 0 && refinement_steps <= 10)) {
    *error = "li: refinement_steps must be in [0, 10]";
    return false;
  }
  if (!(observability_tolerance_rad >= 0.0)) {
    *error = "li: observability_tolerance_rad must be >= 0";
    return false;
  }
  return true;
}

namespace {

constexpr int kUnknowns = kKronCols - 1;  // y = D's columns after -b
using Matrix24 = Eigen::Matrix<double, kUnknowns, kUnknowns>;
using Vector24 = Eigen::Matrix<double, kUnknowns, 1>;

// The 3 x 3 block of y whose row-major vec starts at D's column `col`.
Eigen::Matrix3d Unvec(const Vector24& y, int col) { return RowMajorUnvec(y.segment<9>(col - 1)); }

// C^T (b - C y) of equation (10), from its Kronecker structure: with
// E = R_A M_X - M_Z R_B and the translation residual
// r = t_A - M_Z t_B - t_Z + R_A t_X, a pair adds -vec(R_A^T E) to vec(M_X),
// vec(E R_B^T + r t_B^T) to vec(M_Z), -R_A^T r to t_X and r to t_Z.
Vector24 NormalResidual(const std::vector<PosePair>& pairs, const Vector24& y) {
  const Eigen::Matrix3d M_X = Unvec(y, kKronColRx), M_Z = Unvec(y, kKronColRz);
  const Eigen::Vector3d t_X = y.segment<3>(kKronColTx - 1);
  const Eigen::Vector3d t_Z = y.segment<3>(kKronColTz - 1);
  Eigen::Matrix3d g_MX = Eigen::Matrix3d::Zero(), g_MZ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d g_tX = Eigen::Vector3d::Zero(), g_tZ = Eigen::Vector3d::Zero();
  for (const PosePair& pair : pairs) {
    const Eigen::Matrix3d& R_A = pair.A.rotation;
    const Eigen::Matrix3d& R_B = pair.B.rotation;
    const Eigen::Vector3d& t_B = pair.B.translation;
    const Eigen::Matrix3d E = R_A * M_X - M_Z * R_B;
    const Eigen::Vector3d r = pair.A.translation - M_Z * t_B - t_Z + R_A * t_X;
    g_MX.noalias() -= R_A.transpose() * E;
    g_MZ.noalias() += E * R_B.transpose() + r * t_B.transpose();
    g_tX.noalias() -= R_A.transpose() * r;
    g_tZ += r;
  }
  Vector24 g;
  g.segment<9>(kKronColRx - 1) = RowMajorVec(g_MX);
  g.segment<9>(kKronColRz - 1) = RowMajorVec(g_MZ);
  g.segment<3>(kKronColTx - 1) = g_tX;
  g.segment<3>(kKronColTz - 1) = g_tZ;
  return g;
}

}  // namespace

std::vector<SummaryField> LiSummary::Fields() const {
  return {{"pivot_ratio", pivot_ratio},
          {"rotation_scale_x", rotation_scale_x},
          {"rotation_scale_z", rotation_scale_z}};
}

Solution<LiSummary> SolveLi(const Problem& problem, const LiOptions& options) {
  const Check check = internal::CheckSolverInput(Method::kLi, problem, options,
                                                     options.observability_tolerance_rad);
  if (!check.ok()) return check;
  return internal::LiCore(problem, options);
}

Solution<LiSummary> internal::LiCore(const Problem& problem, const LiOptions& options) {
  const std::vector<PosePair>& pairs = problem.pairs;

  KroneckerNormalEquations normal;
  for (const PosePair& pair : pairs) normal.Add(pair);

  // Step 1. With D = [-b, C]: C^T C and C^T b are blocks of D^T D.
  const Eigen::Matrix<double, kKronCols, kKronCols> DtD = normal.Matrix();
  const Matrix24 CtC = DtD.bottomRightCorner<kUnknowns, kUnknowns>();
  const Vector24 Ctb = -DtD.block<kUnknowns, 1>(1, kKronColB);
  const Vector24 scale = CtC.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::LDLT<Matrix24> ldlt(scale.asDiagonal() * CtC * scale.asDiagonal());
  const Vector24 pivots = ldlt.vectorD().cwiseAbs();
  Solution<LiSummary> result;
  result.summary.pivot_ratio = pivots.minCoeff() / pivots.maxCoeff();
  if (ldlt.info() != Eigen::Success ||
      !(pivots.minCoeff() > options.rank_tolerance * pivots.maxCoeff())) {
    return Failure(Status::kDegenerate,
                   "degenerate data: the least-squares system of Li's method is "
                   "rank-deficient; X and Z are not determined");
  }
  const auto solve = [&](const Vector24& rhs) -> Vector24 {
    return scale.asDiagonal() * ldlt.solve(scale.asDiagonal() * rhs);
  };
  Vector24 y = solve(Ctb);
  for (int step = 0; step < options.refinement_steps; ++step) y += solve(NormalResidual(pairs, y));

  // Step 2.
  const Eigen::Matrix3d M_X = Unvec(y, kKronColRx), M_Z = Unvec(y, kKronColRz);
  result.summary.rotation_scale_x = std::cbrt(std::abs(M_X.determinant()));
  result.summary.rotation_scale_z = std::cbrt(std::abs(M_Z.determinant()));
  const StatusOr<Eigen::Matrix3d> R_X = OrthonormalizeBlock(M_X, "Li's least-squares solution");
  if (!R_X.ok()) return R_X.check;
  const StatusOr<Eigen::Matrix3d> R_Z = OrthonormalizeBlock(M_Z, "Li's least-squares solution");
  if (!R_Z.ok()) return R_Z.check;

  // Step 3.
  result.X = Rigid3(R_X.value, y.segment<3>(kKronColTx - 1));
  result.Z = Rigid3(R_Z.value, y.segment<3>(kKronColTz - 1));
  result.status = Status::kOk;
  return result;
}

}  // namespace axzb
