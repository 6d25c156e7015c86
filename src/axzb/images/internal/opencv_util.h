// Conversions between OpenCV's pose and error types and the library's;
// internal to the images layer, not installed.
#ifndef AXZB_IMAGES_INTERNAL_OPENCV_UTIL_H_
#define AXZB_IMAGES_INTERNAL_OPENCV_UTIL_H_

#include <string>

#include <opencv2/core.hpp>

#include "axzb/core/rigid3.h"

namespace axzb::internal {

// camera_from_target from OpenCV's (rvec, tvec) (3x1 or 1x3, double):
// rotation by cv::Rodrigues, projected onto SO(3) (so3.h ProjectToSO3).
// Non-finite input gives a non-finite result (callers check).
Rigid3 RigidFromRodrigues(const cv::Mat& rvec, const cv::Mat& tvec);

// cv::Exception's own message (e.err, without OpenCV's file and line), on
// one line.
std::string OpenCvMessage(const cv::Exception& e);

}  // namespace axzb::internal

#endif  // AXZB_IMAGES_INTERNAL_OPENCV_UTIL_H_
