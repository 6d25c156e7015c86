// 2D-3D correspondences of one observation, for the OpenCV calls of the
// images layer (intrinsics.cc, pnp.cc); internal, not installed.
#ifndef AXZB_IMAGES_INTERNAL_CORRESPONDENCES_H_
#define AXZB_IMAGES_INTERNAL_CORRESPONDENCES_H_

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "axzb/core/status.h"
#include "axzb/images/observation.h"
#include "axzb/images/target.h"

namespace axzb::internal {

// The observation against the target (observation.h): as many pixels as
// ids, ids in [0, target.NumPoints()) and strictly ascending, pixels finite,
// at least `min_points`. Messages start with `where` ("views[3]").
Check CheckObservation(const Target& target, const TargetObservation& observation,
                       int min_points, const std::string& where);

// Target points (target frame, z = 0) and their pixels, in the order of the
// observation's ids. The observation must have passed CheckObservation;
// `points` is Target::Points().
struct Correspondences {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
};
Correspondences MakeCorrespondences(const std::vector<Eigen::Vector3d>& points,
                                    const TargetObservation& observation);

}  // namespace axzb::internal

#endif  // AXZB_IMAGES_INTERNAL_CORRESPONDENCES_H_
