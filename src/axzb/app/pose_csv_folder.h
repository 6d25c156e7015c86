// The CSV folder layout of Wise et al.'s public data ("A Certifiably Correct
// Algorithm for Generalized Robot-World and Hand-Eye Calibration", IJRR
// 2025; github.com/utiasSTARS/certifiable-rwhe-calibration, data/): a folder
// of file pairs tag_T_cam_C_A.csv and tag_T_cam_C_B.csv (T, C non-negative
// integers), read into labelled unknowns (core/labelled_problem.h). No
// OpenCV.
//
// Each row of a file is one pose, `w,x,y,z,px,py,pz`: a unit quaternion
// (Hamilton, scalar first) and a position. Row i of the A file and row i of
// the B file are one measurement A_i X_tag_T = Z_cam_C B_i: labels "tag_T"
// (an X) and "cam_C" (a Z), T and C as integers ("tag_03" is "tag_3").
//
// Tolerant of what real files hold: a header line (a first non-blank line
// in which no value is a number), blank lines, lines starting with '#', CRLF line
// ends, spaces around the values, values separated by white space instead of
// commas, one trailing separator; other files in the folder are ignored.
// Strict about what matters, with one-line errors naming the file and the
// row ("DIR/tag_0_cam_1_B.csv: line 7 (row 6): not a unit quaternion (norm
// 1.02); normalise it ..."; lines and rows 1-based, as an editor shows them):
// a value that is not a finite number, a row of other than 7 values, a
// quaternion off unit norm (core/matrices.h, QuaternionToRotation), an A file
// without its B file or the reverse, A and B files of different row counts
// (naming the longer file and its first row without a partner),
// two files naming the same pair (tag_1 and tag_01), no file pair at all.
// A file pair with no rows adds no measurement.
//
// The format carries no noise model: give one to calibrate or let `ml`
// estimate it.
#ifndef AXZB_APP_POSE_CSV_FOLDER_H_
#define AXZB_APP_POSE_CSV_FOLDER_H_

#include <string>
#include <vector>

#include "axzb/core/labelled_problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"

namespace axzb {

// The poses of one file's text, in row order; `name` starts every message.
StatusOr<std::vector<Rigid3>> ParsePoseCsv(const std::string& text, const std::string& name);

// The folder `dir`: x_labels "tag_T" by increasing T, z_labels "cam_C" by
// increasing C, the measurements by (T, C) and then row; no noise model.
StatusOr<LabelledProblem> ReadPoseCsvFolder(const std::string& dir);

}  // namespace axzb

#endif  // AXZB_APP_POSE_CSV_FOLDER_H_
