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
  out.refine_given_camera = named.refine_camera;
  out.refine_calibrated_camera = !named.fix_camera;
  return out;
}

}  // namespace axzb
