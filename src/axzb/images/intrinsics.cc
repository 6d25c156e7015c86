#include "axzb/images/intrinsics.h"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "axzb/images/internal/cores.h"
#include "axzb/images/internal/correspondences.h"
#include "axzb/images/internal/opencv_util.h"

namespace axzb {
namespace {

bool KnownDistortionCount(int n) {
  return n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14;
}

// calibrateCamera's flags for the options and the number of views.
int Flags(const IntrinsicsOptions& o, int num_views, bool* higher_order_fixed) {
  int flags = 0;
  const int n = o.num_distortion;
  if (n == 0) {
    flags |= cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST;
  }
  if (n == 4) flags |= cv::CALIB_FIX_K3;
  if (n >= 8) flags |= cv::CALIB_RATIONAL_MODEL;
  if (n >= 12) flags |= cv::CALIB_THIN_PRISM_MODEL;
  if (n >= 14) flags |= cv::CALIB_TILTED_MODEL;
  if (o.fix_k3) flags |= cv::CALIB_FIX_K3;
  if (o.zero_tangent) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  if (o.fix_aspect_ratio) flags |= cv::CALIB_FIX_ASPECT_RATIO;
  if (o.fix_principal_point) flags |= cv::CALIB_FIX_PRINCIPAL_POINT;
  *higher_order_fixed = n >= 5 && num_views < o.min_views_for_higher_order;
  if (*higher_order_fixed) {
    flags |= cv::CALIB_FIX_K3 | cv::CALIB_FIX_K4 | cv::CALIB_FIX_K5 | cv::CALIB_FIX_K6 |
             cv::CALIB_FIX_S1_S2_S3_S4 | cv::CALIB_FIX_TAUX_TAUY;
  }
  return flags;
}

}  // namespace

bool IntrinsicsOptions::IsValid(std::string* error) const {
  if (!KnownDistortionCount(num_distortion)) {
    *error = "intrinsics options: num_distortion must be 0, 4, 5, 8, 12 or 14, got " +
             std::to_string(num_distortion);
    return false;
  }
  if (max_iterations <= 0) {
    *error = "intrinsics options: max_iterations must be > 0";
    return false;
  }
  if (!(std::isfinite(epsilon) && epsilon >= 0.0)) {
    *error = "intrinsics options: epsilon must be a finite number >= 0";
    return false;
  }
  if (min_views_for_higher_order < 0) {
    *error = "intrinsics options: min_views_for_higher_order must be >= 0";
    return false;
  }
  return true;
}

IntrinsicsResult CalibrateIntrinsics(const Target& target,
                                     const std::vector<TargetObservation>& views, int width,
                                     int height, const IntrinsicsOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Failure(Status::kInvalidOptions, error);
  if (!target.IsValid(&error)) return Failure(Status::kInvalidInput, error);
  if (width <= 0 || height <= 0) {
    return Failure(Status::kInvalidInput, "image size must be positive, got " +
                                              std::to_string(width) + " x " +
                                              std::to_string(height));
  }
  for (size_t i = 0; i < views.size(); ++i) {
    const Check c = internal::CheckObservation(target, views[i], kIntrinsicsMinPointsPerView,
                                               "views[" + std::to_string(i) + "]");
    if (!c.ok()) return Failure(c.status, c.message);
  }
  return internal::CalibrateIntrinsicsCore(target.Points(), views, width, height, options);
}

IntrinsicsResult internal::CalibrateIntrinsicsCore(const std::vector<Eigen::Vector3d>& points,
                                                   const std::vector<TargetObservation>& views,
                                                   int width, int height,
                                                   const IntrinsicsOptions& options) {
  std::string error;
  for (size_t i = 0; i < views.size(); ++i) {
    if (static_cast<int>(views[i].size()) < kIntrinsicsMinPointsPerView) {
      return Failure(Status::kTooFewPairs, "views[" + std::to_string(i) + "]: " +
                                               std::to_string(views[i].size()) + " points, at least " +
                                               std::to_string(kIntrinsicsMinPointsPerView) + " needed");
    }
  }
  if (static_cast<int>(views.size()) < kIntrinsicsMinViews) {
    return Failure(Status::kTooFewPairs, "need at least " + std::to_string(kIntrinsicsMinViews) +
                                             " views of the target, got " +
                                             std::to_string(views.size()));
  }

  std::vector<std::vector<cv::Point3f>> object(views.size());  // calibrateCamera reads CV_32F
  std::vector<std::vector<cv::Point2f>> image(views.size());
  int num_points = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    const internal::Correspondences c = internal::MakeCorrespondences(points, views[i]);
    for (size_t k = 0; k < c.object.size(); ++k) {
      object[i].emplace_back(static_cast<float>(c.object[k].x), static_cast<float>(c.object[k].y),
                             static_cast<float>(c.object[k].z));
      image[i].emplace_back(static_cast<float>(c.image[k].x), static_cast<float>(c.image[k].y));
    }
    num_points += static_cast<int>(c.object.size());
  }

  bool higher_order_fixed = false;
  const int flags = Flags(options, static_cast<int>(views.size()), &higher_order_fixed);
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F);  // CALIB_FIX_ASPECT_RATIO reads fx / fy = 1 from it
  cv::Mat dist;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat std_intrinsics, std_extrinsics, per_view;
  double rms = 0.0;
  try {
    rms = cv::calibrateCamera(
        object, image, cv::Size(width, height), K, dist, rvecs, tvecs, std_intrinsics,
        std_extrinsics, per_view, flags,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, options.max_iterations,
                         options.epsilon));
  } catch (const cv::Exception& e) {
    return Failure(Status::kNoConvergence,
                   "cv::calibrateCamera failed: " + internal::OpenCvMessage(e));
  }

  IntrinsicsResult r;
  r.MarkOk();
  r.higher_order_fixed = higher_order_fixed;
  r.num_points = num_points;
  r.rms_px = rms;
  cv::Mat K64;
  K.convertTo(K64, CV_64F);
  cv::cv2eigen(K64, r.camera.K);
  r.camera.width = width;
  r.camera.height = height;
  cv::Mat d64, s64;
  dist.convertTo(d64, CV_64F);
  std_intrinsics.convertTo(s64, CV_64F);
  const int n = options.num_distortion;
  r.camera.dist.assign(n, 0.0);
  r.std_dist.assign(n, 0.0);
  for (int j = 0; j < n; ++j) {
    if (j < static_cast<int>(d64.total())) r.camera.dist[j] = d64.at<double>(j);
    if (4 + j < static_cast<int>(s64.total())) r.std_dist[j] = s64.at<double>(4 + j);
  }
  if (s64.total() >= 4) {
    r.std_fx_px = s64.at<double>(0);
    r.std_fy_px = s64.at<double>(1);
    r.std_cx_px = s64.at<double>(2);
    r.std_cy_px = s64.at<double>(3);
  }
  // OpenCV's s^2 divides by (points - free parameters); with two residuals
  // per point the unbiased one divides by (2 points - free parameters).
  // The free parameters are those OpenCV gave a deviation.
  cv::Mat e64;
  std_extrinsics.convertTo(e64, CV_64F);
  const int free_parameters = (s64.empty() ? 0 : cv::countNonZero(s64)) +
                              (e64.empty() ? 0 : cv::countNonZero(e64));
  r.num_free_parameters = free_parameters;
  if (num_points > free_parameters) {
    r.std_scale_from_opencv = std::sqrt(static_cast<double>(num_points - free_parameters) /
                                        static_cast<double>(2 * num_points - free_parameters));
  }
  r.std_fx_px *= r.std_scale_from_opencv;
  r.std_fy_px *= r.std_scale_from_opencv;
  r.std_cx_px *= r.std_scale_from_opencv;
  r.std_cy_px *= r.std_scale_from_opencv;
  for (double& d : r.std_dist) d *= r.std_scale_from_opencv;
  r.view_rms_px.resize(views.size(), 0.0);
  cv::Mat v64;
  per_view.convertTo(v64, CV_64F);
  for (size_t i = 0; i < views.size() && i < v64.total(); ++i) r.view_rms_px[i] = v64.at<double>(i);
  if (rvecs.size() != views.size() || tvecs.size() != views.size()) {
    return Failure(Status::kNoConvergence, "cv::calibrateCamera returned no pose for some views");
  }
  for (size_t i = 0; i < views.size(); ++i) {
    r.camera_from_target.push_back(internal::RigidFromRodrigues(rvecs[i], tvecs[i]));
  }

  bool finite = std::isfinite(r.rms_px) && r.camera.K.allFinite();
  for (double d : r.camera.dist) finite = finite && std::isfinite(d);
  for (const Rigid3& p : r.camera_from_target) {
    finite = finite && p.rotation.allFinite() && p.translation.allFinite();
  }
  if (!finite || !r.camera.IsValid(&error)) {
    return Failure(Status::kNoConvergence,
                   "cv::calibrateCamera did not reach a valid camera" +
                       (finite ? " (" + error + ")" : std::string(" (non-finite result)")));
  }
  return r;
}

}  // namespace axzb
