// OpenCV's own image pipeline, the peer the image pipeline (images/
// pipeline.h) is measured against (tests and benchmarks only):
// cv::calibrateCamera (when no camera is given; 5 coefficients, OpenCV's
// defaults) -> cv::solvePnP per view (SOLVEPNP_ITERATIVE, OpenCV's default)
// -> cv::calibrateRobotWorldHandEye, handed the poses in OpenCV's own frames
// as its documentation names them:
//  - eye-in-hand: R_world2cam = camera_from_target (solvePnP's output, the
//    target being the world), R_base2gripper = flange_from_base (the robot
//    pose inverted); its gripper2cam is then our X = camera_from_flange and
//    its base2world our Z = target_from_base;
//  - eye-to-hand (the camera plays the gripper's part: camera_from_target =
//    camera_from_base base_from_flange flange_from_target): R_world2cam =
//    camera_from_target, R_base2gripper = base_from_flange (the robot pose);
//    its gripper2cam is our Z = camera_from_base and its base2world our
//    X = target_from_flange.
#ifndef AXZB_REFERENCE_OPENCV_IMAGE_PIPELINE_H_
#define AXZB_REFERENCE_OPENCV_IMAGE_PIPELINE_H_

#include <optional>
#include <string>
#include <vector>

#include "axzb/core/rigid3.h"
#include "axzb/images/camera.h"
#include "axzb/images/refine.h"
#include "axzb/images/setup.h"
#include "axzb/images/target.h"
#include "reference/opencv_reference.h"

namespace axzb::reference {

struct OpenCvImageFit {
  bool ok = false;
  std::string message;
  Rigid3 X, Z;  // in the library's meaning (setup.h)
  CameraModel camera;
};

// On the stations `use` (indices into `stations`, each with points).
OpenCvImageFit OpenCvImagePipeline(CameraSetup setup, const Target& target,
                                   const std::optional<CameraModel>& camera, int width, int height,
                                   const std::vector<StationObservation>& stations,
                                   const std::vector<int>& use,
                                   OpenCvMethod method = OpenCvMethod::kShah);

}  // namespace axzb::reference

#endif  // AXZB_REFERENCE_OPENCV_IMAGE_PIPELINE_H_
