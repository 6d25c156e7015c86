// Synthetic calibration data with a known truth, for the tests, benchmarks
// and examples of the image layer (one generator for all of them): a target
// seen by a camera with OpenCV's distortion, from robot poses at which the
// whole target is in view, as observations with Gaussian pixel noise and,
// on request, as rendered images (render.h).
//
// The views come from SampleViews (render.h: every point of the target in
// front of the camera and inside the image, with the margin of `views`);
// the robot pose follows from the view T = camera_from_target and the true
// X, Z (setup.h): eye-in-hand B = inv(Z) inv(T) X, eye-to-hand
// B = inv(Z) T X. Deterministic in `seed` (the views) and `noise_seed` (the
// pixel noise), so trials on fixed views vary the noise alone.
//
// Two things make the data look like a user's rather than a paper's:
//  - `motion`: stations that share flange orientations (the robot only
//    translated between them), or whose flange rotations are all about
//    parallel axes: the motions that leave parts of X and Z undetermined;
//  - `robot`: a robot with kinematic errors (simulation/robot_errors.h):
//    the stations' poses are what its controller reports, a small
//    systematic error that depends on the joint configuration plus random
//    noise, not the true flange poses.
#ifndef AXZB_IMAGES_SYNTHETIC_H_
#define AXZB_IMAGES_SYNTHETIC_H_

#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "axzb/core/random.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/images/camera.h"
#include "axzb/images/dataset.h"
#include "axzb/images/refine.h"
#include "axzb/images/render.h"
#include "axzb/images/setup.h"
#include "axzb/images/target.h"
#include "axzb/simulation/kinematics.h"
#include "axzb/simulation/robot_errors.h"

namespace axzb {

// How the stations move; by default every view is free (SampleViews).
struct SyntheticMotion {
  // The first `shared_stations` stations (0: none) share
  // `shared_orientations` flange orientations, dealt in turn (station k has
  // orientation k mod shared_orientations); between stations of one
  // orientation the robot only translates. All stations with one
  // orientation: pure translations.
  int shared_stations = 0;
  int shared_orientations = 1;
  // Every flange rotation about parallel axes: each station's orientation
  // is one free view's rotated about one fixed axis (random, from the seed)
  // by an angle uniform in +-parallel_range_deg; the shared stations, if
  // any, take orientations of that family too.
  bool parallel_axes = false;
  double parallel_range_deg = 30.0;
};

// The robot of the stations, with kinematic errors (robot_errors.h). The
// truth Z is then chosen to put the centroid of the flange positions at
// `workspace_centre` (base frame); views the robot cannot reach are
// dropped. Lengths in the robot's unit: the target's must be the same (mm
// for the built-in robots).
struct SyntheticRobot {
  Robot robot = Ur5();
  RobotErrorOptions errors;
  Eigen::Vector3d workspace_centre = Eigen::Vector3d(450.0, 150.0, 300.0);
};

struct SyntheticImagesOptions {
  CameraSetup setup = CameraSetup::kEyeInHand;
  int stations = 16;
  // The target; the default is a chessboard of 6 x 4 inner corners, 20 mm
  // squares (the length unit of the truth's translations).
  Target target = DefaultTarget();
  // The camera; the default is 640 x 480, f ~ 600 px, with a five-coefficient
  // lens (k1 k2 p1 p2 k3) unless `distortion` is false.
  std::optional<CameraModel> camera;
  bool distortion = true;
  // The views: by default tilted up to 35 degrees, rolled up to 60, the
  // target filling half the image or more, so that the views cover the
  // image (for the distortion's sake).
  ViewSamplingOptions views = DefaultViews();
  double pixel_sigma = 0.3;  // per axis, px
  uint64_t seed = 1;         // the views
  uint64_t noise_seed = 1;   // the pixel noise
  // The truth; absent: fixed per setup (synthetic.cc). With `robot`, Z is
  // chosen by the workspace.
  std::optional<Rigid3> X, Z;
  SyntheticMotion motion;
  std::optional<SyntheticRobot> robot;

  static Target DefaultTarget();
  static ViewSamplingOptions DefaultViews();
};

struct SyntheticImages {
  CameraSetup setup = CameraSetup::kEyeInHand;
  Target target;
  CameraModel camera;  // the truth
  Rigid3 X, Z;         // the truth
  std::vector<StationObservation> stations;  // every corner, noisy pixels;
                                             // the reported robot poses
  std::vector<Rigid3> camera_from_target;    // the true views
  std::vector<Rigid3> true_base_from_flange; // = the reported ones without `robot`
  std::vector<Eigen::VectorXd> joints;       // with `robot`: q per station
};

// Fewer stations than asked when the views run out (a target that does not
// fit the image, poses out of the robot's reach); none for an invalid
// target, camera, view or robot error options.
SyntheticImages MakeSyntheticImages(const SyntheticImagesOptions& options);

// The images of `data`'s stations, rendered (render.h) from the true views;
// their noise is the renderer's (blur, noise, JPEG of `options`), not the
// observations' pixel noise. Fails as RenderTarget fails.
StatusOr<std::vector<cv::Mat>> RenderSyntheticImages(const SyntheticImages& data,
                                                     const RenderOptions& options = {});

// `data` as the data set a reader would give (dataset.h): its setup,
// target, the robot poses, images named "synthetic/NNN.png", and the true
// camera when `with_camera` (else none: calibrated from the images).
ImageDataset SyntheticDataset(const SyntheticImages& data, bool with_camera);

// T (+) (w, v) with w, v of uniformly random directions and norms
// `rotation_rad`, `translation`: a start of a known distance from the truth.
Rigid3 PerturbPose(const Rigid3& pose, double rotation_rad, double translation, Rng& rng);

}  // namespace axzb

#endif  // AXZB_IMAGES_SYNTHETIC_H_
