// Refinement of X and Z (and optionally the camera's intrinsics) on the
// images themselves: bundle adjustment of the reprojection error with the
// camera pose of every image predicted from the robot, never free.
//
// Model (setup.h): at station i the camera sees the target at
//     camera_from_target_i = X inv(B_i) inv(Z)   (eye-in-hand)
//                          = Z B_i inv(X)         (eye-to-hand),
// B_i = base_from_flange the robot pose, taken as exact. A detected target
// point p_k (target.h) appears at the pixel
//     u^_ik = pi(camera_from_target_i p_k; K, dist),
// pi OpenCV's camera model (cv::projectPoints, camera.h), and is observed at
// u_ik = u^_ik + n_ik with n_ik independent, zero-mean Gaussian, sigma px per
// axis. The estimate minimizes
//     sum_ik rho(|u^_ik - u_ik|^2)                                     (R)
// over X, Z on SE(3) (and the intrinsics that are free), rho a robust loss
// (Huber by default, below); without the loss it is the maximum-likelihood
// estimate under that model (Zhang 2000 for the camera model's part; the
// hand-eye part as in Tabb and Ahmad Yousef 2017, "Solving the robot-world
// hand-eye(s) calibration problem with iterative methods", who minimize the
// reprojection error over X and Z directly).
//
// Solver: Ceres Levenberg-Marquardt, one residual block per detected point
// (2 residuals, px, each under the loss), X and Z parameter blocks on SE(3)
// in the right-perturbation convention of docs/formats.md (internal/
// refine_problem.h), intrinsics (fx, fy, cx, cy) and distortion blocks free
// or held (options), exact analytic Jacobians from cv::projectPoints' own
// derivatives chained with d p_c / d(w_X, v_X, w_Z, v_Z) (the derivation:
// internal/reprojection.h). Every image's points are projected in one
// projectPoints call per evaluation.
//
// Loss scale: the pixel noise is estimated robustly as
//     sigma^ = max(min_pixel_sigma, 1.4826 median_k |r_k| sqrt(2m / (2m - p)))
// over the 2m residual coordinates r_k of the used stations (the median
// absolute deviation about zero, corrected for the p fitted parameters),
// first at the start (X0, Z0), then at each round's estimate; the Huber
// threshold on a point's error |u^ - u| is loss_scale_sigmas sigma^ (3.03 =
// sqrt of the chi-square(2) 0.99 quantile: 1 % of inlier points are
// down-weighted). A start far from the solution inflates sigma^ and so makes
// the first round nearly least squares; the next rounds use the estimate's.
//
// Outlier stations: after a round, a station with m_i points whose
// reprojection RMS e_i = sqrt(sum_k |u^_ik - u_ik|^2 / m_i) exceeds
//     max(outlier_median_factor * median_j e_j,
//         sigma^ sqrt(chi2_{2 m_i}(1 - outlier_probability) / m_i))
// (median over the used stations; chi-square quantile by Wilson-Hilferty),
// or that the estimate puts (partly) behind the camera, is left out of the
// next round with a reason; every station is judged again after every
// round, so a station left out under an early estimate (or by the start:
// one the start puts behind the camera cannot enter the first round) comes
// back when the estimate explains it. At most max_rounds rounds (nothing
// changes after the last). The first term tolerates model errors that raise
// every image's error alike (robot inaccuracy), the second the spread of an
// image of few points. Stations are never left out so that fewer than
// max(3, half of those with points) remain, nor so that the rest would not
// determine X and Z when all of them do (MotionReason of their flange
// rotations, model/observability.h): then all are kept, with a warning.
//
// Convergence: a round has converged when Ceres reports convergence
// (relative cost change below 1e-10 or step below 1e-10 relative, with
// Jacobi scaling of the parameters) within max_iterations; a round that has
// not is an error (kNoConvergence), never a result.
//
// Observability: the information matrix F = J^T J / sigma^2 (J below) of
// (w_X, v_X, w_Z, v_Z, free intrinsics) says which directions the used
// stations determine (AssessObservability, model/observability.h: singular,
// or a marginal standard deviation beyond `observability` relative to the
// scene's size, CharacteristicLength of the pairs (A_i, B_i) predicted by
// the estimate). An undetermined direction of X or Z makes the result an
// error (kDegenerate) whose message names it in the shared wording, with the
// reason read from the stations' flange rotations ("the translation of X
// along the optical axis is not determined (...): the stations have only 2
// distinct flange orientations ...").
//
// Uncertainty: with J the Jacobian of the residuals of the used points at
// the estimate with respect to the tangent parameters (w_X, v_X, w_Z, v_Z,
// free intrinsics), every point weighted 1 (the loss is ignored; it touches
// ~1 % of the inliers), and
//     sigma^2 = sum r^2 / (2m - p)      (pixel_sigma),
// C = sigma^2 (J^T J)^-1. The X, Z block of C (the marginal covariance of X
// and Z with the intrinsics estimated too) is `uncertainty`, ordered
// (w_X, v_X, w_Z, v_Z), rotations in radians, as `ml`'s (docs/formats.md).
// When only free intrinsics are undetermined (J^T J singular outside X and
// Z), the X, Z block is the inverse of the Schur complement with the
// pseudo-inverse of the intrinsics' block, and the camera has no
// covariance (a warning says so).
//
// A held camera that cv::calibrateCamera estimated from the same images
// (camera_from_these_images) is not exact: its error moves the estimate.
// With theta the free parameters, h the held camera parameters that
// calibrateCamera estimated (those RefineOptions frees with both camera
// flags set), k all of those, A = J_theta^T J_theta, H_th = J_theta^T J_h,
// per image the projection P_i = I - J_p (J_p^T J_p)^-1 J_p^T off its own
// camera pose (J_p: d r / d camera_from_target, 6 columns, which
// calibrateCamera fits per view), B = sum_i J_k^T P_i J_k (calibrateCamera's
// information of k, its per-view poses eliminated), M = sum_i J_theta^T P_i
// J_k, and E_h the rows of h in k, to first order
//     delta theta = -A^-1 (J_theta^T n + H_th delta h),
//     delta h = E_h B^-1 sum_i J_k^T P_i n_i,
// so that
//     C = sigma^2 A^-1 [A + H_th E_h B^-1 E_h^T H_th^T
//                       + M B^-1 E_h^T H_th^T + H_th E_h B^-1 M^T] A^-1.
// (X and Z move every view's camera pose rigidly, so P_i J_xz = 0: the
// pose rows of M vanish, and with the whole camera held C adds only the
// propagated term.) The observability test then reads the information
// C^-1. First order, calibrateCamera taken to use the same stations and
// the same pixel sigma.
// First order; the robot poses are taken as exact, so with robot errors the
// covariance is too small (cross-validation, below, measures what it misses).
//
// Units: pixels, and the target's length unit (the robot's) for
// translations. Needs 3 stations with points or more in front of the
// camera at the start.
#ifndef AXZB_IMAGES_REFINE_H_
#define AXZB_IMAGES_REFINE_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/images/camera.h"
#include "axzb/images/observation.h"
#include "axzb/images/setup.h"
#include "axzb/images/target.h"
#include "axzb/model/observability.h"
#include "axzb/model/uncertainty.h"

namespace axzb {

// One station: the robot's pose and what was detected (no ids: not
// detected).
struct StationObservation {
  Rigid3 base_from_flange;
  TargetObservation observation;
};

enum class RefineLoss { kNone, kHuber };
const char* RefineLossToString(RefineLoss loss);  // "none", "huber"
std::optional<RefineLoss> StringToRefineLoss(const std::string& name);

struct RefineOptions {
  // Intrinsics: fx, fy, cx, cy free (else the camera's are held), with
  // optionally fy / fx and/or (cx, cy) held (OpenCV's CALIB_FIX_ASPECT_RATIO,
  // CALIB_FIX_PRINCIPAL_POINT).
  bool refine_intrinsics = false;
  bool fix_aspect_ratio = false;
  bool fix_principal_point = false;
  // Distortion: the camera's coefficients free, except those held: p1, p2
  // (at their given values, not zeroed as by CALIB_ZERO_TANGENT_DIST), k3,
  // and every coefficient after the first five (k4..k6, s1..s4, tau). A
  // camera without coefficients starts from five zeros (k1 k2 p1 p2 k3).
  bool refine_distortion = false;
  bool fix_tangential = false;
  bool fix_k3 = false;
  bool fix_higher_order = true;

  // The loss of (R) and its threshold in units of the estimated pixel sigma.
  RefineLoss loss = RefineLoss::kHuber;
  double loss_scale_sigmas = 3.03;
  // Floor of the estimated pixel sigma (px): keeps the loss scale and the
  // chi-square threshold meaningful on exact (synthetic) data.
  double min_pixel_sigma = 0.01;

  // Outlier stations (see above).
  bool reject_outlier_stations = true;
  double outlier_median_factor = 3.0;
  double outlier_probability = 1e-3;
  // Solve-and-reject rounds, at least 1.
  int max_rounds = 3;
  // Levenberg-Marquardt iterations per round; a round that needs more has
  // not converged (an error).
  int max_iterations = 500;

  bool compute_uncertainty = true;
  // The camera's intrinsics and distortion were estimated by
  // cv::calibrateCamera from these stations' detections (intrinsics.h):
  // the error of those the refinement holds is propagated into the
  // uncertainty (header). False: a held camera is taken as exact.
  bool camera_from_these_images = false;
  // An undetermined direction of X or Z is an error (header).
  bool check_observability = true;
  ObservabilityLimits observability;
  // What counts as distinct orientations and as enough rotation, for the
  // outlier rule's guard and for the reason in the message.
  MotionOptions motion;

  bool IsValid(std::string* error) const;
};

struct StationRefinement {
  bool used = false;     // entered the final estimate
  std::string reason;    // why not, in words; empty when used
  int num_points = 0;    // detected points
  // Reprojection RMS sqrt(sum |u^ - u|^2 / m) under the final estimate, px
  // (OpenCV's calibrateCamera convention: Gaussian noise of sigma per axis
  // gives sqrt(2) sigma); also for unused stations with points; NaN without
  // points or with a point behind the camera.
  double rms_px = 0.0;
};

struct RefineResult : Outcome {
  using Outcome::Outcome;

  Rigid3 X, Z;
  CameraModel camera;   // refined, or as given
  std::vector<StationRefinement> stations;  // one per input station
  int used_stations = 0;
  int used_points = 0;
  double rms_px = 0.0;              // over the used points
  double pixel_sigma = 0.0;         // sqrt(sum r^2 / (2m - p)), per axis, px
  double robust_pixel_sigma = 0.0;  // sigma^ of the loss scale, at the estimate
  double loss_scale_px = 0.0;       // the final Huber threshold (0 without a loss)
  int iterations = 0;               // Ceres iterations, all rounds
  int rounds = 0;
  bool converged = false;           // every round converged
  double seconds = 0.0;             // wall time of the call
  // What the used stations determine (header); scene_length is the length
  // the translation limits are relative to.
  Observability observability;
  double scene_length = 0.0;
  // Covariance of (w_X, v_X, w_Z, v_Z); absent when not asked for or the
  // data do not determine X and Z (then a warning says so).
  std::optional<Uncertainty> uncertainty;
  // When intrinsics or distortion were free: the covariance of (fx, fy, cx,
  // cy, dist...) (4 + dist.size() square, zero rows and columns for what was
  // held; the aspect-held case has the rank-1 (fx, fy) block it implies).
  Eigen::MatrixXd camera_covariance;
  std::vector<std::string> warnings;

};

// Refines X0, Z0 (e.g. from a pose-level solve) and, per options, the
// camera on the stations' detections. Stations without points are reported
// unused ("not detected"). Bad input or options: a failed status with a
// one-line message naming the station ("stations[4]: ..."). A refinement
// that did not converge (kNoConvergence) or whose stations do not determine
// X and Z (kDegenerate) is not ok either; its fields are filled for a
// report, but it is not a calibration.
RefineResult RefineOnImages(CameraSetup setup, const Target& target, const CameraModel& camera,
                            const std::vector<StationObservation>& stations, const Rigid3& X0,
                            const Rigid3& Z0, const RefineOptions& options = {});

// Where the target's points `ids` appear in the image of a station with
// robot pose `base_from_flange`, under (X, Z, camera): for validation on
// held-out stations. Fails on ids outside the target or an invalid camera.
StatusOr<std::vector<Eigen::Vector2d>> PredictPixels(CameraSetup setup, const Target& target,
                                                     const CameraModel& camera, const Rigid3& X,
                                                     const Rigid3& Z,
                                                     const Rigid3& base_from_flange,
                                                     const std::vector<int>& ids);

// Cross-validation of a whole calibration procedure on held-out stations.
//
// The stations with points are shuffled (seeded, deterministic: the same
// seed and stations give the same folds everywhere) and dealt into `folds`
// folds. For each fold, `fit` is called with the indices (into `stations`,
// ascending) of the other stations with points and returns X, Z and the
// camera (or a failure); the held-out stations' points are then predicted
// from their robot poses alone (PredictPixels) and compared with the
// detections. Noise only, the held-out RMS is sqrt(2) sigma inflated by the
// estimation error (a few % with many stations); robot errors and wrong
// models show up as a larger ratio to the fitted RMS.
struct FittedCalibration {
  Rigid3 X, Z;
  CameraModel camera;
};
using FitFunction = std::function<StatusOr<FittedCalibration>(const std::vector<int>& training)>;

struct CrossValidationOptions {
  int folds = 5;       // >= 2, at most the number of stations with points
  uint64_t seed = 1;
  bool IsValid(std::string* error) const;
};

struct CrossValidationFold {
  std::vector<int> held_out;  // station indices, ascending
  bool ok = false;            // the fit succeeded
  std::string message;        // the fit's failure
  int num_points = 0;
  double rms_px = 0.0;        // over the fold's held-out points; NaN if the fit failed
};

// A failed fold is named in the message; the others are still reported.
struct CrossValidationResult : Outcome {
  using Outcome::Outcome;
  double rms_px = 0.0;  // over every held-out point of the folds that fit
  int num_points = 0;
  std::vector<CrossValidationFold> folds;
  // Per input station: its held-out RMS; NaN without points or when its
  // fold's fit failed.
  std::vector<double> station_rms_px;
};

CrossValidationResult CrossValidate(CameraSetup setup, const Target& target,
                                    const std::vector<StationObservation>& stations,
                                    const FitFunction& fit,
                                    const CrossValidationOptions& options = {});

}  // namespace axzb

#endif  // AXZB_IMAGES_REFINE_H_
