// A calibration data set as the user has it: the setup, the target, the
// camera (optional), and per station an image and the robot's pose. Read
// from a file by the app layer (app/image_dataset_io.h); the images
// themselves are loaded separately.
#ifndef AXZB_IMAGES_DATASET_H_
#define AXZB_IMAGES_DATASET_H_

#include <optional>
#include <string>
#include <vector>

#include "axzb/core/rigid3.h"
#include "axzb/images/camera.h"
#include "axzb/images/setup.h"
#include "axzb/images/target.h"

namespace axzb {

struct ImageStation {
  std::string image;        // as written in the input (reported back as is)
  std::string path;         // resolved: where the file is read from
  Rigid3 base_from_flange;  // B_i, in the target's length unit
};

struct ImageDataset {
  CameraSetup setup = CameraSetup::kEyeInHand;
  Target target;
  // Given intrinsics; absent: calibrated from the same images. A given
  // camera may have width = height = 0: its image size was not given and is
  // taken from the images (app/image_dataset_io.h CameraWithImageSize).
  std::optional<CameraModel> camera;
  std::vector<ImageStation> stations;
  // A homography threshold the input format carries, pixels, on the mean
  // residual (industrial_calibration's `homography_threshold`: the mean
  // error of a homography fitted to the target's points); absent: the
  // pipeline's default (on the largest residual).
  std::optional<double> homography_threshold_px;
};

}  // namespace axzb

#endif  // AXZB_IMAGES_DATASET_H_
