#include "axzb/images/target.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include <opencv2/aruco/dictionary.hpp>

namespace axzb {
namespace {

constexpr std::pair<const char*, int> kDictionaries[] = {
    {"DICT_4X4_50", cv::aruco::DICT_4X4_50},
    {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
    {"DICT_4X4_250", cv::aruco::DICT_4X4_250},
    {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
    {"DICT_5X5_50", cv::aruco::DICT_5X5_50},
    {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
    {"DICT_5X5_250", cv::aruco::DICT_5X5_250},
    {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
    {"DICT_6X6_50", cv::aruco::DICT_6X6_50},
    {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
    {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
    {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
    {"DICT_7X7_50", cv::aruco::DICT_7X7_50},
    {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
    {"DICT_7X7_250", cv::aruco::DICT_7X7_250},
    {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
    {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
    {"DICT_APRILTAG_16h5", cv::aruco::DICT_APRILTAG_16h5},
    {"DICT_APRILTAG_25h9", cv::aruco::DICT_APRILTAG_25h9},
    {"DICT_APRILTAG_36h10", cv::aruco::DICT_APRILTAG_36h10},
    {"DICT_APRILTAG_36h11", cv::aruco::DICT_APRILTAG_36h11},
};

constexpr std::pair<TargetType, const char*> kTypeNames[] = {
    {TargetType::kChessboard, "chessboard"},
    {TargetType::kCharuco, "charuco"},
    {TargetType::kCircleGrid, "circles"},
    {TargetType::kAsymmetricCircleGrid, "acircles"},
};

std::string FormatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", v);
  return buffer;
}

}  // namespace

const char* TargetTypeToString(TargetType type) {
  for (const auto& [t, name] : kTypeNames) {
    if (t == type) return name;
  }
  return "";
}

std::optional<TargetType> StringToTargetType(const std::string& name) {
  for (const auto& [t, n] : kTypeNames) {
    if (name == n) return t;
  }
  return std::nullopt;
}

std::optional<int> ArucoDictionaryId(const std::string& name) {
  for (const auto& [n, id] : kDictionaries) {
    if (name == n) return id;
  }
  return std::nullopt;
}

std::optional<std::string> ArucoDictionaryName(int id) {
  for (const auto& [n, i] : kDictionaries) {
    if (id == i) return std::string(n);
  }
  return std::nullopt;
}

bool Target::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& m) {
    *error = "target: " + m;
    return false;
  };
  if (!(std::isfinite(square) && square > 0.0)) return fail("square must be a finite number > 0");
  if (type == TargetType::kCharuco) {
    if (squares_x < 3 || squares_y < 3) return fail("charuco needs squares_x and squares_y >= 3");
    if (!(std::isfinite(marker) && marker > 0.0 && marker < square)) {
      return fail("charuco marker must be > 0 and smaller than the square");
    }
    const std::optional<int> id = ArucoDictionaryId(dictionary);
    if (!id) return fail("unknown ArUco dictionary '" + dictionary + "' (OpenCV's names, e.g. DICT_6X6_250)");
    const int markers = squares_x * squares_y / 2;
    const int available = cv::aruco::getPredefinedDictionary(*id)->bytesList.rows;
    if (markers > available) {
      return fail("a " + std::to_string(squares_x) + " x " + std::to_string(squares_y) +
                  " charuco board needs " + std::to_string(markers) + " markers; " + dictionary +
                  " has " + std::to_string(available));
    }
    return true;
  }
  if (cols < 2 || rows < 2) return fail("cols and rows must be >= 2");
  if (type == TargetType::kChessboard && cols == rows) {
    // OpenCV cannot tell the orientation of a square chessboard.
    return fail("a chessboard with as many inner corners per row as per column is ambiguous "
                "under rotation; use cols != rows");
  }
  return true;
}

int Target::NumPoints() const {
  if (type == TargetType::kCharuco) return (squares_x - 1) * (squares_y - 1);
  return cols * rows;
}

std::vector<Eigen::Vector3d> Target::Points() const {
  std::vector<Eigen::Vector3d> points;
  points.reserve(NumPoints());
  switch (type) {
    case TargetType::kChessboard:
    case TargetType::kCircleGrid:
      for (int k = 0; k < cols * rows; ++k) {
        points.emplace_back(square * (k % cols), square * (k / cols), 0.0);
      }
      break;
    case TargetType::kAsymmetricCircleGrid:
      for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) {
          points.emplace_back((2 * j + i % 2) * square, i * square, 0.0);
        }
      }
      break;
    case TargetType::kCharuco:
      for (int y = 0; y < squares_y - 1; ++y) {
        for (int x = 0; x < squares_x - 1; ++x) {
          points.emplace_back((x + 1) * square, (y + 1) * square, 0.0);
        }
      }
      break;
  }
  return points;
}

std::string Target::Describe() const {
  if (type == TargetType::kCharuco) {
    return "charuco " + std::to_string(squares_x) + " x " + std::to_string(squares_y) +
           " squares, square " + FormatNumber(square) + ", marker " + FormatNumber(marker) + ", " + dictionary;
  }
  return std::string(TargetTypeToString(type)) + " " + std::to_string(cols) + " x " +
         std::to_string(rows) + ", " + (type == TargetType::kChessboard ? "square " : "spacing ") +
         FormatNumber(square);
}

}  // namespace axzb
