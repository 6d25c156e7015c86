#include "axzb/solvers/dornaika.h"


#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "axzb/core/so3.h"
#include "axzb/numerics/translations.h"
#include "axzb/solvers/internal/cores.h"
#include "axzb/solvers/internal/input.h"
#include "axzb/solvers/internal/quaternions.h"

namespace axzb {

bool DornaikaOptions::IsValid(std::string* error) const {
  if (!(gap_tolerance >= 0.0 && gap_tolerance < 1.0)) {
    *error = "dornaika: gap_tolerance must be in [0, 1)";
    return false;
  }
  if (!(observability_tolerance_rad >= 0.0)) {
    *error = "dornaika: observability_tolerance_rad must be >= 0";
    return false;
  }
  return true;
}

namespace {

// a x = Q(a) x.
Eigen::Matrix4d LeftMultiplication(const Eigen::Quaterniond& a) {
  Eigen::Matrix4d Q;
  Q(0, 0) = a.w();
  Q.block<1, 3>(0, 1) = -a.vec().transpose();
  Q.block<3, 1>(1, 0) = a.vec();
  Q.block<3, 3>(1, 1) = a.w() * Eigen::Matrix3d::Identity() + Hat(a.vec());
  return Q;
}

// z b = W(b) z.
Eigen::Matrix4d RightMultiplication(const Eigen::Quaterniond& b) {
  Eigen::Matrix4d W;
  W(0, 0) = b.w();
  W.block<1, 3>(0, 1) = -b.vec().transpose();
  W.block<3, 1>(1, 0) = b.vec();
  W.block<3, 3>(1, 1) = b.w() * Eigen::Matrix3d::Identity() - Hat(b.vec());
  return W;
}

Eigen::Matrix3d RotationOf(const Eigen::Vector4d& wxyz) {
  return Eigen::Quaterniond(wxyz(0), wxyz(1), wxyz(2), wxyz(3)).normalized().toRotationMatrix();
}

}  // namespace

std::vector<SummaryField> DornaikaSummary::Fields() const {
  return {{"largest_singular_value", largest_singular_value},
          {"second_singular_value", second_singular_value}};
}

Solution<DornaikaSummary> SolveDornaika(const Problem& problem, const DornaikaOptions& options) {
  const Check check = internal::CheckSolverInput(Method::kDornaika, problem, options,
                                                     options.observability_tolerance_rad);
  if (!check.ok()) return check;
  return internal::DornaikaCore(problem, options);
}

Solution<DornaikaSummary> internal::DornaikaCore(const Problem& problem,
                                                 const DornaikaOptions& options) {
  const std::vector<PosePair>& pairs = problem.pairs;

  // Step 1: C = sum_i Q(a_i)^T W(b_i); x, z its top singular vectors.
  const internal::PairQuaternions q = internal::ConsistentQuaternions(pairs);
  const double n = static_cast<double>(pairs.size());
  Eigen::Matrix4d C = Eigen::Matrix4d::Zero();
  for (size_t i = 0; i < pairs.size(); ++i) {
    C += LeftMultiplication(q.a[i]).transpose() * RightMultiplication(q.b[i]);
  }
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector4d& sigma = svd.singularValues();  // descending
  Solution<DornaikaSummary> result;
  result.summary.largest_singular_value = sigma(0) / n;
  result.summary.second_singular_value = sigma(1) / n;
  if (!(sigma(0) - sigma(1) >= options.gap_tolerance * sigma(0))) {
    return Failure(Status::kDegenerate,
                   "degenerate motion: the rotation equations do not determine R_X and "
                   "R_Z (the two largest singular values of Dornaika's matrix C are "
                   "equal)");
  }
  result.X.rotation = RotationOf(svd.matrixU().col(0));
  result.Z.rotation = RotationOf(svd.matrixV().col(0));

  // Step 2: translations.
  const Check t = SolveTranslationsInto(pairs, &result.X, &result.Z);
  if (!t.ok()) return t;
  result.status = Status::kOk;
  return result;
}

}  // namespace axzb
