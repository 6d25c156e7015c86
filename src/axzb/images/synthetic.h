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

namespace axzb {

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

  static Target DefaultTarget();
  static ViewSamplingOptions DefaultViews();
};

struct SyntheticImages {
  CameraSetup setup = CameraSetup::kEyeInHand;
  Target target;
  CameraModel camera;  // the truth
  Rigid3 X, Z;         // the truth
  std::vector<StationObservation> stations;  // every corner, noisy pixels
  std::vector<Rigid3> camera_from_target;    // the true views
};

// Fewer stations than asked when the views run out (a target that does not
// fit the image); none for an invalid target, camera or view options.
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
