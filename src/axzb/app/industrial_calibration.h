// ROS-Industrial industrial_calibration's data sets: cal_data.yaml and its
// pose files, read here (github.com/ros-industrial/industrial_calibration,
// examples/data/*/ and examples/extrinsic_hand_eye.cpp, which reads them).
// No OpenCV.
//
//   data: [{image: images/0.png, pose: poses/0.yaml}, ...]   (relative to the file's folder)
//   static_camera: true | false                              (required)
//   target_finder: {type: ..., ...}                          (required)
//   intrinsics: {fx, fy, cx, cy}                             (optional)
//   homography_threshold: px                                 (optional)
//
// Each pose file holds x y z (metres) and a unit quaternion qx qy qz qw
// (Hamilton, Eigen's): the flange pose base_from_flange, which their solver
// takes as the observation's to_target_mount (static camera) or
// to_camera_mount (camera on the wrist). B_i = that pose.
// static_camera: true = eye-to-hand, false = eye-in-hand.
// target_finder types:
//   CharucoGridTargetFinder {rows, cols, chessboard_dim, aruco_marker_dim,
//     dictionary: OpenCV's integer id}: they build CharucoBoard::create(cols,
//     rows, ...), so squares_x = cols, squares_y = rows, square =
//     chessboard_dim, marker = aruco_marker_dim.
//   ModifiedCircleGridTargetFinder {rows, cols, spacing}: read as a
//     symmetric circle grid, cols x rows, centre distance spacing (target.h
//     kCircleGrid). Their target frame is not OpenCV's: their origin is the
//     first circle of the last row (the large one) and y runs up the grid,
//     so the transform holding the target (Z eye-in-hand, X eye-to-hand)
//     differs from theirs by a fixed one; and the large circle that fixes
//     their ordering is not used by OpenCV's findCirclesGrid.
//     circle_detector_params are ignored.
//   The aliases industrial_calibration::<Type>Plugin are accepted; any other
//   type (their ArucoGridTargetFinder, ...) is an error.
// intrinsics: a pinhole camera without distortion (dist empty), image size
// not given. homography_threshold: ImageDataset::homography_threshold_px.
// Their initial guesses and other keys are ignored. Their lengths are
// metres, so results come out in metres.
//
// Errors name the file and the key ("poses/7.yaml: missing key 'qw' (a
// number) (data[7].pose of cal_data.yaml)", "cal_data.yaml:
// target_finder.type 'Foo' is not supported (known: ...)").
#ifndef AXZB_APP_INDUSTRIAL_CALIBRATION_H_
#define AXZB_APP_INDUSTRIAL_CALIBRATION_H_

#include <functional>
#include <string>

#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/images/dataset.h"

namespace axzb {

// Reads a file the cal_data.yaml refers to (a pose file), given its
// resolved path.
using TextFileReader = std::function<StatusOr<std::string>(const std::string& path)>;

// cal_data.yaml in `text`; `name` is the file as messages name it, pose
// files are read through `read_pose_file` (given base_dir / pose), image
// paths are base_dir / image.
StatusOr<ImageDataset> ParseIndustrialCalibrationYaml(const std::string& text,
                                                      const std::string& base_dir,
                                                      const std::string& name,
                                                      const TextFileReader& read_pose_file);

// One pose file: base_from_flange. A quaternion off unit norm is refused
// (normalise it); an exact unit one is not needed, to the rotation tolerance.
StatusOr<Rigid3> ParseIndustrialCalibrationPose(const std::string& text, const std::string& name);

// The data set at `path` (a cal_data.yaml), its pose files read from disk.
StatusOr<ImageDataset> ReadIndustrialCalibration(const std::string& path);

}  // namespace axzb

#endif  // AXZB_APP_INDUSTRIAL_CALIBRATION_H_
