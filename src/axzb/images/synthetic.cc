#include "axzb/images/synthetic.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"

namespace axzb {
namespace {

// Every point in front of the camera and inside the image with the margin.
bool InView(const CameraModel& camera, const Rigid3& view, const std::vector<Eigen::Vector3d>& points,
            double margin) {
  const std::vector<Eigen::Vector2d> pixels = ProjectPoints(camera, view, points);
  for (size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector2d& p = pixels[k];
    if (!((view * points[k]).z() > 0.0 && p.allFinite() && p.x() >= margin && p.y() >= margin &&
          p.x() <= camera.width - 1.0 - margin && p.y() <= camera.height - 1.0 - margin)) {
      return false;
    }
  }
  return true;
}

// A view of the given rotation camera_from_target: the target's size in the
// image and its place as SampleViews draws them, the printed face towards
// the camera (its normal within 75 degrees of the line of sight).
std::optional<Rigid3> ViewWithRotation(const Target& target, const CameraModel& camera,
                                       const Eigen::Matrix3d& rotation,
                                       const ViewSamplingOptions& options, Rng& rng) {
  const std::vector<Eigen::Vector3d> points = target.Points();
  Eigen::Vector3d lo = points[0], hi = points[0], centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    centre += p / static_cast<double>(points.size());
  }
  const double fx = camera.K(0, 0), fy = camera.K(1, 1);
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    const double fill = rng.Uniform(options.min_fill, options.max_fill);
    const double distance = std::max(fx * (hi.x() - lo.x()) / (fill * camera.width),
                                     fy * (hi.y() - lo.y()) / (fill * camera.height));
    const double shift_u = rng.Uniform(-0.5, 0.5) * (1.0 - fill) * camera.width;
    const double shift_v = rng.Uniform(-0.5, 0.5) * (1.0 - fill) * camera.height;
    const Eigen::Vector3d c = distance * Eigen::Vector3d(shift_u / fx, shift_v / fy, 1.0);
    const Rigid3 view(rotation, c - rotation * centre);
    if (c.normalized().dot(rotation.col(2)) < std::cos(75.0 * kRadPerDeg)) continue;
    if (InView(camera, view, points, options.margin_px)) return view;
  }
  return std::nullopt;
}

// The views of the stations under `motion` (header); fewer when the views
// run out.
std::vector<Rigid3> StationViews(const SyntheticImagesOptions& o, const Target& target,
                                 const CameraModel& camera, int count) {
  std::vector<Rigid3> views = SampleViews(target, camera, count, o.seed, o.views);
  const SyntheticMotion& m = o.motion;
  if (!m.parallel_axes && m.shared_stations <= 0) return views;
  if (views.empty()) return views;
  Rng rng(DeriveSeed(o.seed, 11));
  if (m.parallel_axes) {
    // Eye-in-hand, R_Bi^T R_Bj = R_X^T R_Ti R_Tj^T R_X: the views turn about
    // an axis of the camera frame; eye-to-hand, R_X^T R_Ti^T R_Tj R_X: of the
    // target frame.
    const Eigen::Vector3d axis = UniformUnitVector(rng);
    const Eigen::Matrix3d R0 = views[0].rotation;
    std::vector<Rigid3> turned;
    for (size_t i = 0; i < views.size(); ++i) {
      for (int attempt = 0; attempt < 20; ++attempt) {
        const double angle = rng.Uniform(-m.parallel_range_deg, m.parallel_range_deg) * kRadPerDeg;
        const Eigen::Matrix3d turn = ExpSO3(angle * axis);
        const Eigen::Matrix3d R = o.setup == CameraSetup::kEyeInHand ? Eigen::Matrix3d(turn * R0)
                                                                     : Eigen::Matrix3d(R0 * turn);
        const std::optional<Rigid3> v = ViewWithRotation(target, camera, R, o.views, rng);
        if (v) {
          turned.push_back(*v);
          break;
        }
      }
    }
    views = turned;
  }
  const int shared = std::min<int>(m.shared_stations, static_cast<int>(views.size()));
  const int groups = std::max(1, std::min(m.shared_orientations, shared));
  for (int k = groups; k < shared; ++k) {
    const std::optional<Rigid3> v =
        ViewWithRotation(target, camera, views[k % groups].rotation, o.views, rng);
    if (v) views[k] = *v;
  }
  return views;
}

}  // namespace

Target SyntheticImagesOptions::DefaultTarget() {
  Target t;
  t.type = TargetType::kChessboard;
  t.cols = 6;
  t.rows = 4;
  t.square = 20.0;
  return t;
}

ViewSamplingOptions SyntheticImagesOptions::DefaultViews() {
  ViewSamplingOptions v;
  v.max_tilt_deg = 35.0;
  v.max_roll_deg = 60.0;
  v.min_fill = 0.5;
  v.max_fill = 0.9;
  return v;
}

SyntheticImages MakeSyntheticImages(const SyntheticImagesOptions& o) {
  SyntheticImages s;
  s.setup = o.setup;
  s.target = o.target;
  if (o.camera) {
    s.camera = *o.camera;
  } else {
    s.camera.K << 600.0, 0.0, 322.5, 0.0, 603.0, 237.8, 0.0, 0.0, 1.0;
    s.camera.width = 640;
    s.camera.height = 480;
    if (o.distortion) s.camera.dist = {-0.15, 0.09, 7e-4, -4e-4, -0.02};
  }
  if (o.setup == CameraSetup::kEyeInHand) {
    s.X = Rigid3(ExpSO3(Eigen::Vector3d(0.2, -0.1, 1.2)), Eigen::Vector3d(40, -25, 90));     // camera_from_flange
    s.Z = Rigid3(ExpSO3(Eigen::Vector3d(2.5, 0.3, -0.4)), Eigen::Vector3d(-300, 150, 600));  // target_from_base
  } else {
    s.X = Rigid3(ExpSO3(Eigen::Vector3d(0.1, 0.2, -0.5)), Eigen::Vector3d(10, -60, 120));    // target_from_flange
    s.Z = Rigid3(ExpSO3(Eigen::Vector3d(-1.9, 0.5, 0.3)), Eigen::Vector3d(200, -100, 1200)); // camera_from_base
  }
  if (o.X) s.X = *o.X;
  if (o.Z) s.Z = *o.Z;
  std::string error;
  if (o.robot && !o.robot->errors.IsValid(&error)) return s;
  const bool eye_in_hand = o.setup == CameraSetup::kEyeInHand;
  // The flange's pose in the frame Z leaves: the target's (eye-in-hand,
  // inv(T) X) or the camera's (eye-to-hand, T X); B = inv(Z) that.
  const auto flange_in_z_frame = [&](const Rigid3& T) {
    return eye_in_hand ? T.Inverse() * s.X : T * s.X;
  };
  // Views the robot may not reach are dropped: draw more.
  std::vector<Rigid3> views = StationViews(o, s.target, s.camera, o.robot ? 3 * o.stations : o.stations);
  std::vector<Eigen::VectorXd> joints;
  std::vector<Rigid3> reported;
  if (o.robot) {
    // Z puts the flange positions' centroid at the workspace centre: the
    // target on a table facing up (eye-in-hand), the camera looking down at
    // 45 degrees towards the base (eye-to-hand).
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Rigid3& T : views) mean += flange_in_z_frame(T).translation / static_cast<double>(views.size());
    Eigen::Matrix3d R;
    if (eye_in_hand) {
      R = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
    } else {
      const Eigen::Vector3d z = Eigen::Vector3d(-1.0, 0.0, -1.0).normalized(), x = Eigen::Vector3d::UnitY();
      R << x, z.cross(x), z;
    }
    const Rigid3 base_from_z_frame(R, o.robot->workspace_centre - R * mean);
    s.Z = base_from_z_frame.Inverse();
    const Robot truth = PerturbRobot(o.robot->robot, o.robot->errors);
    Rng ik(DeriveSeed(o.seed, 12));
    Rng pose_noise(DeriveSeed(o.robot->errors.seed, 1));
    std::vector<Rigid3> reachable;
    std::optional<Eigen::VectorXd> previous;
    for (const Rigid3& T : views) {
      if (static_cast<int>(reachable.size()) == o.stations) break;
      const std::optional<Eigen::VectorXd> q =
          InverseKinematics(truth, base_from_z_frame * flange_in_z_frame(T), previous, ik);
      if (!q) continue;
      previous = q;
      reachable.push_back(T);
      joints.push_back(*q);
      reported.push_back(AddPoseNoise(ForwardKinematics(o.robot->robot, *q), o.robot->errors, pose_noise));
    }
    views = reachable;
  }
  const std::vector<Eigen::Vector3d> points = s.target.Points();
  Rng noise(DeriveSeed(o.noise_seed, 1));
  for (size_t i = 0; i < views.size(); ++i) {
    const Rigid3& T = views[i];
    const std::vector<Eigen::Vector2d> pixels = ProjectPoints(s.camera, T, points);
    StationObservation station;
    const Rigid3 true_pose = s.Z.Inverse() * flange_in_z_frame(T);
    station.base_from_flange = o.robot ? reported[i] : true_pose;
    s.true_base_from_flange.push_back(true_pose);
    for (size_t k = 0; k < points.size(); ++k) {
      station.observation.ids.push_back(static_cast<int>(k));
      station.observation.pixels.push_back(
          pixels[k] + o.pixel_sigma * Eigen::Vector2d(noise.Gaussian(), noise.Gaussian()));
    }
    s.stations.push_back(station);
    s.camera_from_target.push_back(T);
  }
  s.joints = joints;
  return s;
}

StatusOr<std::vector<cv::Mat>> RenderSyntheticImages(const SyntheticImages& data,
                                                     const RenderOptions& options) {
  const CameraRays rays = ComputeCameraRays(data.camera);
  std::vector<cv::Mat> images;
  for (size_t i = 0; i < data.camera_from_target.size(); ++i) {
    RenderOptions o = options;
    o.seed = DeriveSeed(options.seed, i);
    const StatusOr<RenderedTarget> r = RenderTarget(rays, data.target, data.camera_from_target[i], o);
    if (!r.ok()) return r.check;
    images.push_back(r.value.image);
  }
  return images;
}

ImageDataset SyntheticDataset(const SyntheticImages& data, bool with_camera) {
  ImageDataset d;
  d.setup = data.setup;
  d.target = data.target;
  if (with_camera) d.camera = data.camera;
  for (size_t i = 0; i < data.stations.size(); ++i) {
    char name[48];
    std::snprintf(name, sizeof(name), "synthetic/%03zu.png", i);
    d.stations.push_back({name, "", data.stations[i].base_from_flange});
  }
  return d;
}

Rigid3 PerturbPose(const Rigid3& pose, double rotation_rad, double translation, Rng& rng) {
  return Rigid3(pose.rotation * ExpSO3(rotation_rad * UniformUnitVector(rng)),
                pose.translation + translation * UniformUnitVector(rng));
}

}  // namespace axzb
