#include "axzb/images/detect.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <thread>
#include <utility>

#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "axzb/images/internal/cores.h"

namespace axzb {
namespace {

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3g", v);
  return buffer;
}

Detection NotFound(std::string reason) {
  Detection d;
  d.reason = std::move(reason);
  return d;
}

std::string Size(const Target& t) {
  return std::to_string(t.cols) + " x " + std::to_string(t.rows);
}

// ---- Ordering (detect.h) -------------------------------------------------

// perm[k] = the detector's index of the point that becomes point k.
using Permutation = std::vector<int>;

// A grid point (column i, row j) and maps of the grid onto itself.
struct Cell {
  int i, j;
};
using GridMap = Cell (*)(Cell c, int cols, int rows);
Cell Identity(Cell c, int, int) { return c; }
Cell Rotate180(Cell c, int cols, int rows) { return {cols - 1 - c.i, rows - 1 - c.j}; }
Cell MirrorRows(Cell c, int, int rows) { return {c.i, rows - 1 - c.j}; }
// Square grids only (cols == rows == n): the quarter turns.
Cell Rotate90(Cell c, int n, int) { return {n - 1 - c.j, c.i}; }
Cell Rotate270(Cell c, int n, int) { return {c.j, n - 1 - c.i}; }

Permutation GridPermutation(int cols, int rows, GridMap map) {
  Permutation p(static_cast<size_t>(cols) * rows);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      const Cell from = map({i, j}, cols, rows);
      p[j * cols + i] = from.j * cols + from.i;
    }
  }
  return p;
}

std::vector<cv::Point2f> Apply(const Permutation& p, const std::vector<cv::Point2f>& points) {
  std::vector<cv::Point2f> out(points.size());
  for (size_t k = 0; k < p.size(); ++k) out[k] = points[p[k]];
  return out;
}

// > 0 when going from the grid's x axis to its y axis turns clockwise on the
// screen (u right, v down): the printed face seen, z away from the camera.
double Handedness(const std::vector<cv::Point2f>& p, int cols, int rows) {
  double sum = 0.0;
  for (int j = 0; j + 1 < rows; ++j) {
    for (int i = 0; i + 1 < cols; ++i) {
      const cv::Point2f o = p[j * cols + i];
      const cv::Point2f a = p[j * cols + i + 1] - o, b = p[(j + 1) * cols + i] - o;
      sum += static_cast<double>(a.x) * b.y - static_cast<double>(a.y) * b.x;
    }
  }
  return sum;
}

double SampleGrey(const cv::Mat& grey, cv::Point2f p) {
  const int x0 = static_cast<int>(std::floor(p.x)), y0 = static_cast<int>(std::floor(p.y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= grey.cols || y0 + 1 >= grey.rows) return -1.0;
  const double tx = p.x - x0, ty = p.y - y0;
  const auto at = [&](int x, int y) { return static_cast<double>(grey.at<uchar>(y, x)); };
  return (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x0 + 1, y0)) +
         ty * ((1 - tx) * at(x0, y0 + 1) + tx * at(x0 + 1, y0 + 1));
}

// Mean grey of the inner squares that the numbering says are white minus
// that of the ones it says are black (square between corners (i, j) and
// (i + 1, j + 1) is black when i + j is even, render.h / detect.h).
double ChessboardColourScore(const cv::Mat& grey, const std::vector<cv::Point2f>& p, int cols,
                             int rows) {
  double sum[2] = {0.0, 0.0};
  int count[2] = {0, 0};
  for (int j = 0; j + 1 < rows; ++j) {
    for (int i = 0; i + 1 < cols; ++i) {
      const cv::Point2f c[4] = {p[j * cols + i], p[j * cols + i + 1], p[(j + 1) * cols + i],
                                p[(j + 1) * cols + i + 1]};
      const cv::Point2f centre = 0.25f * (c[0] + c[1] + c[2] + c[3]);
      const int colour = (i + j) % 2 == 0 ? 0 : 1;  // 0 black, 1 white
      for (int q = -1; q < 4; ++q) {
        const double g = SampleGrey(grey, q < 0 ? centre : 0.5f * (centre + c[q]));
        if (g < 0.0) continue;
        sum[colour] += g;
        ++count[colour];
      }
    }
  }
  if (count[0] == 0 || count[1] == 0) return 0.0;
  return sum[1] / count[1] - sum[0] / count[0];
}

// Puts a grid detector's numbering into the convention of detect.h; returns
// whether the numbering was ambiguous.
bool CanonicalizeGrid(const cv::Mat& grey, const Target& target, std::vector<cv::Point2f>* points) {
  const int cols = target.cols, rows = target.rows;
  const bool asymmetric = target.type == TargetType::kAsymmetricCircleGrid;
  // Mirror back a left-handed numbering when the layout allows the mirror.
  if (Handedness(*points, cols, rows) < 0.0 && (!asymmetric || rows % 2 == 1)) {
    *points = Apply(GridPermutation(cols, rows, MirrorRows), *points);
  }
  std::vector<Permutation> symmetric;  // the layout's rotations, identity first
  symmetric.push_back(GridPermutation(cols, rows, Identity));
  switch (target.type) {
    case TargetType::kChessboard:
      if ((cols + rows) % 2 == 1) {
        if (ChessboardColourScore(grey, *points, cols, rows) < 0.0) {
          *points = Apply(GridPermutation(cols, rows, Rotate180), *points);
        }
        return false;
      }
      symmetric.push_back(GridPermutation(cols, rows, Rotate180));
      break;
    case TargetType::kCircleGrid:
      symmetric.push_back(GridPermutation(cols, rows, Rotate180));
      if (cols == rows) {
        symmetric.push_back(GridPermutation(cols, rows, Rotate90));
        symmetric.push_back(GridPermutation(cols, rows, Rotate270));
      }
      break;
    case TargetType::kAsymmetricCircleGrid:
      if (rows % 2 == 1) return false;
      symmetric.push_back(GridPermutation(cols, rows, Rotate180));
      break;
    case TargetType::kCharuco:
      return false;
  }
  size_t best = 0;
  double best_sum = 0.0;
  for (size_t c = 0; c < symmetric.size(); ++c) {
    const cv::Point2f p0 = (*points)[symmetric[c][0]];
    const double s = static_cast<double>(p0.x) + p0.y;
    if (c == 0 || s < best_sum) {
      best = c;
      best_sum = s;
    }
  }
  *points = Apply(symmetric[best], *points);
  return true;
}

// ---- Detectors -----------------------------------------------------------

Detection Found(const std::vector<cv::Point2f>& points, const std::vector<int>& ids) {
  Detection d;
  d.found = true;
  d.observation.ids = ids;
  d.observation.pixels.reserve(points.size());
  for (const cv::Point2f& p : points) d.observation.pixels.emplace_back(p.x, p.y);
  return d;
}

std::vector<int> AllIds(int n) {
  std::vector<int> ids(n);
  std::iota(ids.begin(), ids.end(), 0);
  return ids;
}

void RefineChessboardCorners(const cv::Mat& grey, int cols, int rows, int half_window,
                             std::vector<cv::Point2f>* corners) {
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-4);
  if (half_window > 0) {
    cv::cornerSubPix(grey, *corners, cv::Size(half_window, half_window), cv::Size(-1, -1),
                     criteria);
    return;
  }
  // Per corner: 0.4 times the smallest L-infinity distance to its eight grid
  // neighbours, in [2, 10]; corners of one window size refined together.
  std::vector<std::vector<int>> by_window(11);
  const std::vector<cv::Point2f>& p = *corners;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      const int k = j * cols + i;
      double nearest = 1e30;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          if ((di == 0 && dj == 0) || i + di < 0 || j + dj < 0 || i + di >= cols || j + dj >= rows)
            continue;
          const cv::Point2f d = p[(j + dj) * cols + i + di] - p[k];
          nearest = std::min(nearest, static_cast<double>(std::max(std::abs(d.x), std::abs(d.y))));
        }
      }
      by_window[static_cast<int>(std::clamp(0.4 * nearest, 2.0, 10.0))].push_back(k);
    }
  }
  for (int w = 2; w <= 10; ++w) {
    if (by_window[w].empty()) continue;
    std::vector<cv::Point2f> group;
    for (int k : by_window[w]) group.push_back(p[k]);
    cv::cornerSubPix(grey, group, cv::Size(w, w), cv::Size(-1, -1), criteria);
    for (size_t g = 0; g < group.size(); ++g) (*corners)[by_window[w][g]] = group[g];
  }
}

// A grid target's detection: every point found (else `not_found`), put in
// the target's order (CanonicalizeGrid), with the ambiguity of that order.
Detection FullGrid(const cv::Mat& grey, const Target& target, bool found,
                   std::vector<cv::Point2f> points, const std::string& not_found) {
  if (!found || points.size() != static_cast<size_t>(target.NumPoints())) return NotFound(not_found);
  const bool ambiguous = CanonicalizeGrid(grey, target, &points);
  Detection d = Found(points, AllIds(target.NumPoints()));
  d.orientation_ambiguous = ambiguous;
  return d;
}

Detection DetectChessboard(const cv::Mat& grey, const Target& target,
                           const DetectionOptions& options) {
  const cv::Size size(target.cols, target.rows);
  std::vector<cv::Point2f> corners;
  bool found = false;
  if (options.chessboard_detector == ChessboardDetector::kClassic) {
    found = cv::findChessboardCorners(grey, size, corners,
                                      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
    if (found)
      RefineChessboardCorners(grey, target.cols, target.rows, options.subpix_half_window, &corners);
  } else {
    found = cv::findChessboardCornersSB(grey, size, corners,
                                        cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY);
  }
  return FullGrid(grey, target, found, std::move(corners),
                  "chessboard " + Size(target) + " not found (" +
                      ChessboardDetectorToString(options.chessboard_detector) + ")");
}

Detection DetectCircleGrid(const cv::Mat& grey, const Target& target,
                           const DetectionOptions& options) {
  const bool asymmetric = target.type == TargetType::kAsymmetricCircleGrid;
  cv::SimpleBlobDetector::Params params;
  params.minArea = 9.0f;
  params.maxArea = std::max(10.0f, static_cast<float>(grey.total()) / target.NumPoints());
  const cv::Ptr<cv::FeatureDetector> blobs = cv::SimpleBlobDetector::create(params);
  int flags = asymmetric ? cv::CALIB_CB_ASYMMETRIC_GRID : cv::CALIB_CB_SYMMETRIC_GRID;
  if (options.circles_clustering) flags |= cv::CALIB_CB_CLUSTERING;
  std::vector<cv::Point2f> centres;
  const bool found =
      cv::findCirclesGrid(grey, cv::Size(target.cols, target.rows), centres, flags, blobs);
  return FullGrid(grey, target, found, std::move(centres),
                  std::string(asymmetric ? "asymmetric circle grid " : "circle grid ") +
                      Size(target) + " not found");
}

Detection DetectCharuco(const cv::Mat& grey, const Target& target,
                        const DetectionOptions& options) {
  const cv::Ptr<cv::aruco::Dictionary> dictionary =
      cv::aruco::getPredefinedDictionary(*ArucoDictionaryId(target.dictionary));
  const cv::Ptr<cv::aruco::CharucoBoard> board = cv::aruco::CharucoBoard::create(
      target.squares_x, target.squares_y, static_cast<float>(target.square),
      static_cast<float>(target.marker), dictionary);
  cv::Mat K, dist;
  if (options.camera) {
    cv::eigen2cv(options.camera->K, K);
    dist = cv::Mat(options.camera->dist, true);
  }
  const cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  std::vector<std::vector<cv::Point2f>> markers, rejected;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(grey, dictionary, markers, marker_ids, params, rejected);
  if (!marker_ids.empty()) {
    cv::aruco::refineDetectedMarkers(grey, board, markers, marker_ids, rejected, K, dist, 10.0f,
                                     3.0f, true, cv::noArray(), params);
  }
  if (marker_ids.empty()) return NotFound("no ArUco marker of " + target.dictionary + " found");
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(markers, marker_ids, grey, board, corners, ids, K, dist, 2);
  if (static_cast<int>(ids.size()) < options.charuco_min_corners) {
    return NotFound("only " + std::to_string(ids.size()) + " ChArUco corners (need " +
                    std::to_string(options.charuco_min_corners) + ")");
  }
  // cornerSubPix again to convergence; the window inside the marker-free
  // square around the corner.
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-4);
  for (cv::Point2f& c : corners) {
    double nearest = 1e30;
    for (const std::vector<cv::Point2f>& m : markers) {
      for (const cv::Point2f& q : m) nearest = std::min(nearest, cv::norm(c - q));
    }
    const int w = static_cast<int>(std::clamp(nearest / std::sqrt(2.0), 1.0, 10.0));
    std::vector<cv::Point2f> one{c};
    cv::cornerSubPix(grey, one, cv::Size(w, w), cv::Size(-1, -1), criteria);
    c = one[0];
  }
  std::vector<size_t> order(ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ids[a] < ids[b]; });
  std::vector<cv::Point2f> sorted_corners;
  std::vector<int> sorted_ids;
  for (size_t k : order) {
    sorted_corners.push_back(corners[k]);
    sorted_ids.push_back(ids[k]);
  }
  return Found(sorted_corners, sorted_ids);
}

// The checks of the public entry points that do not depend on the image.
bool ValidInputs(const Target& target, const DetectionOptions& options, std::string* error) {
  return target.IsValid(error) && options.IsValid(error);
}

Detection DetectValidated(const cv::Mat& image, const Target& target,
                          const DetectionOptions& options) {
  if (image.empty()) return NotFound("empty image");
  if (image.depth() != CV_8U ||
      !(image.channels() == 1 || image.channels() == 3 || image.channels() == 4)) {
    return NotFound("image must be 8-bit with 1, 3 or 4 channels, got " +
                    cv::typeToString(image.type()));
  }
  if (image.dims != 2) return NotFound("image must be two-dimensional");
  if (options.camera &&
      (image.cols != options.camera->width || image.rows != options.camera->height)) {
    return NotFound("image is " + std::to_string(image.cols) + " x " + std::to_string(image.rows) +
                    ", the camera's " + std::to_string(options.camera->width) + " x " +
                    std::to_string(options.camera->height));
  }
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  } else {
    grey = image;
  }
  Detection d;
  switch (target.type) {
    case TargetType::kChessboard:
      d = DetectChessboard(grey, target, options);
      break;
    case TargetType::kCharuco:
      d = DetectCharuco(grey, target, options);
      break;
    case TargetType::kCircleGrid:
    case TargetType::kAsymmetricCircleGrid:
      d = DetectCircleGrid(grey, target, options);
      break;
  }
  if (!d.found) return d;
  d.homography = ComputeHomographyResiduals(target, d.observation, options.camera);
  if (options.homography_threshold_px > 0.0) {
    if (!d.homography.valid) {
      d.found = false;
      d.reason = "homography check: " + d.homography.message;
    } else if (options.homography_statistic == HomographyStatistic::kMax &&
               d.homography.max_px > options.homography_threshold_px) {
      d.found = false;
      d.reason = "homography check: largest residual " + Number(d.homography.max_px) +
                 " px (point " + std::to_string(d.homography.worst_id) + ") exceeds " +
                 Number(options.homography_threshold_px) + " px; rms " +
                 Number(d.homography.rms_px) + " px over " +
                 std::to_string(d.homography.num_points) + " points";
    } else if (options.homography_statistic == HomographyStatistic::kMean &&
               d.homography.mean_px > options.homography_threshold_px) {
      d.found = false;
      d.reason = "homography check: mean residual " + Number(d.homography.mean_px) +
                 " px exceeds " + Number(options.homography_threshold_px) + " px; largest " +
                 Number(d.homography.max_px) + " px (point " +
                 std::to_string(d.homography.worst_id) + ") over " +
                 std::to_string(d.homography.num_points) + " points";
    }
  }
  return d;
}

}  // namespace

const char* ChessboardDetectorToString(ChessboardDetector detector) {
  return detector == ChessboardDetector::kClassic ? "classic" : "sb";
}

std::optional<ChessboardDetector> StringToChessboardDetector(const std::string& name) {
  if (name == "classic") return ChessboardDetector::kClassic;
  if (name == "sb") return ChessboardDetector::kSectorBased;
  return std::nullopt;
}

bool DetectionOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& m) {
    *error = "detection options: " + m;
    return false;
  };
  if (subpix_half_window < 0 || subpix_half_window > 50)
    return fail("subpix_half_window must be in 0..50");
  if (charuco_min_corners < 4) return fail("charuco_min_corners must be >= 4");
  if (!(std::isfinite(homography_threshold_px) && homography_threshold_px >= 0.0)) {
    return fail("homography_threshold_px must be >= 0");
  }
  if (threads < 0) return fail("threads must be >= 0");
  if (camera && !camera->IsValid(error)) {
    *error = "detection options: " + *error;
    return false;
  }
  return true;
}

HomographyResiduals ComputeHomographyResiduals(const Target& target,
                                               const TargetObservation& observation,
                                               const std::optional<CameraModel>& camera) {
  HomographyResiduals h;
  const size_t n = observation.ids.size();
  h.num_points = static_cast<int>(n);
  if (n < 4) {
    h.message = "needs at least 4 points, got " + std::to_string(n);
    return h;
  }
  if (observation.pixels.size() != n) {
    h.message = "observation has " + std::to_string(n) + " ids but " +
                std::to_string(observation.pixels.size()) + " pixels";
    return h;
  }
  const std::vector<Eigen::Vector3d> points = target.Points();
  std::vector<Eigen::Vector2d> pixels = observation.pixels;
  if (camera) {
    const std::vector<Eigen::Vector2d> rays = UndistortPoints(*camera, pixels);
    for (size_t k = 0; k < n; ++k) {
      pixels[k] = Eigen::Vector2d(camera->K(0, 0) * rays[k].x() + camera->K(0, 2),
                                  camera->K(1, 1) * rays[k].y() + camera->K(1, 2));
    }
  }
  std::vector<cv::Point2d> src, dst;
  for (size_t k = 0; k < n; ++k) {
    const int id = observation.ids[k];
    if (id < 0 || id >= static_cast<int>(points.size())) {
      h.message = "id " + std::to_string(id) + " is not a point of the target";
      return h;
    }
    if (!pixels[k].allFinite()) {
      h.message = "point " + std::to_string(id) + " has no undistorted pixel";
      return h;
    }
    src.emplace_back(points[id].x(), points[id].y());
    dst.emplace_back(pixels[k].x(), pixels[k].y());
  }
  const cv::Mat H = cv::findHomography(src, dst, 0);
  if (H.empty() || !cv::checkRange(H)) {
    h.message = "no homography fits the points (collinear?)";
    return h;
  }
  std::vector<cv::Point2d> mapped;
  cv::perspectiveTransform(src, mapped, H);
  double sum = 0.0, sum2 = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double e = cv::norm(mapped[k] - dst[k]);
    sum += e;
    sum2 += e * e;
    if (e > h.max_px || h.worst_id < 0) {
      h.max_px = e;
      h.worst_id = observation.ids[k];
    }
  }
  h.rms_px = std::sqrt(sum2 / n);
  h.mean_px = sum / n;
  h.valid = std::isfinite(h.rms_px);
  if (!h.valid) h.message = "non-finite residuals";
  return h;
}

Detection DetectTarget(const cv::Mat& image, const Target& target,
                       const DetectionOptions& options) {
  std::string error;
  if (!ValidInputs(target, options, &error)) return NotFound(error);
  return DetectValidated(image, target, options);
}

std::vector<Detection> DetectTargets(const std::vector<cv::Mat>& images, const Target& target,
                                     const DetectionOptions& options) {
  std::string error;
  if (!ValidInputs(target, options, &error)) return std::vector<Detection>(images.size(), NotFound(error));
  return internal::DetectTargetsCore(images, target, options);
}

std::vector<Detection> internal::DetectTargetsCore(const std::vector<cv::Mat>& images,
                                                   const Target& target,
                                                   const DetectionOptions& options) {
  const int n = static_cast<int>(images.size());
  std::vector<Detection> out(images.size());
  if (n == 0) return out;
  std::atomic<int> next{0};
  const auto worker = [&] {
    for (int k = next++; k < n; k = next++) out[k] = DetectValidated(images[k], target, options);
  };
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, n);
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return out;
}

}  // namespace axzb
