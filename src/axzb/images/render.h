// Synthetic images of calibration targets with a known truth, for tests,
// benchmarks and examples: the image of `target` seen by `camera` from
// `camera_from_target`, drawn so that the true pixel of target point k is
// exactly ProjectPoints(camera, camera_from_target, target.Points())[k]
// (camera.h; OpenCV's model with any of its distortion coefficient counts).
//
// Method (inverse mapping): every output pixel is the mean of s x s samples
// inside it (a box filter; pixel (u, v) covers [u - 0.5, u + 0.5] x
// [v - 0.5, v + 0.5], OpenCV's convention), sample (i, j) at column i s + j
// and row j s + i of an s^2 x s^2 grid over the pixel ("n-rooks": no two
// samples share a column or a row, so an edge near an image axis moves the
// pixel's value in s^2 steps, not s). Each sample
// is undistorted to its camera-frame ray (CameraRays), the ray meets the
// target plane z = 0 of the target frame, and the target's pattern is read
// there analytically. Then, in this order: illumination gradient, Gaussian
// blur, additive Gaussian noise, rounding to 8 bits, JPEG round trip.
//
// What is drawn (the target frame as in target.h; x along a row of points,
// y along a column, z = x cross y pointing away from a camera that sees the
// printed face):
//  - chessboard: (cols + 1) x (rows + 1) squares of side `square`; square
//    (i, j), i = 0..cols along x, j = 0..rows along y, covers
//    [(i - 1) square, i square] x [(j - 1) square, j square] and is black
//    when i + j is even. The square diagonally outside corner 0 is black,
//    the convention of detect.h.
//  - ChArUco: OpenCV contrib's CharucoBoard (4.6 layout): squares_x x
//    squares_y squares over [0, squares_x square] x [0, squares_y square];
//    each marker where CharucoBoard::objPoints puts it, its cells as
//    cv::aruco::drawMarker draws them (one border bit); squares without a
//    marker black.
//  - circle grids: black discs centred on Target::Points(), of diameter
//    `circle_diameter` times the nearest-centre distance (square for the
//    symmetric grid, sqrt(2) square for the asymmetric one).
//  - around the board (the squares, or the bounding box of the circle
//    centres) a white quiet zone of `quiet_zone` squares (circle grids:
//    nearest-centre distances); beyond it, and everywhere a ray misses the
//    target plane or meets it behind the camera, the background level. A
//    target seen from behind (the camera on the +z side of the target frame)
//    shows a blank white board.
//
// Deterministic: the same inputs and seed give the same image, bit for bit,
// whatever the number of threads (cv::parallel_for_ over rows; the noise is
// drawn in row-major order from axzb::Rng(seed), random.h).
#ifndef AXZB_IMAGES_RENDER_H_
#define AXZB_IMAGES_RENDER_H_

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/images/camera.h"
#include "axzb/images/observation.h"
#include "axzb/images/target.h"

namespace axzb {

struct RenderOptions {
  // s x s samples per pixel (anti-aliasing by a box filter), 1..16.
  int supersampling = 4;
  // Grey levels (0..255) of the pattern's black and white and of the
  // background around the target.
  double black = 30.0;
  double white = 220.0;
  double background = 128.0;
  // Illumination: every level is multiplied by 1 + g (u / (width - 1) - 0.5),
  // dark on the left for g > 0; |g| < 2.
  double illumination_gradient = 0.0;
  // Gaussian blur (the optics) after sampling, standard deviation in pixels
  // (cv::GaussianBlur, reflected border); 0: none.
  double blur_sigma_px = 0.0;
  // Additive Gaussian noise, standard deviation in grey levels; 0: none.
  double noise_sigma = 0.0;
  // JPEG quality 1..100 of an in-memory round trip (cv::imencode /
  // cv::imdecode); 0: none.
  int jpeg_quality = 0;
  // Seed of the noise.
  uint64_t seed = 0;
  // Width of the white margin around the board: squares (chessboard,
  // ChArUco) or nearest-centre distances (circle grids); >= 0.
  double quiet_zone = 1.0;
  // Circle grids: disc diameter over the nearest-centre distance, in (0, 1).
  double circle_diameter = 0.5;

  bool IsValid(std::string* error) const;
};

// The camera-frame ray of every point of a camera's image, computed once per
// camera and shared by every render with it: UndistortPoints (camera.h) on
// the lattice of pixel centres, one pixel beyond each border. Within a pixel
// a sample's ray is the first-order expansion of the lattice about the
// pixel's centre (central differences): an error second order in the
// sample's offset (render_test checks the corners of rendered boards
// against ProjectPoints).
struct CameraRays {
  CameraModel camera;
  // (height + 2) x (width + 2), CV_64FC2: the normalized coordinates
  // (x / z, y / z) of the ray through pixel centre (u, v) at row v + 1,
  // column u + 1; NaN where UndistortPoints has no ray. Empty when `camera`
  // is not valid.
  cv::Mat normalized;
};

CameraRays ComputeCameraRays(const CameraModel& camera);

struct RenderedTarget {
  // camera.height x camera.width, CV_8UC1.
  cv::Mat image;
  // The truth: every target point in front of the camera (z > 0) whose true
  // pixel (ProjectPoints) lies in [0, width - 1] x [0, height - 1], ids
  // ascending.
  TargetObservation truth;
};

// The image of `target` seen from `camera_from_target`. Fails (kInvalidInput
// or kInvalidOptions, with a message) on a target, camera or options that are
// not valid, and on rays computed for no valid camera.
StatusOr<RenderedTarget> RenderTarget(const CameraRays& rays, const Target& target,
                                      const Rigid3& camera_from_target,
                                      const RenderOptions& options = {});
// The same, computing the camera's rays for this one image.
StatusOr<RenderedTarget> RenderTarget(const CameraModel& camera, const Target& target,
                                      const Rigid3& camera_from_target,
                                      const RenderOptions& options = {});

// Views of a target, shared by tests, benchmarks and examples.
//
// The camera `distance` (target units) from the centre of the target's points,
// looking at it; its optical axis at `tilt` (rad) from the target's normal,
// the camera displaced from the normal towards the direction `azimuth` (rad,
// from the target's x axis in its plane); rolled by `roll` (rad) about its
// optical axis. With tilt = roll = 0 the target is seen face on, its x axis
// along the image's u, its y axis along v; roll = pi turns it upside down in
// the image.
Rigid3 ViewOfTarget(const Target& target, double distance, double tilt, double azimuth,
                    double roll);

struct ViewSamplingOptions {
  // Tilt uniform in [min_tilt_deg, max_tilt_deg], azimuth uniform in
  // [0, 360), roll uniform in [-max_roll_deg, max_roll_deg] (degrees).
  double min_tilt_deg = 0.0;
  double max_tilt_deg = 40.0;
  double max_roll_deg = 20.0;
  // Distance such that, face on, the points' bounding box spans a fraction
  // uniform in [min_fill, max_fill] of the image (in its limiting
  // direction); then the target is shifted at random within the image.
  double min_fill = 0.4;
  double max_fill = 0.8;
  // Every target point at least this far inside the image, pixels.
  double margin_px = 10.0;
  // Random draws tried per view before giving up on it.
  int max_attempts = 200;

  bool IsValid(std::string* error) const;
};

// Up to `count` views drawn from axzb::Rng(seed) (deterministic) from which
// every point of the target is in front of the camera and inside the image
// with the margin; fewer when the attempts run out (a target that does not
// fit), none for an invalid target, camera or options.
std::vector<Rigid3> SampleViews(const Target& target, const CameraModel& camera, int count,
                                uint64_t seed, const ViewSamplingOptions& options = {});

}  // namespace axzb

#endif  // AXZB_IMAGES_RENDER_H_
