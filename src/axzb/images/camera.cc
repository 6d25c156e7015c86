#include "axzb/images/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>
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

namespace {

// cv::projectPoints of the camera-frame points (x, y, 1).
std::vector<cv::Point2d> ProjectRays(const cv::Mat& K, const cv::Mat& dist,
                                     const std::vector<cv::Point2d>& rays) {
  std::vector<cv::Point3d> points(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) points[i] = cv::Point3d(rays[i].x, rays[i].y, 1.0);
  std::vector<cv::Point2d> pixels;
  if (!points.empty())
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, pixels);
  return pixels;
}

// UndistortPoints on pixels [begin, end).
void UndistortRange(const cv::Mat& K, const cv::Mat& dist,
                    const std::vector<Eigen::Vector2d>& pixels, size_t begin, size_t end,
                    std::vector<Eigen::Vector2d>* out) {
  constexpr double kStep = 1e-7;  // forward-difference step, normalized units
  constexpr double kTolerancePx = 1e-8;
  constexpr int kMaxIterations = 10;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const size_t n = end - begin;
  std::vector<cv::Point2d> target(n), x;
  for (size_t i = 0; i < n; ++i)
    target[i] = cv::Point2d(pixels[begin + i].x(), pixels[begin + i].y());
  cv::undistortPoints(target, x, K, dist, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT, 10, 0.0));
  // Newton on the points not yet within the tolerance; every point's
  // Jacobian is evaluated at least once, for the orientation test.
  std::vector<size_t> active(n);
  for (size_t i = 0; i < n; ++i) active[i] = i;
  std::vector<double> determinant(n, 0.0);
  std::vector<char> converged(n, 0), has_jacobian(n, 0);
  for (int iteration = 0; iteration <= kMaxIterations && !active.empty(); ++iteration) {
    std::vector<cv::Point2d> at(active.size());
    for (size_t a = 0; a < active.size(); ++a) at[a] = x[active[a]];
    const std::vector<cv::Point2d> u = ProjectRays(K, dist, at);
    std::vector<size_t> stepping;
    for (size_t a = 0; a < active.size(); ++a) {
      const size_t i = active[a];
      const cv::Point2d r = u[a] - target[i];
      if (!std::isfinite(r.x) || !std::isfinite(r.y)) continue;
      if (std::hypot(r.x, r.y) < kTolerancePx) {
        converged[i] = 1;
        if (has_jacobian[i]) continue;
      }
      stepping.push_back(a);
    }
    std::vector<cv::Point2d> at_du(stepping.size()), at_dv(stepping.size());
    for (size_t b = 0; b < stepping.size(); ++b) {
      at_du[b] = at[stepping[b]] + cv::Point2d(kStep, 0.0);
      at_dv[b] = at[stepping[b]] + cv::Point2d(0.0, kStep);
    }
    const std::vector<cv::Point2d> u_du = ProjectRays(K, dist, at_du);
    const std::vector<cv::Point2d> u_dv = ProjectRays(K, dist, at_dv);
    std::vector<size_t> still_active;
    for (size_t b = 0; b < stepping.size(); ++b) {
      const size_t a = stepping[b], i = active[a];
      Eigen::Matrix2d J;
      J << (u_du[b].x - u[a].x) / kStep, (u_dv[b].x - u[a].x) / kStep, (u_du[b].y - u[a].y) / kStep,
          (u_dv[b].y - u[a].y) / kStep;
      determinant[i] = J.determinant();
      has_jacobian[i] = 1;
      if (converged[i]) continue;
      const Eigen::Vector2d step =
          J.partialPivLu().solve(Eigen::Vector2d(u[a].x - target[i].x, u[a].y - target[i].y));
      if (!step.allFinite()) continue;
      x[i] -= cv::Point2d(step.x(), step.y());
      still_active.push_back(i);
    }
    active.swap(still_active);
  }
  for (size_t i = 0; i < n; ++i) {
    // Where the projection keeps its orientation (the principal point's branch).
    const bool ok = converged[i] && has_jacobian[i] && determinant[i] > 0.0;
    (*out)[begin + i] = ok ? Eigen::Vector2d(x[i].x, x[i].y) : Eigen::Vector2d(kNaN, kNaN);
  }
}

}  // namespace

std::vector<Eigen::Vector2d> UndistortPoints(const CameraModel& camera,
                                             const std::vector<Eigen::Vector2d>& pixels) {
  std::vector<Eigen::Vector2d> out(pixels.size());
  if (pixels.empty()) return out;
  cv::Mat K;
  cv::eigen2cv(camera.K, K);
  const cv::Mat dist(camera.dist, true);
  constexpr size_t kChunk = 4096;
  const int chunks = static_cast<int>((pixels.size() + kChunk - 1) / kChunk);
  cv::parallel_for_(cv::Range(0, chunks), [&](const cv::Range& range) {
    for (int c = range.start; c < range.end; ++c) {
      UndistortRange(K, dist, pixels, c * kChunk, std::min(pixels.size(), (c + 1) * kChunk), &out);
    }
  });
  return out;
}

}  // namespace axzb
