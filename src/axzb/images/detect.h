// Target detection: which of a target's points (target.h) one image shows and
// where, to sub-pixel accuracy, with OpenCV's detectors (never re-derived):
//  - chessboard: cv::findChessboardCorners (adaptive threshold, normalized
//    image) refined by cv::cornerSubPix (to 1e-4 px steps), or
//    cv::findChessboardCornersSB (its own sub-pixel fit;
//    CALIB_CB_EXHAUSTIVE | CALIB_CB_ACCURACY); chessboard_detector chooses.
//    The whole board must be seen.
//  - ChArUco: cv::aruco::detectMarkers, cv::aruco::refineDetectedMarkers with
//    the board (recovers markers the first pass missed), then
//    cv::aruco::interpolateCornersCharuco (local homographies of the markers,
//    or the board's approximate pose when a camera is given), then
//    cv::cornerSubPix again to 1e-4 px steps, its half window the distance to
//    the nearest marker corner over sqrt(2) (in [1, 10] px), so the window
//    stays in the marker-free square around the corner (where that square
//    spans only a few pixels, in oblique or distant views, so does the
//    window, and the corner is less accurate). The returned corners follow
//    OpenCV's pixel convention below, whatever interpolateCornersCharuco's
//    own refinement returns (docs/images.md). Partial views: any subset of
//    the corners, by id.
//  - circle grids: cv::findCirclesGrid (CALIB_CB_SYMMETRIC_GRID or
//    CALIB_CB_ASYMMETRIC_GRID) with cv::SimpleBlobDetector's defaults but the
//    blob area, from 9 px to the image area over the number of circles. A
//    centre is the centroid of a dark blob: the centre of the imaged ellipse,
//    not the image of the circle's centre, which differ under perspective
//    and distortion by an amount that grows with the circle's size and the
//    obliqueness of the view (Heikkila, PAMI 2000). cornerSubPix does not
//    apply. The whole grid must be seen.
//
// Ordering (the convention of target.h, made to hold in every view; for
// hand-eye calibration a view whose points are numbered in the other
// direction is a wrong pose, not noise):
//  - The numbering is right-handed in the image: the target frame's z axis
//    (x cross y) points away from the camera, as when the printed face is
//    seen; a detector's mirrored numbering is mirrored back.
//  - Chessboard with cols + rows odd (e.g. 9 x 6): corner 0 is the corner
//    whose diagonally outside square (the one spanning [-square, 0] x
//    [-square, 0] in the target frame) is black, as findChessboardCorners
//    numbers such boards. Decided from the image: the mean grey level of the
//    inner squares that this numbering says are white must exceed that of
//    the ones it says are black, else the numbering is turned by 180
//    degrees (findChessboardCornersSB numbers them the other way round).
//  - Targets whose layout is symmetric under a rotation in its plane cannot
//    be told apart from the rotated target by any image: a chessboard with
//    cols + rows even (its colours turn into themselves under 180 degrees),
//    a symmetric circle grid (also under 90 degrees when cols == rows), an
//    asymmetric circle grid with an even number of rows. For them, of the
//    numberings the symmetry allows, the one whose point 0 has the smallest
//    u + v (nearest the image's top-left) is returned, and
//    Detection::orientation_ambiguous is set. That is consistent across
//    views only while, in the image, the direction from point 0 to the last
//    point stays within 90 degrees of the down-right diagonal (1, 1) (for a
//    square symmetric grid: while the board turns by less than 45 degrees
//    from upright); beyond that the numbering flips and the pose is wrong.
//    Prefer a target without the symmetry (a chessboard with cols + rows
//    odd, ChArUco, an asymmetric grid with odd rows).
//  - ChArUco: the ids are the board's own (no ambiguity), ascending.
//  - An asymmetric circle grid with an even number of rows can be numbered
//    by findCirclesGrid in a way that matches no view of the layout; the
//    homography check below rejects it.
//
// The homography check (ROS-Industrial industrial_calibration's): a planar
// target's points and their pixels are related by a homography once the
// pixels are undistorted (with the camera when one is given: UndistortPoints
// of camera.h then K, i.e. pixels of the undistorted image). A detection
// whose largest residual to the least-squares homography exceeds
// homography_threshold_px is rejected. The largest residual, not the RMS:
// one misplaced point among N moves the RMS by only about 1 / sqrt(N) of
// its error. (industrial_calibration thresholds the mean error at held-out
// points of a homography fitted to a random subset; its numbers are not
// ours.) Without the camera the lens distortion adds to the residuals:
// give the camera, or raise the threshold for a strongly distorting lens.
//
// Pixels are OpenCV's (the centre of the top-left pixel is (0, 0)).
// Bad input (an empty image, a type other than 8-bit with 1, 3 or 4
// channels, an invalid target or options, an image whose size is not the
// camera's) gives a Detection that is not found, with the reason; colour
// images (BGR, BGRA) are converted to grey.
#ifndef AXZB_IMAGES_DETECT_H_
#define AXZB_IMAGES_DETECT_H_

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "axzb/images/camera.h"
#include "axzb/images/observation.h"
#include "axzb/images/target.h"

namespace axzb {

enum class ChessboardDetector {
  kClassic,      // findChessboardCorners + cornerSubPix
  kSectorBased,  // findChessboardCornersSB
};

// "classic", "sb".
const char* ChessboardDetectorToString(ChessboardDetector detector);
std::optional<ChessboardDetector> StringToChessboardDetector(const std::string& name);

// Which residual of the homography check is held against its threshold:
// the largest (one bad point among N moves the RMS by only ~1/sqrt(N) of its
// error), or the mean (industrial_calibration's homography_threshold).
enum class HomographyStatistic { kMax, kMean };

struct DetectionOptions {
  // The chessboard detector; the classic one by default (why, with the
  // measurements: docs/images.md). The sector-based one finds more boards
  // in oblique and noisy views.
  ChessboardDetector chessboard_detector = ChessboardDetector::kClassic;
  // Classic chessboard: cornerSubPix's half window w, pixels (the window is
  // 2 w + 1 wide). 0: per corner, 0.4 times the smallest L-infinity distance
  // (the larger of |du|, |dv|) to its eight neighbours in the grid, in
  // [2, 10]: the window holds only the four squares around the corner, in
  // foreshortened views too.
  int subpix_half_window = 0;
  // ChArUco: fewest corners for a detection (>= 4, the homography's minimum).
  int charuco_min_corners = 6;
  // Circle grids: also pass CALIB_CB_CLUSTERING to findCirclesGrid (more
  // tolerant of perspective and of clutter, slower).
  bool circles_clustering = false;
  // Reject a detection whose largest homography residual exceeds this,
  // pixels; 0 disables the check. The default leaves room for a mild lens
  // distortion the camera model does not describe and still catches a point
  // misplaced by more than a few pixels, or a wrong numbering.
  double homography_threshold_px = 3.0;
  HomographyStatistic homography_statistic = HomographyStatistic::kMax;
  // The camera, if known: undistorts the pixels of the homography check and
  // gives ChArUco's interpolation the board's approximate pose. Its image
  // size must be the images'.
  std::optional<CameraModel> camera;
  // DetectTargets: worker threads; 0: std::thread::hardware_concurrency().
  int threads = 0;

  bool IsValid(std::string* error) const;
};

// The residuals of the homography from the target plane (the (x, y) of the
// observed points, Target::Points()) to their pixels, undistorted first when
// a camera is given. cv::findHomography, least squares (method 0) with its
// Levenberg-Marquardt refinement of the reprojection error.
struct HomographyResiduals {
  bool valid = false;   // computed: >= 4 points, a finite homography
  std::string message;  // why not valid
  int num_points = 0;   // with exactly 4 the fit is exact: the check cannot fail
  double rms_px = 0.0;
  double mean_px = 0.0;
  double max_px = 0.0;
  int worst_id = -1;  // the id of the point with the largest residual
};

HomographyResiduals ComputeHomographyResiduals(
    const Target& target, const TargetObservation& observation,
    const std::optional<CameraModel>& camera = std::nullopt);

struct Detection {
  bool found = false;
  // One line when not found: "chessboard 9 x 6 not found", "only 3 ChArUco
  // corners (need 6)", "homography check: ...".
  std::string reason;
  // The points found: ids ascending into Target::Points(), sub-pixel pixels.
  // Also filled when the homography check rejected them (for reports).
  TargetObservation observation;
  // The numbering could not be decided from the image (see above).
  bool orientation_ambiguous = false;
  // The homography check of `observation` (valid when it had >= 4 points).
  HomographyResiduals homography;
};

// The target in one image (8-bit grey or colour).
Detection DetectTarget(const cv::Mat& image, const Target& target,
                       const DetectionOptions& options = {});

// DetectTarget on every image, on options.threads threads; result i is image
// i's, the same whatever the number of threads. OpenCV's own parallel loops
// inside the detectors keep running on its thread pool (cv::setNumThreads is
// left as the caller set it).
std::vector<Detection> DetectTargets(const std::vector<cv::Mat>& images, const Target& target,
                                     const DetectionOptions& options = {});

}  // namespace axzb

#endif  // AXZB_IMAGES_DETECT_H_
