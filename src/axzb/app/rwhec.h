// Tabb and Ahmad Yousef's RWHEC data sets (robot-world hand-eye(s)
// calibration, Machine Vision and Applications 28(5), 2017; the format their
// code reads, github.com/amy-tabb/RWHEC-Tabb-AhmadYousef,
// code_src/Tabb_AhmadYousef_RWHEC_Jun2018_main.cpp and Calibration2.cpp),
// read here. No OpenCV.
//
// A data set is a folder DIR:
//   DIR/calibration_object.txt: "tag value" tokens chess_mm_height,
//     chess_mm_width (the side of a square, their data sets: mm),
//     chess_height, chess_width. Their code looks each tag up (order free),
//     passes cv::Size(chess_width, chess_height) to findChessboardCorners
//     and puts corner (i, j) at (j w, i h): the counts are inner corners,
//     chess_width per row. So chessboard cols = chess_width, rows =
//     chess_height, square = the side. Rectangular squares (height !=
//     width) are an error: their main passes the two sides in swapped
//     order, which only works when equal.
//   DIR/robot_cali.txt: the count N, then N 4x4 matrices, row by row,
//     whitespace-separated. They are their B_i, which map robot-base
//     coordinates into the gripper frame (their README: "our definition is
//     the inverse of some other works"; their cost is ||A_i X - Z B_i||
//     with A_i = camera_from_target from calibrateCamera): flange_from_base,
//     in mm. So B_i = inv(matrix i) (snapped onto SO(3) first), and their X
//     = target_from_base is our Z, their Z = camera_from_flange our X.
//   DIR/images/camera0/: the images; station i is the i-th in their order:
//     names sorted by length, then lexicographically, skipping names that
//     start with '.' or end in '~', and files ending in "txt" (their
//     optional initial intrinsics guess, not used here). N must equal the
//     number of images. Exactly one camera folder: their hand-multiple-eye
//     data sets (camera0, camera1, ...) are an error. DIR/internal_images/
//     (images for the intrinsics only) is not read.
// Setup eye-in-hand (their cameras are on the robot; the format has no
// field for it); no camera (the intrinsics are calibrated).
//
// Errors name the file ("robot_cali.txt: matrix[3][1][2]: 'x' is not a
// number").
#ifndef AXZB_APP_RWHEC_H_
#define AXZB_APP_RWHEC_H_

#include <string>
#include <vector>

#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/images/dataset.h"
#include "axzb/images/target.h"

namespace axzb {

// calibration_object.txt: the chessboard. `name` starts every message.
StatusOr<Target> ParseRwhecCalibrationObject(const std::string& text, const std::string& name);

// robot_cali.txt: base_from_flange of every station (the inverses of the
// file's matrices).
StatusOr<std::vector<Rigid3>> ParseRwhecRobotPoses(const std::string& text,
                                                   const std::string& name);

// The data set in the folder `dir`.
StatusOr<ImageDataset> ReadRwhecDirectory(const std::string& dir);

}  // namespace axzb

#endif  // AXZB_APP_RWHEC_H_
