// The camera model: OpenCV's pinhole model with its distortion, exactly as
// cv::projectPoints reads it (OpenCV's calib3d documentation), never
// re-derived: a point p = (x, y, z) of the camera frame (z > 0 in front)
// goes to the pixel u = K d(x / z, y / z), d the distortion of the
// coefficients `dist` in OpenCV's order (k1, k2, p1, p2[, k3[, k4, k5, k6
// [, s1, s2, s3, s4[, tau_x, tau_y]]]]).
#ifndef AXZB_IMAGES_CAMERA_H_
#define AXZB_IMAGES_CAMERA_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/rigid3.h"

namespace axzb {

struct CameraModel {
  // [fx 0 cx; 0 fy cy; 0 0 1], pixels; fx, fy > 0.
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  // 0, 4, 5, 8, 12 or 14 coefficients (0: no distortion).
  std::vector<double> dist;
  int width = 0;   // image size, pixels
  int height = 0;

  // Finite, fx, fy > 0, zero skew, bottom row 0 0 1, a valid number of
  // coefficients, positive image size.
  bool IsValid(std::string* error) const;
};

// The pixels of `points` (target frame) seen from `camera_from_target`
// (cv::projectPoints). Points behind the camera are projected as OpenCV
// projects them; callers check z > 0 where it matters.
std::vector<Eigen::Vector2d> ProjectPoints(const CameraModel& camera,
                                           const Rigid3& camera_from_target,
                                           const std::vector<Eigen::Vector3d>& points);

// The inverse of the projection: for each pixel, the normalized coordinates
// (x / z, y / z) of the camera-frame ray that ProjectPoints maps onto it.
// Starts from cv::undistortPoints (OpenCV's fixed-point iteration) and takes
// Newton steps on cv::projectPoints itself (its Jacobian by forward
// differences), so the result is exact for OpenCV's model to a reprojection
// error below 1e-8 px, whatever the distortion. A pixel for which no such
// ray is found where the projection keeps its orientation (Jacobian
// determinant > 0; beyond the radius where a strong distortion folds back
// it does not) gets NaN coordinates.
std::vector<Eigen::Vector2d> UndistortPoints(const CameraModel& camera,
                                             const std::vector<Eigen::Vector2d>& pixels);

}  // namespace axzb

#endif  // AXZB_IMAGES_CAMERA_H_
