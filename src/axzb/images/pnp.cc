#include "axzb/images/pnp.h"

#include <cmath>
#include <vector>

#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "axzb/core/so3.h"
#include "axzb/images/internal/cores.h"
#include "axzb/images/internal/correspondences.h"
#include "axzb/images/internal/opencv_util.h"

namespace axzb {
namespace {

// Second over first singular value of the centred target points: 0 when
// they lie on one line.
double Spread(const std::vector<cv::Point3d>& object) {
  Eigen::MatrixXd centred(object.size(), 3);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const cv::Point3d& p : object) mean += Eigen::Vector3d(p.x, p.y, p.z);
  mean /= static_cast<double>(object.size());
  for (size_t k = 0; k < object.size(); ++k) {
    centred.row(k) = (Eigen::Vector3d(object[k].x, object[k].y, object[k].z) - mean).transpose();
  }
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
  return s(0) > 0.0 ? s(1) / s(0) : 0.0;
}

}  // namespace

PnPResult EstimateCameraFromTarget(const Target& target, const TargetObservation& observation,
                                   const CameraModel& camera) {
  std::string error;
  if (!target.IsValid(&error)) return Failure(Status::kInvalidInput, error);
  if (!camera.IsValid(&error)) return Failure(Status::kInvalidInput, error);
  const Check check =
      internal::CheckObservation(target, observation, kPnPMinPoints, "observation");
  if (!check.ok()) return Failure(check.status, check.message);
  return internal::PnPCore(target.Points(), observation, camera);
}

PnPResult internal::PnPCore(const std::vector<Eigen::Vector3d>& points,
                            const TargetObservation& observation, const CameraModel& camera) {
  if (static_cast<int>(observation.size()) < kPnPMinPoints) {
    return Failure(Status::kTooFewPairs, "observation: " + std::to_string(observation.size()) +
                                             " points, at least " + std::to_string(kPnPMinPoints) +
                                             " needed");
  }
  const internal::Correspondences c = internal::MakeCorrespondences(points, observation);
  if (Spread(c.object) < 1e-9) {
    return Failure(Status::kDegenerate,
                   "observation: the observed points lie on one line; the pose is not determined");
  }
  std::vector<Eigen::Vector3d> observed;
  observed.reserve(observation.size());
  for (int id : observation.ids) observed.push_back(points[id]);

  cv::Mat K;
  cv::eigen2cv(camera.K, K);
  const cv::Mat dist(camera.dist, true);
  // Step 1: both IPPE poses.
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    cv::solvePnPGeneric(c.object, c.image, K, dist, rvecs, tvecs, false, cv::SOLVEPNP_IPPE);
  } catch (const cv::Exception& e) {
    return Failure(Status::kNoConvergence,
                   "observation: cv::solvePnPGeneric failed: " + internal::OpenCvMessage(e));
  }

  std::vector<double> rms_of;
  std::vector<Rigid3> pose_of;
  for (size_t s = 0; s < rvecs.size(); ++s) {
    cv::Mat rvec = rvecs[s].clone(), tvec = tvecs[s].clone();
    // Step 2: Levenberg-Marquardt on the reprojection error.
    try {
      cv::solvePnPRefineLM(c.object, c.image, K, dist, rvec, tvec);
    } catch (const cv::Exception&) {
      continue;  // the unrefined IPPE pose would not be a least-squares pose either
    }
    const Rigid3 pose = internal::RigidFromRodrigues(rvec, tvec);
    if (!pose.rotation.allFinite() || !pose.translation.allFinite()) continue;
    // Step 3: in front of the camera, lowest RMS.
    bool in_front = true;
    for (const Eigen::Vector3d& p : observed) in_front = in_front && (pose * p).z() > 0.0;
    if (!in_front) continue;
    const std::vector<Eigen::Vector2d> u = ProjectPoints(camera, pose, observed);
    double sum = 0.0;
    for (size_t k = 0; k < u.size(); ++k) sum += (u[k] - observation.pixels[k]).squaredNorm();
    const double rms = std::sqrt(sum / static_cast<double>(u.size()));
    if (!std::isfinite(rms)) continue;
    rms_of.push_back(rms);
    pose_of.push_back(pose);
  }
  if (pose_of.empty()) {
    return Failure(Status::kDegenerate,
                   "observation: no pose puts every observed point in front of the camera");
  }
  size_t chosen = 0;
  for (size_t s = 1; s < pose_of.size(); ++s) {
    if (rms_of[s] < rms_of[chosen]) chosen = s;
  }
  PnPResult best;
  best.MarkOk();
  best.camera_from_target = pose_of[chosen];
  best.rms_px = rms_of[chosen];
  for (size_t s = 0; s < pose_of.size(); ++s) {
    if (s != chosen) best.alternative_rms_px = std::min(best.alternative_rms_px, rms_of[s]);
  }
  return best;
}

}  // namespace axzb
