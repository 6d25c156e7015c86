// What the data determine: the motion of the stations, measured on the
// poses themselves, and the directions of X and Z that an information
// matrix leaves undetermined, said in words. The pose-level diagnostics
// (calibration/diagnostics.h) and the refinement on images (images/) share
// both, so an undetermined part has one wording everywhere.
//
// Motion. Of the flange rotations R_Bi (or any set of station rotations):
//  - the relative rotations Log(R_i^T R_j), i < j (over at most 200
//    stations evenly spaced in input order): their largest angle, and the
//    singular values s1 >= s2 >= s3 of the stacked rotation vectors (RMS);
//    the axis spread 2 atan(s2 / s1) is the angle between the axes for two
//    axes, 0 for a single axis (every relative rotation about one axis);
//  - the distinct orientations: stations grouped greedily in input order,
//    a station joining the first group whose first member is within
//    `distinct_deg` of it.
// X and Z need relative rotations about two non-parallel axes (Tsai and
// Lenz 1989; Shiu and Ahmad 1989): with one axis, the rotation about it and
// the translation along it are not determined; with one orientation, no
// rotation is.
//
// Undetermined directions. F is the information matrix of the parameters
// (w_X, v_X, w_Z, v_Z, others...) in the perturbation convention of ml
// (uncertainty.h): X' = (R_X Exp(w_X), t_X + v_X), likewise Z, so w_X is in
// X's source frame (the flange, for camera_from_flange) and v_X in its
// target frame (the camera); w_Z in Z's source frame, v_Z in its target
// frame. Parameters after the first 12 (intrinsics of a camera, say) are
// nuisance parameters: X and Z are judged on their marginal covariance.
//  - Singular F (numerics/information.h: unit-diagonal scaling, eigenvalues
//    below 1e-12 of the largest): each null direction is attributed to the
//    part of X or Z (rotation in radians, translation divided by the scene
//    length) that carries most of it; a null direction with nothing in X or
//    Z (the other parameters alone) is not reported.
//  - Otherwise C = F^-1 and, per part, the largest standard deviation of
//    its 3x3 marginal block against a limit: rotations max_rotation_sigma_deg
//    (30 deg), translations max_translation_sigma (0.5) times the scene
//    length (the size of the cell, e.g. CharacteristicLength of the pairs).
//    Beyond those the first-order covariance no longer describes the error
//    (the cost is far from quadratic over the uncertain range), so the
//    estimate is not a calibration: callers make it an error.
#ifndef AXZB_MODEL_OBSERVABILITY_H_
#define AXZB_MODEL_OBSERVABILITY_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"
#include "axzb/core/status.h"

namespace axzb {

// The motion of a set of station rotations (header).
struct MotionSummary {
  int stations = 0;
  int distinct_orientations = 0;
  double max_relative_rotation_deg = 0.0;
  double min_relative_rotation_deg = 0.0;
  Eigen::Vector3d rotation_spread_deg = Eigen::Vector3d::Zero();  // s1, s2, s3
  double axis_spread_deg = 0.0;
  Eigen::Vector3d dominant_axis = Eigen::Vector3d::Zero();  // unit, in the rotations' own frame
};

struct MotionOptions {
  // Two station orientations within this angle count as one.
  double distinct_deg = 1.0;
  // Below these, MotionReason names the motion as the reason.
  double min_rotation_deg = 5.0;
  double min_axis_spread_deg = 6.0;
  bool IsValid(std::string* error) const;
};

// `rotations` must be rotations; fewer than 2 give zero angles.
MotionSummary SummarizeMotion(const std::vector<Eigen::Matrix3d>& rotations,
                              const MotionOptions& options = {});

// Why such a motion leaves X and Z undetermined, in words, with the figure
// ("the stations have only 2 distinct flange orientations", "the flange
// rotates by at most 3.1 deg between stations", "the stations' flange
// rotations are about nearly one axis (axis spread 1.2 deg)"); empty when
// the motion itself is not the reason.
std::string MotionReason(const MotionSummary& motion, const MotionOptions& options = {});

// The four parts of (X, Z) in the parameter order of F.
enum class PosePart { kRotationX, kTranslationX, kRotationZ, kTranslationZ };

struct ObservabilityLimits {
  double max_rotation_sigma_deg = 30.0;
  double max_translation_sigma = 0.5;  // times the scene length
  bool IsValid(std::string* error) const;
};

struct UndeterminedDirection {
  PosePart part = PosePart::kRotationX;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();  // unit, in the part's frame (header)
  // Standard deviation along `axis` (radians or the length unit); infinity
  // when F is singular there.
  double sigma = 0.0;
};

struct Observability {
  bool singular = false;
  // Worst first; empty when X and Z are determined within the limits.
  std::vector<UndeterminedDirection> undetermined;
  // The largest marginal standard deviation of each part (rad, length, rad,
  // length); infinity when F is singular.
  Eigen::Vector4d worst_sigma = Eigen::Vector4d::Zero();
  bool determined() const { return undetermined.empty(); }
};

// F: square, at least 12 x 12, symmetric, finite (header). scene_length > 0.
Observability AssessObservability(const Eigen::MatrixXd& information, double scene_length,
                                  const ObservabilityLimits& limits = {});

// The frames of X and Z, for the wording: X = x_to_from_x_from, Z likewise.
struct PoseFrames {
  std::string x_from = "flange", x_to = "camera";
  std::string z_from = "base", z_to = "world";
};

// One line: "the translation of X along the optical axis is not determined
// (standard deviation 2.6e+06, 520x the scene's size 5e+03)"; a direction
// in a frame named "camera" within 15 deg of its z axis is "the optical
// axis", any other "[0.00, 0.71, 0.71] in the <frame> frame". `reason`
// (MotionReason), when not empty, follows after ": ".
std::string DescribeUndetermined(const UndeterminedDirection& direction, double scene_length,
                                 const PoseFrames& frames = {}, const std::string& reason = "");

// Whether `pairs` determine X and Z near (X, Z) under `noise`. First the
// motion against the noise: with s1 >= s2 the singular values of the
// relative rotation vectors Log(R_0^T R_i) of the A_i, and of the B_i
// (RelativeRotationSpread, core/validate.h), pure noise of sigma rad per
// axis gives about sigma sqrt(2 (n - 1)); s1 within kMotionNoiseSigmas
// times that is no rotation, s2 within it rotation about one axis, and
// either leaves X and Z undetermined whatever the information matrix says
// (its weak directions are then set by the noise, and its first-order
// covariance no longer describes the error). Then the information matrix
// of the noise model (InformationMatrix, uncertainty.h) judged by
// AssessObservability on CharacteristicLength(pairs). Ok, or kDegenerate
// naming what is not determined and why (DescribeUndetermined with the
// MotionReason of the B_i's rotations). The pairs, X, Z and noise must be
// valid (the caller's entry point checks them).
constexpr double kMotionNoiseSigmas = 3.0;
Check CheckDetermined(const std::vector<PosePair>& pairs, const Rigid3& X, const Rigid3& Z,
                      const NoiseModel& noise, const ObservabilityLimits& limits = {},
                      const PoseFrames& frames = {});

}  // namespace axzb

#endif  // AXZB_MODEL_OBSERVABILITY_H_
