// The camera's pose from one view of a planar target (perspective-n-point),
// by OpenCV, never re-derived:
//  1. cv::solvePnPGeneric with SOLVEPNP_IPPE (Collins and Bartoli,
//     "Infinitesimal Plane-Based Pose Estimation", IJCV 109(3), 2014): the
//     two poses a view of a plane admits (the second is the reflection of
//     the plane about the line of sight, often nearly as good for a small or
//     distant target);
//  2. each refined by cv::solvePnPRefineLM (Levenberg-Marquardt on the
//     reprojection error, OpenCV's camera model, camera.h);
//  3. of the refined poses that put every observed point in front of the
//     camera (z > 0 in the camera frame), the one with the lower RMS
//     reprojection error.
//
// Frames and units: `camera_from_target` maps target-frame points
// (target.h, z = 0 on the plane) into the camera frame (camera.h: z along
// the optical axis, x right, y down in the image); its translation is in
// the target's length unit. The rotation comes from cv::Rodrigues and is
// projected onto SO(3) (so3.h ProjectToSO3), so the Rigid3 invariant holds
// to rounding.
//
// Minimum data: 4 observed points not all on one line (IPPE's minimum).
// Bad input (an invalid target or camera, an observation whose ids or
// pixels do not fit the target, fewer than 4 points) gives kInvalidInput or
// kTooFewPairs; collinear points or no pose with every point in front of the
// camera give kDegenerate; an OpenCV failure gives kNoConvergence. Messages
// are one line.
#ifndef AXZB_IMAGES_PNP_H_
#define AXZB_IMAGES_PNP_H_

#include <limits>
#include <string>

#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/images/camera.h"
#include "axzb/images/observation.h"
#include "axzb/images/target.h"

namespace axzb {

// Fewest points EstimateCameraFromTarget accepts.
constexpr int kPnPMinPoints = 4;

struct PnPResult : Outcome {
  using Outcome::Outcome;

  Rigid3 camera_from_target;
  // sqrt(mean over the observed points of |u - u_hat|^2), pixels, u_hat the
  // projection (camera.h ProjectPoints) under camera_from_target.
  double rms_px = 0.0;
  // The same for the other IPPE pose after the same refinement; infinity
  // when there was none or it put a point behind the camera. Close to
  // rms_px: the view does not tell the two apart (the pose's rotation is
  // then poorly determined).
  double alternative_rms_px = std::numeric_limits<double>::infinity();
};

// The pose of `camera` relative to `target` from the points of
// `observation` (observation.h: ids into Target::Points(), ascending).
PnPResult EstimateCameraFromTarget(const Target& target, const TargetObservation& observation,
                                   const CameraModel& camera);

}  // namespace axzb

#endif  // AXZB_IMAGES_PNP_H_
