#include "axzb/images/internal/refine_problem.h"

#include <Eigen/Geometry>

#include "axzb/core/internal/quaternion.h"
#include "axzb/core/so3.h"

namespace axzb {

using RowMatrix76d = Eigen::Matrix<double, 7, 6, Eigen::RowMajor>;
using RowMatrix67d = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>;

bool RigidManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  const Eigen::Quaterniond dq(ExpSO3(Eigen::Map<const Eigen::Vector3d>(delta)));
  Eigen::Map<Eigen::Quaterniond>{x_plus_delta} = (q * dq).normalized();
  Eigen::Map<Eigen::Vector3d>{x_plus_delta + 4} =
      Eigen::Map<const Eigen::Vector3d>(x + 4) + Eigen::Map<const Eigen::Vector3d>(delta + 3);
  return true;
}

bool RigidManifold::PlusJacobian(const double* x, double* jacobian) const {
  const Eigen::Vector3d v(x[0], x[1], x[2]);
  const double w = x[3];
  Eigen::Map<RowMatrix76d> P(jacobian);
  P.setZero();
  P.topLeftCorner<3, 3>() = 0.5 * (w * Eigen::Matrix3d::Identity() + Hat(v));
  P.block<1, 3>(3, 0) = -0.5 * v.transpose();
  P.bottomRightCorner<3, 3>().setIdentity();
  return true;
}

bool RigidManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Rigid3 Y = ToRigid(y, y + 4), X = ToRigid(x, x + 4);
  Eigen::Map<Eigen::Vector3d>{y_minus_x} = LogSO3(X.rotation.transpose() * Y.rotation);
  Eigen::Map<Eigen::Vector3d>{y_minus_x + 3} = Y.translation - X.translation;
  return true;
}

bool RigidManifold::MinusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<RowMatrix67d> M(jacobian);
  M.setZero();
  M.topLeftCorner<3, 4>() = QuaternionToTangent(x);
  M.bottomRightCorner<3, 3>().setIdentity();
  return true;
}

bool IntrinsicsManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const int t = TangentSize();
  Eigen::Map<const Eigen::Vector4d> xv(x);
  Eigen::Matrix<double, 4, Eigen::Dynamic, Eigen::RowMajor> P(4, t);
  PlusJacobian(x, P.data());
  Eigen::Map<Eigen::Vector4d>{x_plus_delta} = xv + P * Eigen::Map<const Eigen::VectorXd>(delta, t);
  return true;
}

bool IntrinsicsManifold::PlusJacobian(const double* x, double* jacobian) const {
  const int t = TangentSize();
  Eigen::Map<Eigen::Matrix<double, 4, Eigen::Dynamic, Eigen::RowMajor>> P(jacobian, 4, t);
  P.setZero();
  int col = 0;
  if (fix_aspect_) {
    P(0, 0) = 1.0;
    P(1, 0) = x[1] / x[0];
    col = 1;
  } else {
    P(0, 0) = 1.0;
    P(1, 1) = 1.0;
    col = 2;
  }
  if (!fix_pp_) {
    P(2, col) = 1.0;
    P(3, col + 1) = 1.0;
  }
  return true;
}

bool IntrinsicsManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  int col = 0;
  y_minus_x[col++] = y[0] - x[0];
  if (!fix_aspect_) y_minus_x[col++] = y[1] - x[1];
  if (!fix_pp_) {
    y_minus_x[col++] = y[2] - x[2];
    y_minus_x[col++] = y[3] - x[3];
  }
  return true;
}

bool IntrinsicsManifold::MinusJacobian(const double* /*x*/, double* jacobian) const {
  const int t = TangentSize();
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>> M(jacobian, t, 4);
  M.setZero();
  int row = 0;
  M(row++, 0) = 1.0;
  if (!fix_aspect_) M(row++, 1) = 1.0;
  if (!fix_pp_) {
    M(row++, 2) = 1.0;
    M(row++, 3) = 1.0;
  }
  return true;
}

RefineParameters RefineParameters::From(const Rigid3& X, const Rigid3& Z, const Eigen::Matrix3d& K,
                                        const std::vector<double>& dist) {
  RefineParameters p;
  Eigen::Map<Eigen::Quaterniond>{p.x} = Eigen::Quaterniond(X.rotation).normalized();
  Eigen::Map<Eigen::Vector3d>{p.x + 4} = X.translation;
  Eigen::Map<Eigen::Quaterniond>{p.z} = Eigen::Quaterniond(Z.rotation).normalized();
  Eigen::Map<Eigen::Vector3d>{p.z + 4} = Z.translation;
  p.intrinsics[0] = K(0, 0);
  p.intrinsics[1] = K(1, 1);
  p.intrinsics[2] = K(0, 2);
  p.intrinsics[3] = K(1, 2);
  p.distortion = dist;
  return p;
}

Rigid3 RefineParameters::X() const { return ToRigid(x, x + 4); }
Rigid3 RefineParameters::Z() const { return ToRigid(z, z + 4); }

Eigen::Matrix3d RefineParameters::K() const {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  K(0, 0) = intrinsics[0];
  K(1, 1) = intrinsics[1];
  K(0, 2) = intrinsics[2];
  K(1, 2) = intrinsics[3];
  return K;
}

void ReprojectionCache::PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) {
  if (valid_ && !new_evaluation_point && (has_jacobians_ || !evaluate_jacobians)) return;
  const Rigid3 X = parameters_.X(), Z = parameters_.Z();
  const Eigen::Matrix3d K = parameters_.K();
  for (size_t i = 0; i < images_.size(); ++i) {
    lin_[i] = LinearizeImage(setup_, X, Z, K, parameters_.distortion, images_[i], evaluate_jacobians);
  }
  valid_ = true;
  has_jacobians_ = evaluate_jacobians;
}

PointCost::PointCost(const ReprojectionCache& cache, size_t image, int point, int num_distortion)
    : cache_(cache), image_(image), point_(point), num_distortion_(num_distortion) {
  set_num_residuals(2);
  *mutable_parameter_block_sizes() = {7, 7, 4};
  if (num_distortion > 0) mutable_parameter_block_sizes()->push_back(num_distortion);
}

bool PointCost::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  const ImageLinearization& lin = cache_.image(image_);
  if (!lin.in_front[point_]) return false;
  const int row = 2 * point_;
  residuals[0] = lin.residuals(row);
  residuals[1] = lin.residuals(row + 1);
  if (jacobians == nullptr) return true;
  using Row2x7 = Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>>;
  const auto pose = lin.pose.middleRows<2>(row);
  for (int block = 0; block < 2; ++block) {
    if (jacobians[block] == nullptr) continue;
    Row2x7 J(jacobians[block]);
    J.leftCols<4>() = pose.middleCols<3>(6 * block) * QuaternionToTangent(parameters[block]);
    J.rightCols<3>() = pose.middleCols<3>(6 * block + 3);
  }
  if (jacobians[2]) {
    Eigen::Map<Eigen::Matrix<double, 2, 4, Eigen::RowMajor>>{jacobians[2]} =
        lin.intrinsics.middleRows<2>(row);
  }
  if (num_distortion_ > 0 && jacobians[3]) {
    Eigen::Map<Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::RowMajor>>(jacobians[3], 2,
                                                                          num_distortion_) =
        lin.distortion.middleRows<2>(row);
  }
  return true;
}

}  // namespace axzb
