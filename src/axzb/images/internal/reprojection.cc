#include "axzb/images/internal/reprojection.h"

#include <opencv2/calib3d.hpp>

#include "axzb/core/so3.h"

namespace axzb {

ImageLinearization LinearizeImage(CameraSetup setup, const Rigid3& X, const Rigid3& Z,
                                  const Eigen::Matrix3d& K, const std::vector<double>& dist,
                                  const ImagePoints& image, bool jacobians) {
  const int m = static_cast<int>(image.target_points.size());
  const int nd = static_cast<int>(dist.size());
  const bool eye_in_hand = setup == CameraSetup::kEyeInHand;
  const Rigid3& B = image.base_from_flange;
  const Rigid3 camera_from_target = CameraFromTarget(setup, X, Z, B);

  // y, q of the header per point, and p_c.
  std::vector<cv::Point3d> object(m);
  std::vector<Eigen::Vector3d> ys(jacobians ? m : 0), qs(jacobians ? m : 0);
  ImageLinearization lin;
  lin.in_front.resize(m);
  for (int k = 0; k < m; ++k) {
    const Eigen::Vector3d& p = image.target_points[k];
    Eigen::Vector3d p_c;
    if (jacobians) {
      if (eye_in_hand) {
        ys[k] = Z.rotation.transpose() * (p - Z.translation);
        qs[k] = B.rotation.transpose() * (ys[k] - B.translation);
        p_c = X.rotation * qs[k] + X.translation;
      } else {
        ys[k] = X.rotation.transpose() * (p - X.translation);
        qs[k] = B.rotation * ys[k] + B.translation;
        p_c = Z.rotation * qs[k] + Z.translation;
      }
    } else {
      p_c = camera_from_target * p;
    }
    object[k] = cv::Point3d(p_c.x(), p_c.y(), p_c.z());
    lin.in_front[k] = p_c.z() > 0.0;
  }

  const cv::Matx33d K_cv(K(0, 0), K(0, 1), K(0, 2), K(1, 0), K(1, 1), K(1, 2), K(2, 0), K(2, 1),
                         K(2, 2));
  const cv::Mat dist_cv = nd > 0 ? cv::Mat(nd, 1, CV_64F, const_cast<double*>(dist.data())) : cv::Mat();
  std::vector<cv::Point2d> projected;
  cv::Mat J;  // 2m x (10 + nd): rvec, tvec, (fx, fy), (cx, cy), dist
  if (m > 0) {
    if (jacobians) {
      cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K_cv, dist_cv, projected, J);
    } else {
      cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K_cv, dist_cv, projected);
    }
  }
  lin.residuals.resize(2 * m);
  for (int k = 0; k < m; ++k) {
    lin.residuals(2 * k) = projected[k].x - image.pixels[k].x();
    lin.residuals(2 * k + 1) = projected[k].y - image.pixels[k].y();
  }
  if (!jacobians) return lin;

  lin.pose.resize(2 * m, 12);
  lin.intrinsics.resize(2 * m, 4);
  lin.distortion.resize(2 * m, nd);
  const Eigen::Matrix3d R_c = camera_from_target.rotation;
  // The (w, v) blocks of the fixed end (X for eye-in-hand, Z for eye-to-hand)
  // and of the far end, per the header.
  const Eigen::Matrix3d& R_near = eye_in_hand ? X.rotation : Z.rotation;
  const Eigen::Matrix3d R_far =
      eye_in_hand ? Eigen::Matrix3d(X.rotation * B.rotation.transpose())
                  : Eigen::Matrix3d(Z.rotation * B.rotation);
  const int near_col = eye_in_hand ? 0 : 6, far_col = eye_in_hand ? 6 : 0;
  for (int k = 0; k < m; ++k) {
    const double* row_u = J.ptr<double>(2 * k);
    const double* row_v = J.ptr<double>(2 * k + 1);
    Eigen::Matrix<double, 2, 3> D;  // d u^ / d p_c
    D << row_u[3], row_u[4], row_u[5], row_v[3], row_v[4], row_v[5];
    const Eigen::Matrix<double, 2, 3> D_near = D * R_near;
    const Eigen::Matrix<double, 2, 3> D_far = D * R_far;
    auto rows = lin.pose.middleRows<2>(2 * k);
    rows.middleCols<3>(near_col) = -D_near * Hat(qs[k]);
    rows.middleCols<3>(near_col + 3) = D;
    rows.middleCols<3>(far_col) = D_far * Hat(ys[k]);
    rows.middleCols<3>(far_col + 3) = -D * R_c;
    for (int c = 0; c < 4; ++c) {
      lin.intrinsics(2 * k, c) = row_u[6 + c];
      lin.intrinsics(2 * k + 1, c) = row_v[6 + c];
    }
    for (int c = 0; c < nd; ++c) {
      lin.distortion(2 * k, c) = row_u[10 + c];
      lin.distortion(2 * k + 1, c) = row_v[10 + c];
    }
  }
  return lin;
}

}  // namespace axzb
