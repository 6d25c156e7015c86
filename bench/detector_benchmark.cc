// The detectors of detect.h on rendered images (render.h) with a known
// truth. Measures, asserts nothing. Per (detector, condition): N views drawn
// by SampleViews (fixed seeds, the same views for every detector), each
// rendered under the condition; then
//  - found: the fraction of images where the target was found (after the
//    homography check, with the camera given);
//  - wrong: found detections with a point more than 3 px from its truth
//    (a wrong numbering or a gross error), left out of the error columns;
//  - RMS / median / max of the corner error |detected - true| in pixels over
//    every point of the other found detections;
//  - ms per image: DetectTarget alone, one image at a time, OpenCV's own
//    threads limited to one (cv::setNumThreads(1)).
// Two OpenCV peers measured the same way: its ChArUco path without our last
// cornerSubPix, and findChessboardCornersSB without CALIB_CB_ACCURACY (no
// homography check for either).
// Then the time of ComputeCameraRays and RenderTarget (640 x 480, the
// defaults), and of DetectTargets on 88 images of the `realistic` condition
// with 1 and 2 threads, OpenCV's threads limited to one and left at their
// default.
//
//   build/bench/axzb_detector_benchmark [--images N] [--quick]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "axzb/images/detect.h"
#include "axzb/images/render.h"
#include "axzb/numerics/statistics.h"
#include "axzb/model/metrics.h"

namespace {

using axzb::CameraModel;
using axzb::Detection;
using axzb::DetectionOptions;
using axzb::RenderOptions;
using axzb::Target;
using axzb::TargetType;

struct Condition {
  std::string name;
  RenderOptions render;
  bool distorted = false;
  axzb::ViewSamplingOptions views;
};

CameraModel Camera(bool distorted) {
  CameraModel c;
  c.K << 520.0, 0.0, 318.0, 0.0, 518.0, 243.0, 0.0, 0.0, 1.0;
  c.width = 640;
  c.height = 480;
  if (distorted) c.dist = {-0.32, 0.14, 0.0008, -0.0006, -0.03};  // strong barrel
  return c;
}

std::vector<Condition> Conditions() {
  std::vector<Condition> out;
  const auto add = [&](const std::string& name, auto&& edit) {
    Condition c;
    c.name = name;
    edit(c);
    out.push_back(c);
  };
  add("clean", [](Condition&) {});
  add("blur 1.0 px", [](Condition& c) { c.render.blur_sigma_px = 1.0; });
  add("blur 2.0 px", [](Condition& c) { c.render.blur_sigma_px = 2.0; });
  add("noise 3", [](Condition& c) { c.render.noise_sigma = 3.0; });
  add("noise 8", [](Condition& c) { c.render.noise_sigma = 8.0; });
  add("jpeg 70", [](Condition& c) { c.render.jpeg_quality = 70; });
  add("distortion", [](Condition& c) { c.distorted = true; });
  add("oblique 50-65 deg", [](Condition& c) {
    c.views.min_tilt_deg = 50.0;
    c.views.max_tilt_deg = 65.0;
  });
  add("small (fill 0.2-0.35)", [](Condition& c) {
    c.views.min_fill = 0.2;
    c.views.max_fill = 0.35;
  });
  add("realistic", [](Condition& c) {
    c.distorted = true;
    c.render.blur_sigma_px = 0.8;
    c.render.noise_sigma = 2.0;
    c.render.jpeg_quality = 90;
    c.render.illumination_gradient = 0.4;
  });
  return out;
}

struct Row {
  int images = 0, found = 0, wrong = 0;
  std::vector<double> errors;
  double seconds = 0.0;
};

// Errors of a found detection against the truth, by id; false when a point
// is more than 3 px off.
bool Errors(const Detection& d, const axzb::TargetObservation& truth, std::vector<double>* errors) {
  std::vector<double> e;
  for (size_t k = 0; k < d.observation.size(); ++k) {
    const auto it = std::find(truth.ids.begin(), truth.ids.end(), d.observation.ids[k]);
    if (it == truth.ids.end()) return false;
    e.push_back((truth.pixels[it - truth.ids.begin()] - d.observation.pixels[k]).norm());
  }
  if (*std::max_element(e.begin(), e.end()) > 3.0) return false;
  errors->insert(errors->end(), e.begin(), e.end());
  return true;
}

// OpenCV's ChArUco path without our last cornerSubPix (the peer of ours).
Detection OpenCvCharuco(const cv::Mat& grey, const Target& t, const CameraModel& camera) {
  const auto dictionary =
      cv::aruco::getPredefinedDictionary(*axzb::ArucoDictionaryId(t.dictionary));
  const auto board =
      cv::aruco::CharucoBoard::create(t.squares_x, t.squares_y, static_cast<float>(t.square),
                                      static_cast<float>(t.marker), dictionary);
  cv::Mat K;
  cv::eigen2cv(camera.K, K);
  const cv::Mat dist(camera.dist, true);
  const auto params = cv::aruco::DetectorParameters::create();
  std::vector<std::vector<cv::Point2f>> markers, rejected;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(grey, dictionary, markers, marker_ids, params, rejected);
  Detection d;
  if (marker_ids.empty()) return d;
  cv::aruco::refineDetectedMarkers(grey, board, markers, marker_ids, rejected, K, dist, 10.0f, 3.0f,
                                   true, cv::noArray(), params);
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(markers, marker_ids, grey, board, corners, ids, K, dist, 2);
  d.found = ids.size() >= 6;
  for (size_t k = 0; k < ids.size(); ++k) {
    d.observation.ids.push_back(ids[k]);
    d.observation.pixels.emplace_back(corners[k].x, corners[k].y);
  }
  return d;
}

// findChessboardCornersSB without CALIB_CB_ACCURACY (faster, coarser),
// numbered by whichever of its order and the reverse is nearer the truth:
// this peer measures accuracy, not numbering.
Detection OpenCvFastSb(const cv::Mat& grey, const Target& t, const axzb::TargetObservation& truth) {
  std::vector<cv::Point2f> corners;
  Detection d;
  d.found =
      cv::findChessboardCornersSB(grey, cv::Size(t.cols, t.rows), corners, cv::CALIB_CB_EXHAUSTIVE);
  if (!d.found || truth.size() != corners.size()) return d;
  const auto distance = [&](const cv::Point2f& p, size_t k) {
    return (Eigen::Vector2d(p.x, p.y) - truth.pixels[k]).norm();
  };
  if (distance(corners.back(), 0) < distance(corners.front(), 0))
    std::reverse(corners.begin(), corners.end());
  for (size_t k = 0; k < corners.size(); ++k) {
    d.observation.ids.push_back(static_cast<int>(k));
    d.observation.pixels.emplace_back(corners[k].x, corners[k].y);
  }
  return d;
}

enum class Peer { kNone, kOpenCvCharuco, kOpenCvFastSb };

struct Detector {
  std::string name;
  Target target;
  DetectionOptions options;
  Peer peer = Peer::kNone;
  // Views keep every point this far inside the image (circles: whole discs).
  double margin_px = 10.0;
};

void PrintRow(const std::string& detector, const std::string& condition, const Row& r) {
  std::vector<double> e = r.errors;
  double rms = 0.0, max = 0.0;
  for (double v : e) {
    rms += v * v;
    max = std::max(max, v);
  }
  rms = e.empty() ? 0.0 : std::sqrt(rms / e.size());
  const double median = e.empty() ? 0.0 : axzb::Median(e);
  std::printf("| %-26s | %-22s | %5.1f%% | %3d | %6.3f | %6.3f | %6.3f | %7.1f |\n",
              detector.c_str(), condition.c_str(), 100.0 * r.found / std::max(1, r.images), r.wrong,
              rms, median, max, 1e3 * r.seconds / std::max(1, r.images));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int images = 40;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--images") && i + 1 < argc) {
      images = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--quick")) {
      quick = true;
    } else {
      std::fprintf(stderr, "usage: %s [--images N] [--quick]\n", argv[0]);
      return 2;
    }
  }
  if (images < 1) images = 1;

  Target chessboard;
  chessboard.type = TargetType::kChessboard;
  chessboard.cols = 9;
  chessboard.rows = 6;
  chessboard.square = 0.025;
  Target charuco;
  charuco.type = TargetType::kCharuco;
  charuco.squares_x = 8;
  charuco.squares_y = 6;
  charuco.square = 0.03;
  charuco.marker = 0.022;
  charuco.dictionary = "DICT_5X5_100";
  Target circles;
  circles.type = TargetType::kCircleGrid;
  circles.cols = 7;
  circles.rows = 5;
  circles.square = 0.03;
  Target acircles;
  acircles.type = TargetType::kAsymmetricCircleGrid;
  acircles.cols = 4;
  acircles.rows = 11;
  acircles.square = 0.015;

  std::vector<Detector> detectors;
  const auto add = [&](const std::string& name, const Target& t, auto&& edit) {
    Detector d;
    d.name = name;
    d.target = t;
    edit(d);
    detectors.push_back(d);
  };
  add("chessboard classic auto", chessboard, [](Detector&) {});
  add("chessboard classic w=5", chessboard, [](Detector& d) { d.options.subpix_half_window = 5; });
  add("chessboard sb", chessboard,
      [](Detector& d) { d.options.chessboard_detector = axzb::ChessboardDetector::kSectorBased; });
  add("chessboard sb, no ACCURACY", chessboard, [](Detector& d) { d.peer = Peer::kOpenCvFastSb; });
  add("charuco (ours)", charuco, [](Detector&) {});
  add("charuco (OpenCV interp.)", charuco, [](Detector& d) { d.peer = Peer::kOpenCvCharuco; });
  add("circles 7 x 5", circles, [](Detector& d) { d.margin_px = 40.0; });
  add("circles 7 x 5 clustering", circles, [](Detector& d) {
    d.margin_px = 40.0;
    d.options.circles_clustering = true;
  });
  add("acircles 4 x 11", acircles, [](Detector& d) { d.margin_px = 25.0; });

  std::vector<Condition> conditions = Conditions();
  if (quick) conditions = {conditions.front(), conditions.back()};

  cv::setNumThreads(1);
  std::printf("%d images of 640 x 480 per condition\n\n", images);
  std::printf("| %-26s | %-22s | %6s | %3s | %6s | %6s | %6s | %7s |\n", "detector", "condition",
              "found", "bad", "rms px", "med px", "max px", "ms/img");
  std::printf("|%s|%s|%s|%s|%s|%s|%s|%s|\n", std::string(28, '-').c_str(),
              std::string(24, '-').c_str(), std::string(8, '-').c_str(),
              std::string(5, '-').c_str(), std::string(8, '-').c_str(), std::string(8, '-').c_str(),
              std::string(8, '-').c_str(), std::string(9, '-').c_str());
  const axzb::CameraRays plain_rays = axzb::ComputeCameraRays(Camera(false));
  const axzb::CameraRays distorted_rays = axzb::ComputeCameraRays(Camera(true));
  for (const Detector& detector : detectors) {
    for (size_t c = 0; c < conditions.size(); ++c) {
      const Condition& condition = conditions[c];
      const axzb::CameraRays& rays = condition.distorted ? distorted_rays : plain_rays;
      axzb::ViewSamplingOptions sampling = condition.views;
      sampling.margin_px = std::max(sampling.margin_px, detector.margin_px);
      const std::vector<axzb::Rigid3> views =
          axzb::SampleViews(detector.target, rays.camera, images, 1000 + c, sampling);
      DetectionOptions options = detector.options;
      options.camera = rays.camera;
      Row row;
      for (size_t v = 0; v < views.size(); ++v) {
        RenderOptions render = condition.render;
        render.seed = 7000 + v;
        const auto rendered = axzb::RenderTarget(rays, detector.target, views[v], render);
        if (!rendered.ok()) {
          std::fprintf(stderr, "render: %s\n", rendered.check.message.c_str());
          return 1;
        }
        const auto start = std::chrono::steady_clock::now();
        Detection d;
        switch (detector.peer) {
          case Peer::kNone:
            d = axzb::DetectTarget(rendered.value.image, detector.target, options);
            break;
          case Peer::kOpenCvCharuco:
            d = OpenCvCharuco(rendered.value.image, detector.target, rays.camera);
            break;
          case Peer::kOpenCvFastSb:
            d = OpenCvFastSb(rendered.value.image, detector.target, rendered.value.truth);
            break;
        }
        row.seconds +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        ++row.images;
        if (!d.found) continue;
        ++row.found;
        if (!Errors(d, rendered.value.truth, &row.errors)) ++row.wrong;
      }
      PrintRow(detector.name, condition.name, row);
    }
  }

  // Rendering: the rays once per camera, then each image.
  {
    cv::setNumThreads(-1);
    const auto t0 = std::chrono::steady_clock::now();
    const axzb::CameraRays rays = axzb::ComputeCameraRays(Camera(true));
    const double rays_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::vector<axzb::Rigid3> views = axzb::SampleViews(chessboard, rays.camera, 20, 5);
    std::printf("\nComputeCameraRays (640 x 480, 5 coefficients): %.0f ms\n", 1e3 * rays_s);
    for (const int cv_threads : {1, cv::getNumberOfCPUs()}) {
      cv::setNumThreads(cv_threads);
      RenderOptions render = conditions.back().render;
      const auto start = std::chrono::steady_clock::now();
      for (size_t v = 0; v < views.size(); ++v) {
        render.seed = v;
        (void)axzb::RenderTarget(rays, chessboard, views[v], render);
      }
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf(
          "RenderTarget, %zu images 640 x 480, supersampling 4, OpenCV threads %d: %.1f ms per "
          "image\n",
          views.size(), cv_threads, 1e3 * s / views.size());
    }
  }

  // DetectTargets throughput: 88 images of the realistic condition.
  const Condition& realistic = conditions.back();
  const std::vector<axzb::Rigid3> views =
      axzb::SampleViews(chessboard, distorted_rays.camera, 88, 99, realistic.views);
  std::vector<cv::Mat> batch;
  for (size_t v = 0; v < views.size(); ++v) {
    RenderOptions render = realistic.render;
    render.seed = v;
    batch.push_back(axzb::RenderTarget(distorted_rays, chessboard, views[v], render).value.image);
  }
  std::printf("\nDetectTargets, %zu images 640 x 480 (%s), wall seconds:\n", batch.size(),
              realistic.name.c_str());
  std::printf("| detector | threads | OpenCV threads | seconds |\n|---|---|---|---|\n");
  const int opencv_default = cv::getNumberOfCPUs();
  for (const axzb::ChessboardDetector which :
       {axzb::ChessboardDetector::kClassic, axzb::ChessboardDetector::kSectorBased}) {
    for (int threads : {1, 2}) {
      for (int cv_threads : {1, opencv_default}) {
        cv::setNumThreads(cv_threads);
        DetectionOptions options;
        options.chessboard_detector = which;
        options.camera = distorted_rays.camera;
        options.threads = threads;
        const auto start = std::chrono::steady_clock::now();
        const std::vector<Detection> found = axzb::DetectTargets(batch, chessboard, options);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const int n = static_cast<int>(
            std::count_if(found.begin(), found.end(), [](const Detection& d) { return d.found; }));
        std::printf("| %s | %d | %d | %.2f (%d found) |\n", axzb::ChessboardDetectorToString(which),
                    threads, cv_threads, s, n);
      }
    }
  }
  return 0;
}
