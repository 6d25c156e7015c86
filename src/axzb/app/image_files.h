// The images of a data set (images/dataset.h), loaded from disk with OpenCV.
#ifndef AXZB_APP_IMAGE_FILES_H_
#define AXZB_APP_IMAGE_FILES_H_

#include <vector>

#include <opencv2/core.hpp>

#include "axzb/core/status.h"
#include "axzb/images/camera.h"
#include "axzb/images/dataset.h"

namespace axzb {

// Every station's image, in station order, read with cv::imread
// (IMREAD_ANYCOLOR | IMREAD_IGNORE_ORIENTATION: 8-bit, grey or colour as
// stored, pixels as the camera delivered them), on `threads` threads (0: as
// many as the machine has). Errors name the station and the file: a missing
// or unreadable image, an image of another size than the first station's
// (both sizes), a camera whose given size differs from the images'.
StatusOr<std::vector<cv::Mat>> LoadImages(const ImageDataset& dataset, int threads = 0);

// `camera` with the images' size: filled when the camera has none (width =
// height = 0), checked when it has one. Errors: no images, images of
// different sizes, a size mismatch.
StatusOr<CameraModel> CameraWithImageSize(const CameraModel& camera,
                                          const std::vector<cv::Mat>& images);

}  // namespace axzb

#endif  // AXZB_APP_IMAGE_FILES_H_
