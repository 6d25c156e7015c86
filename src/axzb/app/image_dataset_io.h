// Image data sets (ImageDataset, images/dataset.h) from disk, in any of
// their three formats: the JSON manifest (image_manifest.h),
// industrial_calibration's cal_data.yaml (industrial_calibration.h), a
// RWHEC folder (rwhec.h). The images themselves: image_files.h. No OpenCV.
//
// The format follows from the path (DetectImageDatasetFormat): a directory
// is a RWHEC data set, a name ending in .yaml or .yml is a cal_data.yaml,
// anything else the JSON manifest.
//
// Once read, every format means the same for A_i X = Z B_i (core/problem.h):
// ImageStation::base_from_flange is B_i, the flange pose in the robot base
// frame, in the target's length unit, and the setup (images/setup.h) fixes
// the rest:
//   eye-in-hand: A_i = target_from_camera, X = camera_from_flange, Z = target_from_base;
//   eye-to-hand: A_i = camera_from_target, X = target_from_flange, Z = camera_from_base.
// Robot rotations are checked with core/validate.h's CheckHomogeneous /
// CheckRigid (its tolerance) and then snapped onto SO(3) (core/so3.h
// ProjectToSO3) as read, so every B_i is a proper rigid transform; an
// inversion, where a format needs one, comes after the snap. No format's
// lengths are converted: the robot translations must be in the unit of the
// target's square, and the results come out in it.
//
// Image size: no format has to hold it. A given camera without one (every
// industrial_calibration camera, a manifest without image_size) has width =
// height = 0 in the data set; its K and dist are still checked by
// CameraModel::IsValid. LoadImages checks a size that is given;
// CameraWithImageSize fills one that is not (image_files.h).
//
// Errors: a status (kInvalidInput) with a one-line message naming the file
// and where in it ("manifest.json: stations[4].robot: rotation block is not
// a rotation (...)"); never an exception, a crash or a hang. Files over
// kMaxDatasetFileBytes (text_files.h) are refused.
#ifndef AXZB_APP_IMAGE_DATASET_IO_H_
#define AXZB_APP_IMAGE_DATASET_IO_H_

#include <string>

#include "axzb/core/status.h"
#include "axzb/images/dataset.h"

namespace axzb {

enum class ImageDatasetFormat { kManifestJson, kIndustrialCalibration, kRwhec };

// "manifest-json", "industrial-calibration", "rwhec".
const char* ImageDatasetFormatToString(ImageDatasetFormat format);

// A directory: kRwhec; a name ending in .yaml or .yml (any case):
// kIndustrialCalibration; else kManifestJson.
ImageDatasetFormat DetectImageDatasetFormat(const std::string& path);

// Reads the data set at `path` (a manifest may be "-", standard input) in
// the format DetectImageDatasetFormat picks.
StatusOr<ImageDataset> ReadImageDataset(const std::string& path);

}  // namespace axzb

#endif  // AXZB_APP_IMAGE_DATASET_IO_H_
