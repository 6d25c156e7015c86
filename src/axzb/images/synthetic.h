// Synthetic image observations with a known truth, for the tests and
// benchmarks of the image layer (one generator for all of them): a
// chessboard seen by a pinhole camera with OpenCV's distortion, from robot
// poses at which the whole board is in view, with Gaussian pixel noise.
//
// The views are drawn in the target frame: the camera looks at a point of
// the board's plane up to 0.3 / 0.22 `distance` from its centre (so that the
// board lands all over the image, for the distortion's sake) from a
// distance in [0.8, 1.2] `distance`, tilted from the board's normal by up to
// `max_tilt_deg` about a random horizontal axis, rolled by up to 60 degrees
// about its axis; a view is redrawn until every corner is in front of the
// camera and at least 10 px inside the image. The robot pose follows from
// the view and the true X, Z (setup.h): eye-in-hand B = inv(Z) inv(T) X,
// eye-to-hand B = inv(Z) T X, T = camera_from_target. Deterministic in
// `seed` (random.h).
#ifndef AXZB_IMAGES_SYNTHETIC_H_
#define AXZB_IMAGES_SYNTHETIC_H_

#include <cstdint>
#include <vector>

#include "axzb/core/random.h"
#include "axzb/core/rigid3.h"
#include "axzb/images/camera.h"
#include "axzb/images/refine.h"
#include "axzb/images/setup.h"
#include "axzb/images/target.h"

namespace axzb {

struct SyntheticImagesOptions {
  CameraSetup setup = CameraSetup::kEyeInHand;
  int stations = 16;
  int cols = 6, rows = 4;      // chessboard inner corners
  double square = 20.0;        // length unit (say mm)
  double distance = 250.0;     // nominal camera to board distance
  double max_tilt_deg = 35.0;
  double pixel_sigma = 0.3;    // per axis, px
  bool distortion = true;      // a 5-coefficient lens (k1 k2 p1 p2 k3); else none
  uint64_t seed = 1;        // the views
  uint64_t noise_seed = 1;  // the pixel noise (trials on fixed views vary this alone)
};

struct SyntheticImages {
  CameraSetup setup = CameraSetup::kEyeInHand;
  Target target;
  CameraModel camera;  // the truth: 640 x 480, f ~ 600 px
  Rigid3 X, Z;         // the truth
  std::vector<StationObservation> stations;  // every corner, noisy pixels
  std::vector<Rigid3> camera_from_target;    // the true views
};

SyntheticImages MakeSyntheticImages(const SyntheticImagesOptions& options);

// T (+) (w, v) with w, v of uniformly random directions and norms
// `rotation_rad`, `translation`: a start of a known distance from the truth.
Rigid3 PerturbPose(const Rigid3& pose, double rotation_rad, double translation, Rng& rng);

}  // namespace axzb

#endif  // AXZB_IMAGES_SYNTHETIC_H_
