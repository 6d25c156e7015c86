// Synthetic views of a target for the images layer's tests: the shared view
// sampler (render.h), pixels by the camera model (camera.h ProjectPoints),
// seeded Gaussian pixel noise. No images.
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
#include "axzb/images/render.h"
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

// `n` views (render.h SampleViews: every point in front and inside the
// image) with tilts of 10 to 45 degrees, all azimuths, rolls up to 30
// degrees; pixels by the camera model with pixel noise of `noise_px` per
// axis.
inline std::vector<SyntheticView> SyntheticViews(const Target& target, const CameraModel& camera,
                                                 int n, double noise_px, uint64_t seed) {
  ViewSamplingOptions options;
  options.min_tilt_deg = 10.0;
  options.max_tilt_deg = 45.0;
  options.max_roll_deg = 30.0;
  Rng rng(DeriveSeed(seed, 1));
  const std::vector<Eigen::Vector3d> points = target.Points();
  std::vector<SyntheticView> views;
  for (const Rigid3& T : SampleViews(target, camera, n, seed, options)) {
    SyntheticView view;
    view.camera_from_target = T;
    const std::vector<Eigen::Vector2d> u = ProjectPoints(camera, T, points);
    for (size_t k = 0; k < u.size(); ++k) {
      view.observation.ids.push_back(static_cast<int>(k));
      view.observation.pixels.push_back(u[k] + noise_px * Eigen::Vector2d(rng.Gaussian(), rng.Gaussian()));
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
