#include "axzb/images/named_options.h"

namespace axzb {

StatusOr<ImagePipelineOptions> ToImagePipelineOptions(const NamedImagePipelineOptions& named) {
  ImagePipelineOptions out;
  out = named.base;
  const std::optional<ChessboardDetector> detector = StringToChessboardDetector(named.detector);
  if (!detector) {
    return Check::Fail(Status::kInvalidOptions,
                            "unknown detector '" + named.detector + "' (known: classic, sb)");
  }
  const std::optional<RefineLoss> loss = StringToRefineLoss(named.loss);
  if (!loss) {
    return Check::Fail(Status::kInvalidOptions, "unknown loss '" + named.loss + "' (known: huber, none)");
  }
  out.detection.chessboard_detector = *detector;
  out.refine.loss = *loss;
  if (named.homography_threshold_px) out.homography_threshold_px = named.homography_threshold_px;
  out.caller = named.caller;
  if (named.refine_camera) out.given_camera = CameraRefinement::kRefine;
  if (named.fix_camera) out.calibrated_camera = CameraRefinement::kHold;
  if (!named.intrinsics.empty()) {
    const std::optional<CameraRefinement> choice = StringToCameraRefinement(named.intrinsics);
    if (!choice) {
      return Check::Fail(Status::kInvalidOptions, "unknown intrinsics choice '" + named.intrinsics +
                                                      "' (known: " + CameraRefinementNames() + ")");
    }
    if (named.refine_camera || named.fix_camera) {
      return Check::Fail(Status::kInvalidOptions,
                         OptionWithValue("intrinsics", named.intrinsics, named.caller) + " and " +
                             FlagName(named.refine_camera ? "refine_camera" : "fix_camera", named.caller) +
                             " both say what to refine of the camera: give one");
    }
    out.given_camera = *choice;
    out.calibrated_camera = *choice;
  }
  return out;
}

}  // namespace axzb
