#include "axzb/images/synthetic.h"

#include <cmath>

#include <Eigen/Geometry>

#include "axzb/core/so3.h"

namespace axzb {
namespace {

Eigen::Vector3d RandomUnit(Rng& rng) {
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  } while (v.norm() < 1e-6);
  return v.normalized();
}

// One view of the board (camera_from_target), per the header.
Rigid3 DrawView(const SyntheticImagesOptions& o, const Eigen::Vector3d& centre, Rng& rng) {
  const double azimuth = rng.Uniform(-kPi, kPi);
  const double tilt = o.max_tilt_deg * kRadPerDeg * std::sqrt(rng.Uniform());
  const Eigen::Vector3d axis(std::cos(azimuth), std::sin(azimuth), 0.0);
  const Eigen::Vector3d back = ExpSO3(tilt * axis) * Eigen::Vector3d(0, 0, -1);  // to the camera
  const Eigen::Vector3d aim =
      centre + o.distance * Eigen::Vector3d(rng.Uniform(-0.3, 0.3), rng.Uniform(-0.22, 0.22), 0.0);
  const Eigen::Vector3d position = aim + o.distance * rng.Uniform(0.8, 1.2) * back;
  const Eigen::Vector3d z = -back;
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
  x = ExpSO3(rng.Uniform(-kPi / 3, kPi / 3) * z) * x.normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d target_from_camera_rotation;
  target_from_camera_rotation << x, y, z;
  return Rigid3(target_from_camera_rotation, position).Inverse();
}

}  // namespace

SyntheticImages MakeSyntheticImages(const SyntheticImagesOptions& o) {
  SyntheticImages s;
  s.setup = o.setup;
  s.target.type = TargetType::kChessboard;
  s.target.cols = o.cols;
  s.target.rows = o.rows;
  s.target.square = o.square;
  s.camera.K << 600.0, 0.0, 322.5, 0.0, 603.0, 237.8, 0.0, 0.0, 1.0;
  s.camera.width = 640;
  s.camera.height = 480;
  if (o.distortion) s.camera.dist = {-0.15, 0.09, 7e-4, -4e-4, -0.02};
  if (o.setup == CameraSetup::kEyeInHand) {
    s.X = Rigid3(ExpSO3(Eigen::Vector3d(0.2, -0.1, 1.2)), Eigen::Vector3d(40, -25, 90));     // camera_from_flange
    s.Z = Rigid3(ExpSO3(Eigen::Vector3d(2.5, 0.3, -0.4)), Eigen::Vector3d(-300, 150, 600));  // target_from_base
  } else {
    s.X = Rigid3(ExpSO3(Eigen::Vector3d(0.1, 0.2, -0.5)), Eigen::Vector3d(10, -60, 120));    // target_from_flange
    s.Z = Rigid3(ExpSO3(Eigen::Vector3d(-1.9, 0.5, 0.3)), Eigen::Vector3d(200, -100, 1200)); // camera_from_base
  }
  const std::vector<Eigen::Vector3d> points = s.target.Points();
  const Eigen::Vector3d centre(o.square * (o.cols - 1) / 2.0, o.square * (o.rows - 1) / 2.0, 0.0);
  Rng views(DeriveSeed(o.seed, 0)), noise(DeriveSeed(o.noise_seed, 1));
  const double margin = 10.0;
  for (int i = 0; i < o.stations; ++i) {
    Rigid3 T;
    std::vector<Eigen::Vector2d> pixels;
    for (int attempt = 0;; ++attempt) {
      T = DrawView(o, centre, views);
      pixels = ProjectPoints(s.camera, T, points);
      bool inside = true;
      for (size_t k = 0; k < points.size(); ++k) {
        const Eigen::Vector2d& u = pixels[k];
        inside = inside && (T * points[k]).z() > 0.0 && u.x() >= margin &&
                 u.x() <= s.camera.width - 1 - margin && u.y() >= margin &&
                 u.y() <= s.camera.height - 1 - margin;
      }
      if (inside || attempt > 10000) break;
    }
    StationObservation station;
    station.base_from_flange = o.setup == CameraSetup::kEyeInHand
                                   ? s.Z.Inverse() * T.Inverse() * s.X
                                   : s.Z.Inverse() * T * s.X;
    for (size_t k = 0; k < points.size(); ++k) {
      station.observation.ids.push_back(static_cast<int>(k));
      station.observation.pixels.push_back(
          pixels[k] + o.pixel_sigma * Eigen::Vector2d(noise.Gaussian(), noise.Gaussian()));
    }
    s.stations.push_back(station);
    s.camera_from_target.push_back(T);
  }
  return s;
}

Rigid3 PerturbPose(const Rigid3& pose, double rotation_rad, double translation, Rng& rng) {
  return Rigid3(pose.rotation * ExpSO3(rotation_rad * RandomUnit(rng)),
                pose.translation + translation * RandomUnit(rng));
}

}  // namespace axzb
