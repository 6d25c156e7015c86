// The image pipeline's options as a user names them (the CLI's flags of
// calibrate-images, the keywords of the Python calibrate_images): the
// detector, the loss and what to refine of the camera by name, "refine a
// given camera" and "hold a calibrated one" as two flags. One mapping onto
// ImagePipelineOptions.
#ifndef AXZB_IMAGES_NAMED_OPTIONS_H_
#define AXZB_IMAGES_NAMED_OPTIONS_H_

#include <optional>
#include <string>

#include "axzb/core/status.h"
#include "axzb/images/pipeline.h"

namespace axzb {

struct NamedImagePipelineOptions {
  // Everything that needs no name: holdout folds and seed, the intrinsics
  // (distortion count, fix_k3, zero_tangent), threads, ... Its detector,
  // loss, homography threshold and camera flags are set from the fields below.
  ImagePipelineOptions base;
  std::string detector = ChessboardDetectorToString(DetectionOptions().chessboard_detector);
  std::string loss = RefineLossToString(RefineOptions().loss);
  // Absent: the data set's threshold, else the default.
  std::optional<double> homography_threshold_px;
  bool refine_camera = false;  // refine a given camera with X and Z
  bool fix_camera = false;     // hold a camera calibrated from the images
  // What to refine of the camera, given or calibrated ("auto", "refine",
  // "refine-intrinsics", "hold"; pipeline.h CameraRefinement); empty: the
  // defaults (auto for a calibrated camera, hold for a given one) as
  // changed by the two flags above. Not with either flag.
  std::string intrinsics;
  // Who calls: messages name options as this caller writes them.
  Caller caller = Caller::kCpp;
};

// kInvalidOptions with a one-line message for an unknown detector, loss or
// intrinsics choice ("unknown detector 'x' (known: classic, sb)"), or an
// intrinsics choice together with one of the two flags.
StatusOr<ImagePipelineOptions> ToImagePipelineOptions(const NamedImagePipelineOptions& named);

}  // namespace axzb

#endif  // AXZB_IMAGES_NAMED_OPTIONS_H_
