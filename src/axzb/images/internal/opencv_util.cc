#include "axzb/images/internal/opencv_util.h"

#include <limits>

#include <opencv2/calib3d.hpp>

#include "axzb/core/so3.h"

namespace axzb::internal {

Rigid3 RigidFromRodrigues(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r, t;
  rvec.convertTo(r, CV_64F);
  tvec.convertTo(t, CV_64F);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Rigid3 pose(Eigen::Matrix3d::Constant(nan), Eigen::Vector3d::Constant(nan));
  if (r.total() != 3 || t.total() != 3 || !cv::checkRange(r) || !cv::checkRange(t)) return pose;
  cv::Matx33d R;
  cv::Rodrigues(r.reshape(1, 3), R);
  Eigen::Matrix3d rotation;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rotation(i, j) = R(i, j);
  }
  pose.rotation = ProjectToSO3(rotation);
  pose.translation = Eigen::Vector3d(t.at<double>(0), t.at<double>(1), t.at<double>(2));
  return pose;
}

std::string OpenCvMessage(const cv::Exception& e) {
  std::string m = e.err.empty() ? std::string(e.what()) : e.err;
  for (char& c : m) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  return m;
}

}  // namespace axzb::internal
