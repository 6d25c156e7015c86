#include "axzb/images/camera.h"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace axzb {

bool CameraModel::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& m) {
    *error = "camera: " + m;
    return false;
  };
  if (!K.allFinite()) return fail("K has a non-finite entry");
  if (!(K(0, 0) > 0.0 && K(1, 1) > 0.0)) return fail("K: fx and fy must be > 0");
  if (K(0, 1) != 0.0 || K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
    return fail("K must be [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
  }
  const size_t n = dist.size();
  if (!(n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14)) {
    return fail("dist must have 4, 5, 8, 12 or 14 coefficients (OpenCV's order), got " +
                std::to_string(n));
  }
  for (double d : dist) {
    if (!std::isfinite(d)) return fail("dist has a non-finite coefficient");
  }
  if (width <= 0 || height <= 0) return fail("image_size must be positive [width, height]");
  return true;
}

std::vector<Eigen::Vector2d> ProjectPoints(const CameraModel& camera,
                                           const Rigid3& camera_from_target,
                                           const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector2d> out;
  if (points.empty()) return out;
  std::vector<cv::Point3d> object;
  object.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d q = camera_from_target * p;  // camera frame
    object.emplace_back(q.x(), q.y(), q.z());
  }
  cv::Mat K;
  cv::eigen2cv(camera.K, K);
  const cv::Mat dist(camera.dist, true);
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, image);
  out.reserve(image.size());
  for (const cv::Point2d& u : image) out.emplace_back(u.x, u.y);
  return out;
}

}  // namespace axzb
