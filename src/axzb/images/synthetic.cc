#include "axzb/images/synthetic.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"

namespace axzb {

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
  const std::vector<Eigen::Vector3d> points = s.target.Points();
  Rng noise(DeriveSeed(o.noise_seed, 1));
  for (const Rigid3& T : SampleViews(s.target, s.camera, o.stations, o.seed, o.views)) {
    const std::vector<Eigen::Vector2d> pixels = ProjectPoints(s.camera, T, points);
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
    char name[32];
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
