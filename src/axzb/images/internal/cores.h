// The cores of the images layer's public entry points (detect.h, pnp.h,
// intrinsics.h): each public function validates its options and input once
// and calls its core, which trusts them; the image pipeline (pipeline.h),
// having validated its data set at its own entry, calls the cores. Trusted:
// valid options, target and camera. What depends on one image or view (too
// few points, points on a line, an image of the wrong type) is still
// checked and reported by the cores.
#ifndef AXZB_IMAGES_INTERNAL_CORES_H_
#define AXZB_IMAGES_INTERNAL_CORES_H_

#include <vector>

#include <opencv2/core.hpp>

#include "axzb/images/camera.h"
#include "axzb/images/detect.h"
#include "axzb/images/intrinsics.h"
#include "axzb/images/observation.h"
#include "axzb/images/pnp.h"
#include "axzb/images/target.h"

namespace axzb::internal {

std::vector<Detection> DetectTargetsCore(const std::vector<cv::Mat>& images, const Target& target,
                                         const DetectionOptions& options);

// Also trusts the observation's ids and pixels (observation.h).
PnPResult PnPCore(const std::vector<Eigen::Vector3d>& points, const TargetObservation& observation,
                  const CameraModel& camera);

// Also trusts every view's ids and pixels, width and height > 0; checks
// the numbers of views and points.
IntrinsicsResult CalibrateIntrinsicsCore(const std::vector<Eigen::Vector3d>& points,
                                         const std::vector<TargetObservation>& views, int width,
                                         int height, const IntrinsicsOptions& options);

}  // namespace axzb::internal

#endif  // AXZB_IMAGES_INTERNAL_CORES_H_
