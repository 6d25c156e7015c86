#include "axzb/images/render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"  // kPi

namespace axzb {
namespace {

// What the target plane shows at a point: one of three levels.
enum Level : uint8_t { kBlack = 0, kWhite = 1, kBackground = 2 };

// The analytic pattern of a target in its own plane (the layouts of render.h).
class Pattern {
 public:
  Pattern(const Target& target, const RenderOptions& options)
      : t_(target), inv_square_(1.0 / target.square) {
    const double q = options.quiet_zone;
    switch (t_.type) {
      case TargetType::kChessboard:
        lo_ = Eigen::Vector2d(-t_.square, -t_.square) * (1.0 + q);
        hi_ = Eigen::Vector2d(t_.cols * t_.square, t_.rows * t_.square) +
              Eigen::Vector2d::Constant(q * t_.square);
        break;
      case TargetType::kCharuco: {
        lo_ = Eigen::Vector2d::Constant(-q * t_.square);
        hi_ = Eigen::Vector2d(t_.squares_x, t_.squares_y) * t_.square +
              Eigen::Vector2d::Constant(q * t_.square);
        SetUpMarkers();
        break;
      }
      case TargetType::kCircleGrid:
      case TargetType::kAsymmetricCircleGrid: {
        const bool asymmetric = t_.type == TargetType::kAsymmetricCircleGrid;
        const double spacing = asymmetric ? std::sqrt(2.0) * t_.square : t_.square;
        radius2_ = std::pow(0.5 * options.circle_diameter * spacing, 2);
        const double width = asymmetric ? (2 * (t_.cols - 1) + (t_.rows > 1 ? 1 : 0)) * t_.square
                                        : (t_.cols - 1) * t_.square;
        lo_ = Eigen::Vector2d::Constant(-q * spacing);
        hi_ = Eigen::Vector2d(width, (t_.rows - 1) * t_.square) +
              Eigen::Vector2d::Constant(q * spacing);
        break;
      }
    }
  }

  // The level at (x, y) of the target plane, for a pattern of type T.
  template <TargetType T>
  Level At(double x, double y) const {
    if (!(x >= lo_.x() && x <= hi_.x() && y >= lo_.y() && y <= hi_.y())) return kBackground;
    const double s = t_.square;
    if constexpr (T == TargetType::kChessboard) {
      const int i = static_cast<int>(std::floor(x * inv_square_)) + 1;
      const int j = static_cast<int>(std::floor(y * inv_square_)) + 1;
      if (i < 0 || j < 0 || i > t_.cols || j > t_.rows) return kWhite;
      return (i + j) % 2 == 0 ? kBlack : kWhite;
    } else if constexpr (T == TargetType::kCharuco) {
      const int i = static_cast<int>(std::floor(x * inv_square_));
      const int j = static_cast<int>(std::floor(y * inv_square_));
      if (i < 0 || j < 0 || i >= t_.squares_x || j >= t_.squares_y) return kWhite;
      const int m = marker_of_square_[j * t_.squares_x + i];
      if (m < 0) return kBlack;
      const Marker& marker = markers_[m];
      const double dx = x - marker.origin.x(), dy = y - marker.origin.y();
      const double a = dx * marker.axis_u.x() + dy * marker.axis_u.y();  // in cells
      const double b = dx * marker.axis_v.x() + dy * marker.axis_v.y();
      if (a < 0.0 || b < 0.0 || a >= cells_ || b >= cells_) return kWhite;
      return marker.bits(static_cast<int>(b), static_cast<int>(a)) ? kWhite : kBlack;
    } else if constexpr (T == TargetType::kCircleGrid) {
      const int j = std::clamp(static_cast<int>(std::floor(x * inv_square_ + 0.5)), 0, t_.cols - 1);
      const int i = std::clamp(static_cast<int>(std::floor(y * inv_square_ + 0.5)), 0, t_.rows - 1);
      return Inside(x - j * s, y - i * s) ? kBlack : kWhite;
    } else {
      const int i0 = static_cast<int>(std::floor(y * inv_square_));
      for (int i = std::max(i0, 0); i <= std::min(i0 + 1, t_.rows - 1); ++i) {
        const double offset = (i % 2) * s;
        const int j = std::clamp(
            static_cast<int>(std::floor((x - offset) * 0.5 * inv_square_ + 0.5)), 0, t_.cols - 1);
        if (Inside(x - (2 * j * s + offset), y - i * s)) return kBlack;
      }
      return kWhite;
    }
  }

 private:
  struct Marker {
    Eigen::Vector2d origin;          // objPoints corner 0: the marker image's top-left
    Eigen::Vector2d axis_u, axis_v;  // target plane -> cells along corners 0-1 and 0-3
    cv::Mat1b bits;                  // cells x cells, drawMarker's image, one pixel per cell
  };

  bool Inside(double dx, double dy) const { return dx * dx + dy * dy < radius2_; }

  void SetUpMarkers() {
    const cv::Ptr<cv::aruco::Dictionary> dictionary =
        cv::aruco::getPredefinedDictionary(*ArucoDictionaryId(t_.dictionary));
    const cv::Ptr<cv::aruco::CharucoBoard> board =
        cv::aruco::CharucoBoard::create(t_.squares_x, t_.squares_y, static_cast<float>(t_.square),
                                        static_cast<float>(t_.marker), dictionary);
    cells_ = dictionary->markerSize + 2;
    marker_of_square_.assign(t_.squares_x * t_.squares_y, -1);
    for (size_t m = 0; m < board->ids.size(); ++m) {
      const std::vector<cv::Point3f>& c = board->objPoints[m];
      Marker marker;
      marker.origin = Eigen::Vector2d(c[0].x, c[0].y);
      const Eigen::Vector2d e_u = Eigen::Vector2d(c[1].x, c[1].y) - marker.origin;
      const Eigen::Vector2d e_v = Eigen::Vector2d(c[3].x, c[3].y) - marker.origin;
      marker.axis_u = e_u * (cells_ / e_u.squaredNorm());
      marker.axis_v = e_v * (cells_ / e_v.squaredNorm());
      cv::aruco::drawMarker(dictionary, board->ids[m], cells_, marker.bits, 1);
      const Eigen::Vector2d centre = 0.25 * Eigen::Vector2d(c[0].x + c[1].x + c[2].x + c[3].x,
                                                            c[0].y + c[1].y + c[2].y + c[3].y);
      const int i = static_cast<int>(std::floor(centre.x() / t_.square));
      const int j = static_cast<int>(std::floor(centre.y() / t_.square));
      if (i >= 0 && j >= 0 && i < t_.squares_x && j < t_.squares_y) {
        marker_of_square_[j * t_.squares_x + i] = static_cast<int>(markers_.size());
      }
      markers_.push_back(marker);
    }
  }

  Target t_;
  double inv_square_;
  Eigen::Vector2d lo_, hi_;  // the board with its quiet zone
  double radius2_ = 0.0;
  int cells_ = 0;
  std::vector<Marker> markers_;
  std::vector<int> marker_of_square_;
};

// The box-filtered levels of every pixel. Within a pixel the ray is
// linearized about the pixel centre (the lattice's central differences), so
// a sample's plane coordinates are q0 + o_u dq_u + o_v dq_v, dehomogenized.
template <TargetType T>
void Rasterize(const Pattern& pattern, const cv::Mat& rays, const Eigen::Matrix3d& Hinv,
               bool plane_visible, const float* level_of, int s, double gradient,
               cv::Mat1f* image) {
  const int width = image->cols, height = image->rows;
  // Sample (i, j) of the s x s at column i s + j, row j s + i of an s^2 x s^2
  // grid over the pixel: no two samples share a column or a row.
  // Plain scalars in the loop below: it runs s^2 times per pixel.
  std::vector<double> offset_u, offset_v;
  for (int j = 0; j < s; ++j) {
    for (int i = 0; i < s; ++i) {
      offset_u.push_back((i * s + j + 0.5) / (s * s) - 0.5);
      offset_v.push_back((j * s + i + 0.5) / (s * s) - 0.5);
    }
  }
  const int samples = s * s;
  const float inv_samples = 1.0f / static_cast<float>(samples);
  const float all_background = level_of[kBackground] * static_cast<float>(samples);
  cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      const cv::Vec2d* above = rays.ptr<cv::Vec2d>(v);
      const cv::Vec2d* row = rays.ptr<cv::Vec2d>(v + 1);
      const cv::Vec2d* below = rays.ptr<cv::Vec2d>(v + 2);
      float* out = image->ptr<float>(v);
      for (int u = 0; u < width; ++u) {
        const cv::Vec2d n = row[u + 1];
        const cv::Vec2d n_u = 0.5 * (row[u + 2] - row[u]);
        const cv::Vec2d n_v = 0.5 * (below[u + 1] - above[u + 1]);
        float sum = all_background;
        if (plane_visible && std::isfinite(n[0] + n[1] + n_u[0] + n_u[1] + n_v[0] + n_v[1])) {
          sum = 0.0f;
          const Eigen::Vector3d q0 = Hinv * Eigen::Vector3d(n[0], n[1], 1.0);
          const Eigen::Vector3d dq_u = Hinv.leftCols<2>() * Eigen::Vector2d(n_u[0], n_u[1]);
          const Eigen::Vector3d dq_v = Hinv.leftCols<2>() * Eigen::Vector2d(n_v[0], n_v[1]);
          const double x0 = q0.x(), y0 = q0.y(), z0 = q0.z();
          const double xu = dq_u.x(), yu = dq_u.y(), zu = dq_u.z();
          const double xv = dq_v.x(), yv = dq_v.y(), zv = dq_v.z();
          for (int k = 0; k < samples; ++k) {
            const double a = offset_u[k], b = offset_v[k];
            const double z = z0 + a * zu + b * zv;
            Level level = kBackground;
            if (z > 0.0) {
              const double inv_z = 1.0 / z;
              level = pattern.At<T>((x0 + a * xu + b * xv) * inv_z, (y0 + a * yu + b * yv) * inv_z);
            }
            sum += level_of[level];
          }
        }
        const double light = width > 1 ? 1.0 + gradient * (u / (width - 1.0) - 0.5) : 1.0;
        out[u] = static_cast<float>(sum * inv_samples * light);
      }
    }
  });
}

}  // namespace

bool RenderOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& m) {
    *error = "render options: " + m;
    return false;
  };
  const auto level = [](double v) { return std::isfinite(v) && v >= 0.0 && v <= 255.0; };
  if (supersampling < 1 || supersampling > 16) return fail("supersampling must be in 1..16");
  if (!level(black) || !level(white) || !level(background)) {
    return fail("black, white and background must be grey levels in [0, 255]");
  }
  if (!(std::isfinite(illumination_gradient) && std::abs(illumination_gradient) < 2.0)) {
    return fail("illumination_gradient must be in (-2, 2)");
  }
  if (!(std::isfinite(blur_sigma_px) && blur_sigma_px >= 0.0))
    return fail("blur_sigma_px must be >= 0");
  if (!(std::isfinite(noise_sigma) && noise_sigma >= 0.0)) return fail("noise_sigma must be >= 0");
  if (jpeg_quality < 0 || jpeg_quality > 100) return fail("jpeg_quality must be in 0..100");
  if (!(std::isfinite(quiet_zone) && quiet_zone >= 0.0)) return fail("quiet_zone must be >= 0");
  if (!(circle_diameter > 0.0 && circle_diameter < 1.0))
    return fail("circle_diameter must be in (0, 1)");
  return true;
}

CameraRays ComputeCameraRays(const CameraModel& camera) {
  CameraRays rays;
  rays.camera = camera;
  std::string error;
  if (!camera.IsValid(&error)) return rays;
  const int w = camera.width + 2, h = camera.height + 2;
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(static_cast<size_t>(w) * h);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) pixels.emplace_back(c - 1.0, r - 1.0);
  }
  const std::vector<Eigen::Vector2d> normalized = UndistortPoints(camera, pixels);
  rays.normalized.create(h, w, CV_64FC2);
  for (int r = 0; r < h; ++r) {
    cv::Vec2d* row = rays.normalized.ptr<cv::Vec2d>(r);
    for (int c = 0; c < w; ++c) {
      const Eigen::Vector2d& n = normalized[static_cast<size_t>(r) * w + c];
      row[c] = cv::Vec2d(n.x(), n.y());
    }
  }
  return rays;
}

StatusOr<RenderedTarget> RenderTarget(const CameraRays& rays, const Target& target,
                                      const Rigid3& camera_from_target,
                                      const RenderOptions& options) {
  RenderedTarget out;
  std::string error;
  if (!target.IsValid(&error) || !rays.camera.IsValid(&error)) {
    return Check::Fail(Status::kInvalidInput, error);
  }
  if (!options.IsValid(&error)) {
    return Check::Fail(Status::kInvalidOptions, error);
  }
  const CameraModel& camera = rays.camera;
  const int width = camera.width, height = camera.height;
  if (rays.normalized.rows != height + 2 || rays.normalized.cols != width + 2 ||
      rays.normalized.type() != CV_64FC2) {
    return Check::Fail(Status::kInvalidInput,
                            "camera rays do not match their camera (use ComputeCameraRays)");
  }
  if (!camera_from_target.rotation.allFinite() || !camera_from_target.translation.allFinite()) {
    return Check::Fail(Status::kInvalidInput, "camera_from_target is not finite");
  }

  // A sample's ray (x, y, 1) meets the plane at (X, Y) with (X, Y, 1) ~ inv(H) (x, y, 1),
  // H = [r1 r2 t]; in front of the camera when the third coordinate is > 0.
  Eigen::Matrix3d H;
  H.col(0) = camera_from_target.rotation.col(0);
  H.col(1) = camera_from_target.rotation.col(1);
  H.col(2) = camera_from_target.translation;
  const bool plane_visible = std::abs(H.determinant()) > 1e-12 * std::pow(H.norm(), 3);
  const Eigen::Matrix3d Hinv =
      plane_visible ? Eigen::Matrix3d(H.inverse()) : Eigen::Matrix3d::Zero();
  const bool from_behind = camera_from_target.Inverse().translation.z() >= 0.0;

  const Pattern pattern(target, options);
  const float levels[3] = {static_cast<float>(options.black), static_cast<float>(options.white),
                           static_cast<float>(options.background)};
  const float blank[3] = {levels[1], levels[1], levels[2]};
  const float* const level_of = from_behind ? blank : levels;

  cv::Mat1f image(height, width);
  const auto rasterize = [&](auto type) {
    Rasterize<decltype(type)::value>(pattern, rays.normalized, Hinv, plane_visible, level_of,
                                     options.supersampling, options.illumination_gradient, &image);
  };
  switch (target.type) {
    case TargetType::kChessboard:
      rasterize(std::integral_constant<TargetType, TargetType::kChessboard>());
      break;
    case TargetType::kCharuco:
      rasterize(std::integral_constant<TargetType, TargetType::kCharuco>());
      break;
    case TargetType::kCircleGrid:
      rasterize(std::integral_constant<TargetType, TargetType::kCircleGrid>());
      break;
    case TargetType::kAsymmetricCircleGrid:
      rasterize(std::integral_constant<TargetType, TargetType::kAsymmetricCircleGrid>());
      break;
  }

  if (options.blur_sigma_px > 0.0) {
    cv::GaussianBlur(image, image, cv::Size(0, 0), options.blur_sigma_px, options.blur_sigma_px,
                     cv::BORDER_REFLECT);
  }
  if (options.noise_sigma > 0.0) {
    Rng rng(options.seed);
    for (int v = 0; v < height; ++v) {
      float* row = image.ptr<float>(v);
      for (int u = 0; u < width; ++u)
        row[u] += static_cast<float>(options.noise_sigma * rng.Gaussian());
    }
  }
  cv::Mat gray;
  image.convertTo(gray, CV_8U);  // rounds to nearest, saturates
  if (options.jpeg_quality > 0) {
    std::vector<uchar> buffer;
    cv::imencode(".jpg", gray, buffer, {cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality});
    gray = cv::imdecode(buffer, cv::IMREAD_GRAYSCALE);
  }
  out.image = gray;

  const std::vector<Eigen::Vector3d> points = target.Points();
  const std::vector<Eigen::Vector2d> pixels = ProjectPoints(camera, camera_from_target, points);
  for (size_t k = 0; k < points.size(); ++k) {
    const double z = (camera_from_target * points[k]).z();
    const Eigen::Vector2d& p = pixels[k];
    if (z > 0.0 && p.x() >= 0.0 && p.y() >= 0.0 && p.x() <= width - 1.0 && p.y() <= height - 1.0) {
      out.truth.ids.push_back(static_cast<int>(k));
      out.truth.pixels.push_back(p);
    }
  }
  return out;
}

StatusOr<RenderedTarget> RenderTarget(const CameraModel& camera, const Target& target,
                                      const Rigid3& camera_from_target,
                                      const RenderOptions& options) {
  return RenderTarget(ComputeCameraRays(camera), target, camera_from_target, options);
}

Rigid3 ViewOfTarget(const Target& target, double distance, double tilt, double azimuth,
                    double roll) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  const std::vector<Eigen::Vector3d> points = target.Points();
  for (const Eigen::Vector3d& p : points) centre += p;
  if (!points.empty()) centre /= static_cast<double>(points.size());
  // The camera's axes in the target frame: z along the line of sight, x as
  // close to the target's x as that allows, then the roll about z.
  const Eigen::Vector3d z(-std::sin(tilt) * std::cos(azimuth), -std::sin(tilt) * std::sin(azimuth),
                          std::cos(tilt));
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitY().cross(z);
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  const Eigen::Vector3d x_rolled = std::cos(roll) * x + std::sin(roll) * y;
  const Eigen::Vector3d y_rolled = z.cross(x_rolled);
  Eigen::Matrix3d target_from_camera_rotation;
  target_from_camera_rotation << x_rolled, y_rolled, z;
  const Rigid3 target_from_camera(target_from_camera_rotation, centre - distance * z);
  return target_from_camera.Inverse();
}

bool ViewSamplingOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& m) {
    *error = "view sampling options: " + m;
    return false;
  };
  if (!(min_tilt_deg >= 0.0 && min_tilt_deg <= max_tilt_deg && max_tilt_deg < 85.0)) {
    return fail("tilts must satisfy 0 <= min_tilt_deg <= max_tilt_deg < 85");
  }
  if (!(max_roll_deg >= 0.0 && max_roll_deg <= 180.0))
    return fail("max_roll_deg must be in [0, 180]");
  if (!(min_fill > 0.0 && min_fill <= max_fill && max_fill <= 1.0)) {
    return fail("fills must satisfy 0 < min_fill <= max_fill <= 1");
  }
  if (!(std::isfinite(margin_px) && margin_px >= 0.0)) return fail("margin_px must be >= 0");
  if (max_attempts < 1) return fail("max_attempts must be >= 1");
  return true;
}

std::vector<Rigid3> SampleViews(const Target& target, const CameraModel& camera, int count,
                                uint64_t seed, const ViewSamplingOptions& options) {
  std::vector<Rigid3> views;
  std::string error;
  if (!target.IsValid(&error) || !camera.IsValid(&error) || !options.IsValid(&error)) return views;
  const std::vector<Eigen::Vector3d> points = target.Points();
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double fx = camera.K(0, 0), fy = camera.K(1, 1);
  const double degree = kPi / 180.0;
  Rng rng(seed);
  for (int v = 0; v < count; ++v) {
    for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
      const double tilt = rng.Uniform(options.min_tilt_deg, options.max_tilt_deg) * degree;
      const double azimuth = rng.Uniform(0.0, 2.0 * kPi);
      const double roll = rng.Uniform(-options.max_roll_deg, options.max_roll_deg) * degree;
      const double fill = rng.Uniform(options.min_fill, options.max_fill);
      const double distance = std::max(fx * (hi.x() - lo.x()) / (fill * camera.width),
                                       fy * (hi.y() - lo.y()) / (fill * camera.height));
      Rigid3 view = ViewOfTarget(target, distance, tilt, azimuth, roll);
      // Shift the target within the image: by up to the free part of the image.
      const double shift_u = rng.Uniform(-0.5, 0.5) * (1.0 - fill) * camera.width;
      const double shift_v = rng.Uniform(-0.5, 0.5) * (1.0 - fill) * camera.height;
      view.translation += Eigen::Vector3d(shift_u * distance / fx, shift_v * distance / fy, 0.0);
      bool inside = true;
      const std::vector<Eigen::Vector2d> pixels = ProjectPoints(camera, view, points);
      for (size_t k = 0; k < points.size() && inside; ++k) {
        const Eigen::Vector2d& p = pixels[k];
        const double m = options.margin_px;
        inside = (view * points[k]).z() > 0.0 && p.allFinite() && p.x() >= m && p.y() >= m &&
                 p.x() <= camera.width - 1.0 - m && p.y() <= camera.height - 1.0 - m;
      }
      if (inside) {
        views.push_back(view);
        break;
      }
    }
  }
  return views;
}

}  // namespace axzb
