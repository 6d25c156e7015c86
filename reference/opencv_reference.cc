#include "reference/opencv_reference.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace axzb::reference {

struct OpenCvProblem::Impl {
  std::vector<cv::Mat> R_world2cam, t_world2cam, R_base2gripper, t_base2gripper;
};

namespace {

cv::Mat ToMat(const Eigen::Matrix3d& m) {
  cv::Mat out(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.at<double>(r, c) = m(r, c);
  return out;
}

cv::Mat ToMat(const Eigen::Vector3d& v) {
  cv::Mat out(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) out.at<double>(r, 0) = v(r);
  return out;
}

Rigid3 FromMats(const cv::Mat& R, const cv::Mat& t) {
  Rigid3 out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.rotation(r, c) = R.at<double>(r, c);
    out.translation(r) = t.at<double>(r, 0);
  }
  return out;
}

}  // namespace

OpenCvProblem::OpenCvProblem(const std::vector<PosePair>& pairs) : impl_(new Impl) {
  for (const PosePair& pair : pairs) {
    impl_->R_world2cam.push_back(ToMat(pair.A.rotation));
    impl_->t_world2cam.push_back(ToMat(pair.A.translation));
    impl_->R_base2gripper.push_back(ToMat(pair.B.rotation));
    impl_->t_base2gripper.push_back(ToMat(pair.B.translation));
  }
}

OpenCvProblem::~OpenCvProblem() { delete impl_; }

OpenCvResult OpenCvProblem::Solve(OpenCvMethod method) const {
  cv::Mat R_base2world, t_base2world, R_gripper2cam, t_gripper2cam;
  cv::calibrateRobotWorldHandEye(
      impl_->R_world2cam, impl_->t_world2cam, impl_->R_base2gripper, impl_->t_base2gripper,
      R_base2world, t_base2world, R_gripper2cam, t_gripper2cam,
      method == OpenCvMethod::kShah ? cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH
                                    : cv::CALIB_ROBOT_WORLD_HAND_EYE_LI);
  OpenCvResult result;
  result.X = FromMats(R_base2world, t_base2world);
  result.Z = FromMats(R_gripper2cam, t_gripper2cam);
  return result;
}

OpenCvResult SolveWithOpenCv(const std::vector<PosePair>& pairs, OpenCvMethod method) {
  return OpenCvProblem(pairs).Solve(method);
}

}  // namespace axzb::reference
