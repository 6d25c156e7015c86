// The camera's intrinsics from views of a planar target, by OpenCV's
// cv::calibrateCamera (Zhang, "A Flexible New Technique for Camera
// Calibration", IEEE TPAMI 22(11), 2000: a closed-form start from the
// views' homographies, then Levenberg-Marquardt on the reprojection error
// over the intrinsics and every view's pose), in its extended overload that
// also returns standard deviations and per-view errors. The camera model is
// OpenCV's (camera.h), not re-derived.
//
// Input: the target (target.h), one observation per view (observation.h:
// ids into Target::Points(), z = 0, in the target's length unit), the image
// size in pixels. Every view needs at least kIntrinsicsMinPointsPerView
// points, and there must be at least kIntrinsicsMinViews views; a view with
// too few points is an error naming it (the caller leaves such views out).
//
// Output: the camera (K, `num_distortion` coefficients in OpenCV's order,
// the image size), calibrateCamera's RMS reprojection error
// (sqrt(sum |u - u_hat|^2 / number of points), pixels) and per-view RMS,
// each view's camera_from_target (target frame into camera frame,
// translation in the target's unit) and the standard deviations of the
// intrinsics: sqrt(diag((J^T J)^-1) s^2), J the Jacobian of all residuals
// (both coordinates of every point) in all free parameters (intrinsics and
// every view's pose) at the solution, s^2 the residual sum of squares over
// (2 points - free parameters): the first-order deviations under
// independent pixel noise of equal variance and a correct model; 0 for a
// parameter held fixed. They are calibrateCamera's stdDeviationsIntrinsics
// times std_scale_from_opencv: OpenCV (calibration.cpp, 4.x) divides the
// residual sum of squares by (points - free parameters), though each point
// has two residuals, which makes its deviations about sqrt(2) too large.
#ifndef AXZB_IMAGES_INTRINSICS_H_
#define AXZB_IMAGES_INTRINSICS_H_

#include <string>
#include <vector>

#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/images/camera.h"
#include "axzb/images/observation.h"
#include "axzb/images/target.h"

namespace axzb {

constexpr int kIntrinsicsMinViews = 3;
constexpr int kIntrinsicsMinPointsPerView = 6;

struct IntrinsicsOptions {
  // The distortion model, as a number of coefficients in OpenCV's order
  // (camera.h): 0 (none: every coefficient held at 0), 4 (k1 k2 p1 p2),
  // 5 (+ k3), 8 (+ k4 k5 k6: CALIB_RATIONAL_MODEL), 12 (+ s1..s4:
  // CALIB_THIN_PRISM_MODEL), 14 (+ tau_x tau_y: CALIB_TILTED_MODEL).
  int num_distortion = 5;
  // CALIB_FIX_K3: k3 held at 0 (with 5 or more coefficients).
  bool fix_k3 = false;
  // CALIB_ZERO_TANGENT_DIST: p1 = p2 = 0.
  bool zero_tangent = false;
  // CALIB_FIX_ASPECT_RATIO: fx = fy (fy is estimated, the ratio is 1).
  bool fix_aspect_ratio = false;
  // CALIB_FIX_PRINCIPAL_POINT: (cx, cy) held at OpenCV's start, the image
  // centre.
  bool fix_principal_point = false;
  // The rule for few views: with fewer views than this, every coefficient
  // past k1 k2 p1 p2 (k3, and k4.. tau_y for the larger models) is held at
  // 0, as if fix_k3 were set. A handful of views of a plane rarely
  // constrains the sixth-order radial term, which then absorbs noise and
  // bends the model near the image corners that no view covered. 0 turns
  // the rule off. The result says whether it applied.
  int min_views_for_higher_order = 10;
  // Termination of OpenCV's Levenberg-Marquardt (TermCriteria COUNT + EPS);
  // OpenCV's defaults.
  int max_iterations = 30;
  double epsilon = 2.220446049250313e-16;

  // num_distortion one of the values above, max_iterations > 0, epsilon
  // finite and >= 0, min_views_for_higher_order >= 0.
  bool IsValid(std::string* error) const;
};

struct IntrinsicsResult : Outcome {
  using Outcome::Outcome;

  CameraModel camera;
  double rms_px = 0.0;
  std::vector<double> view_rms_px;         // one per view
  std::vector<Rigid3> camera_from_target;  // one per view
  // Standard deviations (see above), pixels; std_dist has one entry per
  // coefficient of camera.dist.
  double std_fx_px = 0.0;
  double std_fy_px = 0.0;
  double std_cx_px = 0.0;
  double std_cy_px = 0.0;
  std::vector<double> std_dist;
  // sqrt((points - free) / (2 points - free)): the factor applied to
  // OpenCV's deviations (divide by it to get OpenCV's numbers back).
  double std_scale_from_opencv = 1.0;
  int num_free_parameters = 0;  // intrinsics and poses OpenCV estimated
  // The few-views rule held k3 (and above) at 0.
  bool higher_order_fixed = false;
  int num_points = 0;  // over all views
};

// Calibrates from `views` of `target` in images of width x height pixels.
// Errors: invalid options (kInvalidOptions), an invalid target or image
// size, a view that does not fit the target (kInvalidInput, naming
// "views[i]"), too few views or points (kTooFewPairs), an OpenCV failure or
// a non-finite result (kNoConvergence). Messages are one line.
IntrinsicsResult CalibrateIntrinsics(const Target& target,
                                     const std::vector<TargetObservation>& views, int width,
                                     int height, const IntrinsicsOptions& options = {});

}  // namespace axzb

#endif  // AXZB_IMAGES_INTRINSICS_H_
