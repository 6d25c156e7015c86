// Synthetic views of a target for the images layer's tests: poses around
// the target, pixels by the camera model (camera.h ProjectPoints), seeded
// Gaussian pixel noise. No images.
#ifndef AXZB_TESTS_SYNTHETIC_VIEWS_H_
#define AXZB_TESTS_SYNTHETIC_VIEWS_H_

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "axzb/core/random.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/so3.h"
#include "axzb/images/camera.h"
#include "axzb/images/observation.h"
#include "axzb/images/target.h"

namespace axzb::testing {

struct SyntheticView {
  Rigid3 camera_from_target;  // the truth
  TargetObservation observation;
};

// A test camera: 640 x 480, fx 800, fy 790, (cx, cy) off centre, some
// distortion (k1 k2 p1 p2 k3).
inline CameraModel TestCamera() {
  CameraModel c;
  c.K << 800.0, 0.0, 322.5, 0.0, 790.0, 236.0, 0.0, 0.0, 1.0;
  c.dist = {-0.12, 0.08, 0.001, -0.0015, 0.0};
  c.width = 640;
  c.height = 480;
  return c;
}

// The pose of a camera at `distance` from the target's centre, seen at
// `tilt` (radians, from the plane's normal) in azimuth `azimuth`, rolled by
// `roll` about its optical axis, looking at the centre shifted by `aim`.
inline Rigid3 CameraLookingAt(const Target& target, double distance, double tilt, double azimuth,
                              double roll, const Eigen::Vector3d& aim = Eigen::Vector3d::Zero()) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  const std::vector<Eigen::Vector3d> points = target.Points();
  for (const Eigen::Vector3d& p : points) centre += p;
  centre /= static_cast<double>(points.size());
  centre += aim;
  const Eigen::Vector3d direction(std::sin(tilt) * std::cos(azimuth),
                                  std::sin(tilt) * std::sin(azimuth), -std::cos(tilt));
  const Eigen::Vector3d position = centre + distance * direction;  // target frame
  const Eigen::Vector3d z = (centre - position).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY()).normalized();
  const Eigen::Vector3d y0 = z.cross(x);
  const Eigen::Vector3d xr = std::cos(roll) * x + std::sin(roll) * y0;
  const Eigen::Vector3d yr = z.cross(xr);
  Eigen::Matrix3d target_from_camera_rotation;
  target_from_camera_rotation << xr, yr, z;
  return Rigid3(target_from_camera_rotation, position).Inverse();
}

// `n` views with tilts of 10 to 45 degrees, all azimuths and rolls up to 30
// degrees, at `distance`; every point inside the image; pixel noise of
// `noise_px` per axis.
inline std::vector<SyntheticView> SyntheticViews(const Target& target, const CameraModel& camera,
                                                 int n, double distance, double noise_px,
                                                 uint64_t seed) {
  Rng rng(seed);
  const std::vector<Eigen::Vector3d> points = target.Points();
  std::vector<SyntheticView> views;
  while (static_cast<int>(views.size()) < n) {
    const double tilt = rng.Uniform(10.0, 45.0) * kRadPerDeg;
    const double azimuth = rng.Uniform(0.0, 360.0) * kRadPerDeg;
    const double roll = rng.Uniform(-30.0, 30.0) * kRadPerDeg;
    const Eigen::Vector3d aim(rng.Uniform(-0.1, 0.1) * distance,
                              rng.Uniform(-0.1, 0.1) * distance, 0.0);
    SyntheticView view;
    view.camera_from_target = CameraLookingAt(target, distance, tilt, azimuth, roll, aim);
    const std::vector<Eigen::Vector2d> u = ProjectPoints(camera, view.camera_from_target, points);
    bool inside = true;
    for (const Eigen::Vector2d& p : u) {
      inside = inside && p.x() > 5 && p.y() > 5 && p.x() < camera.width - 5 &&
               p.y() < camera.height - 5;
    }
    if (!inside) continue;
    for (size_t k = 0; k < u.size(); ++k) {
      view.observation.ids.push_back(static_cast<int>(k));
      view.observation.pixels.push_back(
          u[k] + noise_px * Eigen::Vector2d(rng.Gaussian(), rng.Gaussian()));
    }
    views.push_back(view);
  }
  return views;
}

inline std::vector<TargetObservation> Observations(const std::vector<SyntheticView>& views) {
  std::vector<TargetObservation> out;
  for (const SyntheticView& v : views) out.push_back(v.observation);
  return out;
}

}  // namespace axzb::testing

#endif  // AXZB_TESTS_SYNTHETIC_VIEWS_H_
