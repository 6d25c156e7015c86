// The reprojection residuals of one image under (X, Z, camera) and their
// exact derivatives: the building block of the image refinement (refine.h),
// its covariance and its statistics.
//
// A target point p (target frame) seen at station i lands in the camera frame
// at p_c = camera_from_target p (setup.h), and at the pixel u^ = pi(p_c; K,
// dist), pi = cv::projectPoints with rvec = tvec = 0 (camera.h). The residual
// of an observed pixel u is r = u^ - u.
//
// Derivatives. d u^ / d p_c is projectPoints' d pixel / d tvec block (p_c =
// Exp(rvec) p_c + tvec at rvec = tvec = 0); d u^ / d(fx, fy) and
// d u^ / d(cx, cy) are its dpdf and dpdc blocks, d u^ / d dist its dpddist
// block (OpenCV's order). Then d r / d(w_X, v_X, w_Z, v_Z) =
// (d u^ / d p_c)(d p_c / d(w_X, v_X, w_Z, v_Z)), with the right perturbation
// X' = (R_X Exp(w_X), t_X + v_X), Z' likewise (docs/formats.md), and Exp(w) q ~=
// q + w x q = q - [q]x w:
//
//  eye-in-hand, p_c = X inv(B) inv(Z) p:
//    y = R_Z^T (p - t_Z)      (base frame),   q = R_B^T (y - t_B)  (flange),
//    p_c = R_X q + t_X, and with R_c = R_X R_B^T R_Z^T:
//      d p_c / d w_X = -R_X [q]x        d p_c / d v_X = I
//      d p_c / d w_Z = R_X R_B^T [y]x   d p_c / d v_Z = -R_c
//    (y' = Exp(-w_Z) R_Z^T (p - t_Z - v_Z) ~= y + [y]x w_Z - R_Z^T v_Z);
//  eye-to-hand, p_c = Z B inv(X) p:
//    y = R_X^T (p - t_X)      (flange frame), q = R_B y + t_B      (base),
//    p_c = R_Z q + t_Z, and with R_c = R_Z R_B R_X^T:
//      d p_c / d w_X = R_Z R_B [y]x     d p_c / d v_X = -R_c
//      d p_c / d w_Z = -R_Z [q]x        d p_c / d v_Z = I.
#ifndef AXZB_IMAGES_INTERNAL_REPROJECTION_H_
#define AXZB_IMAGES_INTERNAL_REPROJECTION_H_

#include <vector>

#include <Eigen/Core>

#include "axzb/core/rigid3.h"
#include "axzb/images/setup.h"

namespace axzb {

using RowMatrixX12d = Eigen::Matrix<double, Eigen::Dynamic, 12, Eigen::RowMajor>;
using RowMatrixX4d = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// One image's points: where they are on the target and where they were seen.
struct ImagePoints {
  Rigid3 base_from_flange;
  std::vector<Eigen::Vector3d> target_points;  // target frame
  std::vector<Eigen::Vector2d> pixels;         // observed, one per point
};

// Rows 2k, 2k + 1 belong to point k (u, v).
struct ImageLinearization {
  Eigen::VectorXd residuals;       // 2m: predicted minus observed, px
  std::vector<bool> in_front;      // m: z > 0 in the camera frame
  // Filled only when asked for:
  RowMatrixX12d pose;              // 2m x 12: d r / d(w_X, v_X, w_Z, v_Z)
  RowMatrixX4d intrinsics;         // 2m x 4:  d r / d(fx, fy, cx, cy)
  RowMatrixXd distortion;          // 2m x dist.size(): d r / d dist
};

// The residuals of `image` at (X, Z, K, dist), and with `jacobians` their
// derivatives, in one cv::projectPoints call.
ImageLinearization LinearizeImage(CameraSetup setup, const Rigid3& X, const Rigid3& Z,
                                  const Eigen::Matrix3d& K, const std::vector<double>& dist,
                                  const ImagePoints& image, bool jacobians);

}  // namespace axzb

#endif  // AXZB_IMAGES_INTERNAL_REPROJECTION_H_
