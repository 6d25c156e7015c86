// The image manifest: the JSON input of `axzb calibrate-images`, read and
// written here (docs/formats.md). No OpenCV.
//
//   {"setup": "eye-in-hand" | "eye-to-hand",
//    "target": {"type": "chessboard" | "circles" | "acircles",
//               "cols": C, "rows": R, "square": S}
//            | {"type": "charuco", "squares_x": SX, "squares_y": SY,
//               "square": S, "marker": M, "dictionary": "DICT_6X6_250"},
//    "camera": {"K": 3x3, "dist": [...], "image_size": [w, h]},   (optional)
//    "stations": [{"image": "images/0001.png", "robot": 4x4}, ...],
//    "robot_convention": "base_from_flange" | "flange_from_base",  (optional)
//    "units": "mm"}                                                (optional)
//
// Targets as images/target.h defines them (cols and rows: inner corners or
// circles per row and per column; square in the robot's length unit).
// `camera` is OpenCV's pinhole model (K, dist as cv::projectPoints reads
// them); absent, the intrinsics are calibrated from the images. Image paths
// are relative to the manifest's folder (absolute ones as they are).
// `robot` is the flange pose base_from_flange, so B_i = robot; with
// "robot_convention": "flange_from_base" it is the inverse, B_i =
// inv(robot). Robot rotations are checked (core/validate.h) and snapped
// onto SO(3) as read, before any inversion. "units" is informative and
// ignored; "camera.image_size" may be left out; "dictionary" may also be
// OpenCV's integer id. Other keys are ignored. Errors name the file and the
// JSON path ("manifest.json: stations[4].robot[1][2]: must be a number").
//
// One camera and one target per manifest: the keys of a manifest of
// several cameras and targets ("cameras", "targets", "stations[].images"
// by camera) are not read.
#ifndef AXZB_APP_IMAGE_MANIFEST_H_
#define AXZB_APP_IMAGE_MANIFEST_H_

#include <string>

#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/images/camera.h"
#include "axzb/images/dataset.h"

namespace axzb {

// The manifest in `text`. `name` is the file as messages name it;
// ImageStation::path = base_dir / image (empty base_dir: as written).
StatusOr<ImageDataset> ParseImageManifestJson(const std::string& text, const std::string& base_dir,
                                              const std::string& name = "manifest");

// The truth of a simulated data set, written under the key "truth" (which
// readers ignore): X, Z and the camera that rendered the images.
struct ManifestTruth {
  Rigid3 X;
  Rigid3 Z;
  CameraModel camera;
};

// A data set as the manifest: setup, target, camera if any, stations with
// their image paths as given and robot = base_from_flange; with `truth`,
// "truth": {"X", "Z", "camera"}.
std::string ImageDatasetToManifestJson(const ImageDataset& dataset,
                                       const ManifestTruth* truth = nullptr);

}  // namespace axzb

#endif  // AXZB_APP_IMAGE_MANIFEST_H_
