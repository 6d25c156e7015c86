// Calibration targets: which points a target has and where they are in its
// own frame (the target frame, z = 0 on its plane), in the user's length
// unit (the unit of the robot translations, docs/formats.md).
//
// Types and their OpenCV counterparts (the detector of each is OpenCV's;
// detect.h):
//  - kChessboard: `cols` x `rows` inner corners, OpenCV's patternSize
//    (cols, rows); point k (as findChessboardCorners orders them) at
//    (square (k mod cols), square (k div cols), 0). The board has
//    (cols + 1) x (rows + 1) squares; with cols + rows odd (9 x 6) corner 0
//    is the corner whose diagonally outside square (spanning [-square, 0] x
//    [-square, 0]) is black, which fixes the numbering in every view. With
//    cols + rows even the colours are the same after a half turn and no
//    image can tell corner 0 from corner N - 1 (detect.h says what the
//    detector then does).
//  - kCharuco: OpenCV contrib's CharucoBoard(squares_x, squares_y, square,
//    marker, dictionary); its (squares_x - 1) (squares_y - 1) chessboard
//    corners, id k at CharucoBoard::chessboardCorners[k] (computed here in
//    double: ((k mod (squares_x - 1)) + 1) square, ((k div (squares_x - 1)) + 1) square, 0).
//    Any subset of the corners may be seen (partial views).
//  - kCircleGrid: `cols` x `rows` circle centres, OpenCV's symmetric grid
//    (findCirclesGrid, CALIB_CB_SYMMETRIC_GRID): point k at
//    (square (k mod cols), square (k div cols), 0), `square` the centre
//    distance. Symmetric under a half turn (and a quarter turn when
//    cols == rows): the numbering is decided from the image (detect.h).
//  - kAsymmetricCircleGrid: OpenCV's asymmetric grid (CALIB_CB_ASYMMETRIC_GRID,
//    patternSize (cols, rows)): point k = i cols + j (row i, column j) at
//    ((2 j + i mod 2) square, i square, 0): `square` is OpenCV's
//    squareSize, half the centre distance within a row. With rows odd (4 x
//    11) the layout fixes the numbering; with rows even it is symmetric
//    under a half turn.
#ifndef AXZB_IMAGES_TARGET_H_
#define AXZB_IMAGES_TARGET_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace axzb {

enum class TargetType { kChessboard, kCharuco, kCircleGrid, kAsymmetricCircleGrid };

// "chessboard", "charuco", "circles", "acircles" (the manifest's `type`).
const char* TargetTypeToString(TargetType type);
std::optional<TargetType> StringToTargetType(const std::string& name);

struct Target {
  TargetType type = TargetType::kChessboard;
  // Chessboard: inner corners per row (cols) and per column (rows). Circle
  // grids: circles per row and rows. Unused for ChArUco.
  int cols = 0;
  int rows = 0;
  // Chessboard and ChArUco: the side of a square; circle grids: see above.
  double square = 0.0;
  // ChArUco only: squares per row and per column, the side of a marker
  // (< square) and OpenCV's predefined dictionary name ("DICT_6X6_250").
  int squares_x = 0;
  int squares_y = 0;
  double marker = 0.0;
  std::string dictionary = "DICT_6X6_250";

  // Positive sizes, at least 2 x 2 points (3 x 3 squares for ChArUco), a
  // marker smaller than a square, a known dictionary with enough markers
  // for the board.
  bool IsValid(std::string* error) const;
  int NumPoints() const;
  // Every point, indexed by id, in the target frame (z = 0).
  std::vector<Eigen::Vector3d> Points() const;
  // A one-line description: "chessboard 6 x 5, square 12.65".
  std::string Describe() const;
};

// The OpenCV predefined dictionary id of `name` ("DICT_4X4_50" ...
// "DICT_APRILTAG_36h11"); nullopt when unknown.
std::optional<int> ArucoDictionaryId(const std::string& name);
// The inverse: the name of OpenCV's predefined dictionary `id`
// (cv::aruco::PREDEFINED_DICTIONARY_NAME, 0 = DICT_4X4_50 ... 20 =
// DICT_APRILTAG_36h11); nullopt when unknown.
std::optional<std::string> ArucoDictionaryName(int id);

}  // namespace axzb

#endif  // AXZB_IMAGES_TARGET_H_
