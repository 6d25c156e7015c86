// The image refinement (images/refine.h) on synthetic observations
// (images/synthetic.h: a chessboard in full view, 0.3 px Gaussian noise per
// axis, a 5-coefficient lens, lengths in mm), started as the pipeline starts
// it: cv::solvePnP per image (SOLVEPNP_ITERATIVE) with the start camera,
// then the pose-level `ml` on those A_i (noise estimated from the
// residuals). The start camera is the truth, or (rows "X, Z, K, dist") one
// 1.5 % off in focal length, 4 px in the principal point and 0.02 in k1 and
// k2, which the refinement then frees. Measures, asserts nothing. Per
// (stations x points, setup, what is refined), over T seeded trials: the
// median and maximum wall time of RefineOnImages alone, the median Ceres
// iterations and rounds; the accuracy against the truth as the RMS over the
// trials of the rotation (deg) and translation (mm) errors of X and Z and of
// the focal length (px), and the mean of e^T C^-1 e (12 for a consistent
// covariance); and the peer: the ratio of the start's (PnP + ml) RMS errors
// to the refinement's, rotation and translation of X and Z pooled (errors
// in units of the refinement's expected error, sqrt of the trace of each
// block of its covariance).
//
//   build/bench/axzb_refine_benchmark [--trials T]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/images/refine.h"
#include "axzb/images/synthetic.h"
#include "axzb/model/metrics.h"
#include "axzb/numerics/statistics.h"
#include "axzb/solvers/ml.h"

namespace {

using namespace axzb;

double Rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

// camera_from_target of one station by cv::solvePnP with `camera`.
Rigid3 PnP(const SyntheticImages& s, const CameraModel& camera, const StationObservation& station) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  const std::vector<Eigen::Vector3d> points = s.target.Points();
  for (size_t k = 0; k < station.observation.size(); ++k) {
    const Eigen::Vector3d& p = points[station.observation.ids[k]];
    object.emplace_back(p.x(), p.y(), p.z());
    image.emplace_back(station.observation.pixels[k].x(), station.observation.pixels[k].y());
  }
  cv::Mat K, rvec, tvec, R;
  cv::eigen2cv(camera.K, K);
  cv::solvePnP(object, image, K, cv::Mat(camera.dist, true), rvec, tvec);
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d R_e;
  Eigen::Vector3d t_e;
  cv::cv2eigen(R, R_e);
  cv::cv2eigen(tvec, t_e);
  return Rigid3(R_e, t_e);
}

// Errors of (X, Z) in units of the expected errors of `u`, pooled.
double NormalizedError(const TruthError& e, const Uncertainty& u) {
  const double a = e.rot_err_x_deg / u.x_rotation_deg(), b = e.trans_err_x / u.x_translation();
  const double c = e.rot_err_z_deg / u.z_rotation_deg(), d = e.trans_err_z / u.z_translation();
  return std::sqrt((a * a + b * b + c * c + d * d) / 4.0);
}

struct Config {
  int stations, cols, rows;
  CameraSetup setup;
  bool intrinsics;
};

}  // namespace

int main(int argc, char** argv) {
  int trials = 7;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--trials") == 0) trials = std::max(1, std::atoi(argv[i + 1]));
  }
  const Config configs[] = {
      {16, 6, 4, CameraSetup::kEyeInHand, false}, {16, 6, 4, CameraSetup::kEyeInHand, true},
      {16, 6, 4, CameraSetup::kEyeToHand, false}, {16, 6, 4, CameraSetup::kEyeToHand, true},
      {88, 6, 5, CameraSetup::kEyeInHand, false}, {88, 6, 5, CameraSetup::kEyeInHand, true},
      {88, 6, 5, CameraSetup::kEyeToHand, false}, {88, 6, 5, CameraSetup::kEyeToHand, true},
  };
  std::printf("image refinement, %d trials each, 0.3 px noise, started from solvePnP + ml\n\n", trials);
  std::printf("| images x points | setup       | refined          | median ms | max ms | iters | rounds "
              "| X rot deg | X mm   | Z rot deg | Z mm   | fx px  | mean NEES | start / refined |\n");
  std::printf("|-----------------|-------------|------------------|-----------|--------|-------|--------"
              "|-----------|--------|-----------|--------|--------|-----------|-----------------|\n");
  for (const Config& c : configs) {
    std::vector<double> ms, iters, rounds, xr, xt, zr, zt, fx;
    std::vector<double> refined_norm, start_norm;
    double nees = 0.0;
    int failures = 0;
    for (int t = 0; t < trials; ++t) {
      SyntheticImagesOptions o;
      o.setup = c.setup;
      o.stations = c.stations;
      o.target.cols = c.cols;
      o.target.rows = c.rows;
      o.seed = 1 + t;
      o.noise_seed = 100 + t;
      const SyntheticImages s = MakeSyntheticImages(o);
      CameraModel camera = s.camera;
      RefineOptions options;
      if (c.intrinsics) {
        options.refine_intrinsics = options.refine_distortion = true;
        camera.K(0, 0) *= 1.015;
        camera.K(1, 1) *= 1.015;
        camera.K(0, 2) += 4.0;
        camera.K(1, 2) -= 4.0;
        camera.dist[0] += 0.02;
        camera.dist[1] -= 0.02;
      }
      Problem problem;
      for (const StationObservation& st : s.stations) {
        problem.pairs.push_back({PoseA(s.setup, PnP(s, camera, st)), st.base_from_flange});
      }
      const Solution<MlSummary> start = SolveMl(problem);
      if (!start.ok()) {
        ++failures;
        std::fprintf(stderr, "start failure: %s\n", start.message.c_str());
        continue;
      }
      const Rigid3 X0 = start.X, Z0 = start.Z;
      const RefineResult r = RefineOnImages(s.setup, s.target, camera, s.stations, X0, Z0, options);
      if (!r.ok()) {
        ++failures;
        std::fprintf(stderr, "failure: %s\n", r.message.c_str());
        continue;
      }
      ms.push_back(1e3 * r.seconds);
      iters.push_back(r.iterations);
      rounds.push_back(r.rounds);
      const TruthError e = CompareToTruth(r.X, r.Z, s.X, s.Z);
      xr.push_back(e.rot_err_x_deg);
      xt.push_back(e.trans_err_x);
      zr.push_back(e.rot_err_z_deg);
      zt.push_back(e.trans_err_z);
      fx.push_back(r.camera.K(0, 0) - s.camera.K(0, 0));
      const Eigen::Matrix<double, 12, 1> ev = ErrorVector(r.X, r.Z, s.X, s.Z);
      nees += ev.dot(r.uncertainty->covariance.ldlt().solve(ev));
      refined_norm.push_back(NormalizedError(e, *r.uncertainty));
      start_norm.push_back(NormalizedError(CompareToTruth(X0, Z0, s.X, s.Z), *r.uncertainty));
    }
    if (ms.empty()) {
      std::printf("| %3d x %2d | all %d trials failed |\n", c.stations, c.cols * c.rows, failures);
      continue;
    }
    std::printf("| %6d x %-6d | %-11s | %-16s | %9.1f | %6.1f | %5.0f | %6.0f | %9.4f | %6.3f | %9.4f "
                "| %6.3f | %6.3f | %9.1f | %15.1f |%s\n",
                c.stations, c.cols * c.rows, SetupToString(c.setup),
                c.intrinsics ? "X, Z, K, dist" : "X, Z", Median(ms),
                *std::max_element(ms.begin(), ms.end()), Median(iters), Median(rounds), Rms(xr),
                Rms(xt), Rms(zr), Rms(zt), Rms(fx), nees / ms.size(), Rms(start_norm) / Rms(refined_norm),
                failures ? (" " + std::to_string(failures) + " failed").c_str() : "");
  }
  return 0;
}
