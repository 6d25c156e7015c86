// Reading image data sets (ImageDataset, images/dataset.h) from three
// formats, and loading their images.
//
// The format follows from the path (DetectImageDatasetFormat): a directory
// is a RWHEC data set, a name ending in .yaml or .yml is
// industrial_calibration's cal_data.yaml, anything else is the JSON
// manifest of CONTRACT.md.
//
// Once read, every format means the same for A_i X = Z B_i (problem.h):
// ImageStation::base_from_flange is B_i, the flange pose in the robot base
// frame, in the target's length unit, and the setup (setup.h) fixes the rest:
//   eye-in-hand: A_i = target_from_camera, X = camera_from_flange, Z = target_from_base;
//   eye-to-hand: A_i = camera_from_target, X = target_from_flange, Z = camera_from_base.
// Robot rotations are checked with validate.h's CheckHomogeneous / CheckRigid
// (its tolerance) and then snapped onto SO(3) (so3.h ProjectToSO3) as read,
// so every B_i is a proper rigid transform; an inversion, where a format
// needs one, comes after the snap. No format's lengths are converted: the
// robot translations must be in the unit of the target's square, and the
// results come out in it.
//
// 1. JSON manifest (CONTRACT.md, calibrate-images):
//      {"setup": "eye-in-hand" | "eye-to-hand",
//       "target": {"type": "chessboard" | "circles" | "acircles",
//                  "cols": C, "rows": R, "square": S}
//               | {"type": "charuco", "squares_x": SX, "squares_y": SY,
//                  "square": S, "marker": M, "dictionary": "DICT_6X6_250"},
//       "camera": {"K": 3x3, "dist": [...], "image_size": [w, h]},   (optional)
//       "stations": [{"image": "images/0001.png", "robot": 4x4}, ...],
//       "robot_convention": "base_from_flange" | "flange_from_base",  (optional)
//       "units": "mm"}                                                (optional)
//    Targets as target.h defines them (cols and rows: inner corners or
//    circles per row and per column). Image paths relative to the
//    manifest's folder (absolute ones as they are). `robot` is
//    base_from_flange, so B_i = robot; with the extension
//    "robot_convention": "flange_from_base" it is the inverse, B_i =
//    inv(robot). Further extensions: "units" is informative and ignored;
//    "camera.image_size" may be left out; "dictionary" may also be OpenCV's
//    integer id. Other keys are ignored. Errors name the JSON path
//    ("stations[4].robot[1][2]").
//
// 2. industrial_calibration's cal_data.yaml (ROS-Industrial,
//    github.com/ros-industrial/industrial_calibration, examples/data/*/ and
//    examples/extrinsic_hand_eye.cpp, which reads it; the shared data set
//    data/charuco_eye_to_hand is one):
//      data: [{image: images/0.png, pose: poses/0.yaml}, ...]   (relative to the file's folder)
//      static_camera: true | false                              (required)
//      target_finder: {type: ..., ...}                          (required)
//      intrinsics: {fx, fy, cx, cy}                             (optional)
//      homography_threshold: px                                 (optional)
//    Each pose file holds x y z (metres) and a unit quaternion qx qy qz qw
//    (Hamilton, Eigen's): the flange pose base_from_flange, which their
//    solver takes as the observation's to_target_mount (static camera) or
//    to_camera_mount (camera on the wrist). B_i = that pose.
//    static_camera: true = eye-to-hand, false = eye-in-hand.
//    target_finder types:
//      CharucoGridTargetFinder {rows, cols, chessboard_dim, aruco_marker_dim,
//        dictionary: OpenCV's integer id}: they build
//        CharucoBoard::create(cols, rows, ...), so squares_x = cols,
//        squares_y = rows, square = chessboard_dim, marker = aruco_marker_dim.
//      ModifiedCircleGridTargetFinder {rows, cols, spacing}: read as a
//        symmetric circle grid, cols x rows, centre distance spacing
//        (target.h kCircleGrid). Their target frame is not OpenCV's: their
//        origin is the first circle of the last row (the large one) and y
//        runs up the grid, so the transform holding the target (Z
//        eye-in-hand, X eye-to-hand) differs from theirs by a fixed one; and
//        the large circle that fixes their ordering is not used by OpenCV's
//        findCirclesGrid. circle_detector_params are ignored.
//      The aliases industrial_calibration::<Type>Plugin are accepted; any
//      other type (their ArucoGridTargetFinder, ...) is an error.
//    intrinsics: a pinhole camera without distortion (dist empty).
//    homography_threshold: ImageDataset::homography_threshold_px.
//    Their initial guesses and other keys are ignored. Their lengths are
//    metres, so results come out in metres.
//
// 3. RWHEC, Tabb and Ahmad Yousef's robot-world hand-eye(s) calibration
//    (Machine Vision and Applications 28(5), 2017; the format is the one
//    their code reads, github.com/amy-tabb/RWHEC-Tabb-AhmadYousef,
//    code_src/Tabb_AhmadYousef_RWHEC_Jun2018_main.cpp and Calibration2.cpp).
//    Pass the data set's directory DIR:
//      DIR/calibration_object.txt: "tag value" tokens chess_mm_height,
//        chess_mm_width (the side of a square, their data sets: mm),
//        chess_height, chess_width. Their code looks each tag up (order
//        free), passes cv::Size(chess_width, chess_height) to
//        findChessboardCorners and puts corner (i, j) at (j w, i h): the
//        counts are inner corners, chess_width per row. So chessboard
//        cols = chess_width, rows = chess_height, square = the side.
//        Rectangular squares (height != width) are an error: their main
//        passes the two sides in swapped order, which only works when equal.
//      DIR/robot_cali.txt: the count N, then N 4x4 matrices, row by row,
//        whitespace-separated. They are their B_i, which map robot-base
//        coordinates into the gripper frame (their README: "our definition
//        is the inverse of some other works"; their cost is
//        ||A_i X - Z B_i|| with A_i = camera_from_target from
//        calibrateCamera): flange_from_base, in mm. So B_i = inv(matrix i),
//        and their X = target_from_base is our Z, their Z =
//        camera_from_flange our X.
//      DIR/images/camera0/: the images; station i is the i-th in their
//        order: names sorted by length, then lexicographically, skipping
//        names that start with '.' or end in '~', and files ending in "txt"
//        (their optional initial intrinsics guess, not used here). N must
//        equal the number of images. Exactly one camera folder: their
//        hand-multiple-eye data sets (camera0, camera1, ...) are an error.
//        DIR/internal_images/ (images for the intrinsics only) is not read.
//    Setup eye-in-hand (their cameras are on the robot; the format has no
//    field for it); no camera (the intrinsics are calibrated).
//
// Image size: no format has to hold it. A given camera without one (every
// industrial_calibration camera, a manifest without image_size) has
// width = height = 0 in the data set; its K and dist are still checked by
// CameraModel::IsValid. LoadImages checks a size that is given;
// CameraWithImageSize fills one that is not.
//
// Errors: a status (kInvalidInput) with a one-line message naming the file
// and where in it ("manifest.json: stations[4].robot: rotation block is not
// a rotation (...)", "poses/7.yaml: missing key 'qw' (data[7].pose of
// cal_data.yaml)", "cal_data.yaml: target_finder.type 'Foo' is not
// supported (known: ...)"); never an exception, a crash or a hang. Files
// over kMaxDatasetFileBytes are refused.
#ifndef AXZB_APP_IMAGE_DATASET_IO_H_
#define AXZB_APP_IMAGE_DATASET_IO_H_

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/images/camera.h"
#include "axzb/images/dataset.h"
#include "axzb/images/target.h"

namespace axzb {

enum class ImageDatasetFormat { kManifestJson, kIndustrialCalibration, kRwhec };

// "manifest-json", "industrial-calibration", "rwhec".
const char* ImageDatasetFormatToString(ImageDatasetFormat format);

// A directory: kRwhec; a name ending in .yaml or .yml (any case):
// kIndustrialCalibration; else kManifestJson.
ImageDatasetFormat DetectImageDatasetFormat(const std::string& path);

// The largest text file the readers accept.
constexpr size_t kMaxDatasetFileBytes = size_t{64} << 20;

// Reads the data set at `path` in the format DetectImageDatasetFormat picks.
StatusOr<ImageDataset> ReadImageDataset(const std::string& path);

// The text-level readers behind ReadImageDataset. `name` is the file as
// messages name it; `base_dir` the folder relative paths are resolved
// against (ImageStation::path = base_dir / image; empty: as written).

// The JSON manifest.
StatusOr<ImageDataset> ParseImageManifestJson(const std::string& text, const std::string& base_dir,
                                              const std::string& name = "manifest");

// Reads a file the cal_data.yaml refers to (a pose file), given its
// resolved path.
using TextFileReader = std::function<StatusOr<std::string>(const std::string& path)>;

// industrial_calibration's cal_data.yaml; pose files are read through
// `read_pose_file` (given base_dir / pose).
StatusOr<ImageDataset> ParseIndustrialCalibrationYaml(const std::string& text,
                                                      const std::string& base_dir,
                                                      const std::string& name,
                                                      const TextFileReader& read_pose_file);

// One industrial_calibration pose file: base_from_flange.
StatusOr<Rigid3> ParseIndustrialCalibrationPose(const std::string& text, const std::string& name);

// RWHEC's calibration_object.txt: the chessboard.
StatusOr<Target> ParseRwhecCalibrationObject(const std::string& text, const std::string& name);

// RWHEC's robot_cali.txt: base_from_flange of every station (the inverses of
// the file's matrices).
StatusOr<std::vector<Rigid3>> ParseRwhecRobotPoses(const std::string& text,
                                                   const std::string& name);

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

#endif  // AXZB_APP_IMAGE_DATASET_IO_H_
