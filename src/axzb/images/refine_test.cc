#include "axzb/images/refine.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include "axzb/core/internal/quaternion.h"

#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/images/internal/refine_problem.h"
#include "axzb/images/internal/reprojection.h"
#include "axzb/images/synthetic.h"
#include "axzb/model/metrics.h"

namespace axzb {
namespace {

constexpr CameraSetup kSetups[] = {CameraSetup::kEyeInHand, CameraSetup::kEyeToHand};
// chi2_12 0.999 quantile: a single error beyond it is a failure.
constexpr double kChi2_12_999 = 32.91;

SyntheticImages Scene(CameraSetup setup, int stations, uint64_t seed, double sigma = 0.3,
                      uint64_t noise_seed = 1, int cols = 6, int rows = 4) {
  SyntheticImagesOptions o;
  o.setup = setup;
  o.stations = stations;
  o.seed = seed;
  o.noise_seed = noise_seed;
  o.pixel_sigma = sigma;
  o.target.cols = cols;
  o.target.rows = rows;
  return MakeSyntheticImages(o);
}

// A start camera off the truth by amounts a calibration from few images
// might leave.
CameraModel PerturbedCamera(const CameraModel& truth) {
  CameraModel c = truth;
  c.K(0, 0) *= 1.015;
  c.K(1, 1) *= 1.012;
  c.K(0, 2) += 4.0;
  c.K(1, 2) -= 3.0;
  c.dist[0] += 0.02;
  c.dist[1] -= 0.02;
  return c;
}

double Nees(const RefineResult& r, const SyntheticImages& s) {
  const Eigen::Matrix<double, 12, 1> e = ErrorVector(r.X, r.Z, s.X, s.Z);
  return e.dot(r.uncertainty->covariance.ldlt().solve(e));
}

// Each error within 4 of its expected size (sqrt of the trace of its
// block), and inside the given bounds (by default far inside the start's 1
// degree and 5 units).
void ExpectWithinUncertainty(const RefineResult& r, const SyntheticImages& s,
                             double max_rotation_deg = 0.2, double max_translation = 2.0) {
  ASSERT_TRUE(r.uncertainty.has_value());
  const Uncertainty& u = *r.uncertainty;
  const TruthError err = CompareToTruth(r.X, r.Z, s.X, s.Z);
  EXPECT_LT(err.rot_err_x_deg, 4.0 * u.x_rotation_deg());
  EXPECT_LT(err.trans_err_x, 4.0 * u.x_translation());
  EXPECT_LT(err.rot_err_z_deg, 4.0 * u.z_rotation_deg());
  EXPECT_LT(err.trans_err_z, 4.0 * u.z_translation());
  EXPECT_LT(std::max(err.rot_err_x_deg, err.rot_err_z_deg), max_rotation_deg);
  EXPECT_LT(std::max(err.trans_err_x, err.trans_err_z), max_translation);
}

RefineResult RefineFromPerturbedTruth(const SyntheticImages& s, const RefineOptions& options,
                                      uint64_t seed, const CameraModel* camera = nullptr) {
  Rng rng(seed);
  const Rigid3 X0 = PerturbPose(s.X, 1.0 * kRadPerDeg, 5.0, rng);
  const Rigid3 Z0 = PerturbPose(s.Z, 1.0 * kRadPerDeg, 5.0, rng);
  return RefineOnImages(s.setup, s.target, camera ? *camera : s.camera, s.stations, X0, Z0, options);
}

// ---------------------------------------------------------------- (a)

TEST(RefineOnImages, RecoversXAndZ) {
  for (CameraSetup setup : kSetups) {
    SCOPED_TRACE(SetupToString(setup));
    const SyntheticImages s = Scene(setup, 16, 3);
    const RefineResult r = RefineFromPerturbedTruth(s, {}, 7);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_TRUE(r.uncertainty.has_value());
    ExpectWithinUncertainty(r, s);
    EXPECT_LT(Nees(r, s), kChi2_12_999);
    EXPECT_EQ(r.used_stations, 16);
    EXPECT_EQ(r.used_points, 16 * 24);
    // Noise of 0.3 px per axis: sigma ~ 0.3, RMS ~ sqrt(2) 0.3.
    EXPECT_NEAR(r.pixel_sigma, 0.3, 0.03);
    EXPECT_NEAR(r.robust_pixel_sigma, 0.3, 0.05);
    EXPECT_NEAR(r.rms_px, std::sqrt(2.0) * 0.3, 0.04);
    for (const StationRefinement& st : r.stations) {
      EXPECT_TRUE(st.used) << st.reason;
      EXPECT_EQ(st.num_points, 24);
      EXPECT_GT(st.rms_px, 0.1);
      EXPECT_LT(st.rms_px, 1.0);
    }
    // The camera was held.
    EXPECT_EQ(r.camera.K, s.camera.K);
    EXPECT_EQ(r.camera.dist, s.camera.dist);
    EXPECT_EQ(r.camera_covariance.size(), 0);
    EXPECT_GT(r.iterations, 0);
  }
}

TEST(RefineOnImages, ExactDataGiveTheTruth) {
  const SyntheticImages s = Scene(CameraSetup::kEyeToHand, 6, 11, 0.0);
  RefineOptions options;
  options.refine_intrinsics = true;
  options.refine_distortion = true;
  const CameraModel start = PerturbedCamera(s.camera);
  const RefineResult r = RefineFromPerturbedTruth(s, options, 2, &start);
  ASSERT_TRUE(r.ok()) << r.message;
  const TruthError err = CompareToTruth(r.X, r.Z, s.X, s.Z);
  EXPECT_LT(err.rot_err_x_deg, 1e-6);
  EXPECT_LT(err.rot_err_z_deg, 1e-6);
  EXPECT_LT(err.trans_err_x, 1e-5);
  EXPECT_LT(err.trans_err_z, 1e-5);
  EXPECT_LT((r.camera.K - s.camera.K).norm(), 1e-5);
  EXPECT_LT(r.rms_px, 1e-6);
  EXPECT_EQ(r.robust_pixel_sigma, options.min_pixel_sigma);  // the floor
}

TEST(RefineOnImages, RecoversTheIntrinsics) {
  for (CameraSetup setup : kSetups) {
    SCOPED_TRACE(SetupToString(setup));
    const SyntheticImages s = Scene(setup, 30, 5, 0.3, 1, 8, 6);
    RefineOptions options;
    options.refine_intrinsics = true;
    options.refine_distortion = true;
    const CameraModel start = PerturbedCamera(s.camera);
    const RefineResult r = RefineFromPerturbedTruth(s, options, 9, &start);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_EQ(r.camera_covariance.rows(), 9);
    const double starting[6] = {start.K(0, 0), start.K(1, 1), start.K(0, 2), start.K(1, 2), start.dist[0], start.dist[1]};
    const double truth[9] = {s.camera.K(0, 0), s.camera.K(1, 1), s.camera.K(0, 2), s.camera.K(1, 2),
                             s.camera.dist[0], s.camera.dist[1], s.camera.dist[2], s.camera.dist[3],
                             s.camera.dist[4]};
    const double estimate[9] = {r.camera.K(0, 0), r.camera.K(1, 1), r.camera.K(0, 2), r.camera.K(1, 2),
                                r.camera.dist[0], r.camera.dist[1], r.camera.dist[2], r.camera.dist[3],
                                r.camera.dist[4]};
    for (int c = 0; c < 9; ++c) {
      const double sd = std::sqrt(r.camera_covariance(c, c));
      EXPECT_GT(sd, 0.0) << c;
      EXPECT_LT(std::abs(estimate[c] - truth[c]), 4.5 * sd) << "coefficient " << c;
    }
    // The data determine focal lengths, principal point and k1 well
    // enough to halve the start's error (k2, k3 are weakly determined: within
    // their deviation is all one can ask).
    for (int c = 0; c < 5; ++c) {
      EXPECT_LT(std::abs(estimate[c] - truth[c]), 0.5 * std::abs(starting[c] - truth[c])) << c;
    }
    EXPECT_LT(Nees(r, s), kChi2_12_999);
    ExpectWithinUncertainty(r, s);
    EXPECT_NEAR(r.pixel_sigma, 0.3, 0.03);
  }
}

TEST(RefineOnImages, HeldCoefficientsStayPut) {
  const SyntheticImages s = Scene(CameraSetup::kEyeInHand, 10, 13);
  const CameraModel start = PerturbedCamera(s.camera);
  RefineOptions options;
  options.refine_intrinsics = true;
  options.fix_aspect_ratio = true;
  options.fix_principal_point = true;
  options.refine_distortion = true;
  options.fix_tangential = true;
  options.fix_k3 = true;
  const RefineResult r = RefineFromPerturbedTruth(s, options, 4, &start);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.camera.K(1, 1) / r.camera.K(0, 0), start.K(1, 1) / start.K(0, 0), 1e-12);
  EXPECT_NE(r.camera.K(0, 0), start.K(0, 0));
  EXPECT_EQ(r.camera.K(0, 2), start.K(0, 2));
  EXPECT_EQ(r.camera.K(1, 2), start.K(1, 2));
  EXPECT_EQ(r.camera.dist[2], start.dist[2]);
  EXPECT_EQ(r.camera.dist[3], start.dist[3]);
  EXPECT_EQ(r.camera.dist[4], start.dist[4]);
  EXPECT_NE(r.camera.dist[0], start.dist[0]);
  // Covariance: nothing on what was held; (fx, fy) of rank 1 along the ratio.
  const Eigen::MatrixXd& C = r.camera_covariance;
  ASSERT_EQ(C.rows(), 9);
  for (int c : {2, 3, 6, 7, 8}) EXPECT_EQ(C.row(c).norm(), 0.0) << c;
  EXPECT_GT(C(0, 0), 0.0);
  EXPECT_NEAR(C(0, 1) * C(0, 1), C(0, 0) * C(1, 1), 1e-9 * C(0, 0) * C(1, 1));
}

// ---------------------------------------------------------------- (b)

// Over seeded noise trials on fixed views, e^T C^-1 e averages 12 (chi-square
// with 12 degrees of freedom; the mean of T trials has a standard deviation
// of sqrt(24 / T) = 0.49 for T = 100, so 15 % is 3.7 of them).
void ExpectConsistentUncertainty(CameraSetup setup, bool intrinsics, int trials) {
  RefineOptions options;
  options.refine_intrinsics = intrinsics;
  options.refine_distortion = intrinsics;
  options.reject_outlier_stations = false;
  double sum = 0.0;
  double sigma_sum = 0.0;
  for (int t = 0; t < trials; ++t) {
    const SyntheticImages s = Scene(setup, 10, setup == CameraSetup::kEyeInHand ? 21 : 22, 0.3, 1000 + t);
    const CameraModel start = PerturbedCamera(s.camera);
    const RefineResult r = RefineFromPerturbedTruth(s, options, 500 + t, intrinsics ? &start : nullptr);
    ASSERT_TRUE(r.ok()) << r.message;
    sum += Nees(r, s);
    sigma_sum += r.pixel_sigma;
  }
  const double mean = sum / trials;
  ::testing::Test::RecordProperty(std::string("mean_nees_") + SetupToString(setup) + (intrinsics ? "_intrinsics" : ""),
                 std::to_string(mean));
  std::printf("mean NEES %s%s over %d trials: %.2f (pixel sigma %.3f)\n", SetupToString(setup),
              intrinsics ? " with intrinsics" : "", trials, mean, sigma_sum / trials);
  EXPECT_GT(mean, 12.0 * 0.85);
  EXPECT_LT(mean, 12.0 * 1.15);
}

TEST(RefineOnImages, UncertaintyIsConsistent) {
  for (CameraSetup setup : kSetups) ExpectConsistentUncertainty(setup, false, 100);
}

TEST(RefineOnImages, UncertaintyIsConsistentWithIntrinsics) {
  ExpectConsistentUncertainty(CameraSetup::kEyeInHand, true, 100);
}

// A covariance ignoring that the intrinsics were estimated too (the pose
// block of J^T J inverted alone) would be too small: the marginal is larger.
TEST(RefineOnImages, IntrinsicsWidenThePoseUncertainty) {
  const SyntheticImages s = Scene(CameraSetup::kEyeInHand, 10, 21);
  RefineOptions options;
  const RefineResult fixed = RefineFromPerturbedTruth(s, options, 3);
  options.refine_intrinsics = options.refine_distortion = true;
  const RefineResult free = RefineFromPerturbedTruth(s, options, 3);
  ASSERT_TRUE(fixed.ok() && free.ok());
  EXPECT_GT(free.uncertainty->x_translation(), 1.2 * fixed.uncertainty->x_translation());
}

// ---------------------------------------------------------------- (c)

TEST(RefineOnImages, LeavesOutAStationWithShiftedPixels) {
  for (CameraSetup setup : kSetups) {
    SCOPED_TRACE(SetupToString(setup));
    SyntheticImages s = Scene(setup, 16, 31);
    const RefineResult clean = RefineFromPerturbedTruth(s, {}, 8);
    for (Eigen::Vector2d& u : s.stations[5].observation.pixels) u += Eigen::Vector2d(9.0, -7.0);
    const RefineResult r = RefineFromPerturbedTruth(s, {}, 8);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_FALSE(r.stations[5].used);
    EXPECT_NE(r.stations[5].reason.find("px"), std::string::npos) << r.stations[5].reason;
    EXPECT_NE(r.stations[5].reason.find("median"), std::string::npos) << r.stations[5].reason;
    EXPECT_GT(r.stations[5].rms_px, 8.0);  // reported under the final estimate
    EXPECT_EQ(r.used_stations, 15);
    EXPECT_GE(r.rounds, 2);
    EXPECT_LT(Nees(r, s), kChi2_12_999);
    // As good as without the outlier, to within the loss of one station.
    EXPECT_LT(r.uncertainty->x_translation(), 1.15 * clean.uncertainty->x_translation());
    EXPECT_NEAR(r.rms_px, clean.rms_px, 0.05);
  }
}

TEST(RefineOnImages, LeavesOutAStationWithAWrongRobotPose) {
  for (CameraSetup setup : kSetups) {
    SCOPED_TRACE(SetupToString(setup));
    SyntheticImages s = Scene(setup, 16, 37);
    Rigid3& B = s.stations[9].base_from_flange;
    B.rotation = B.rotation * ExpSO3(Eigen::Vector3d(0.0, 1.5 * kRadPerDeg, 0.0));
    const RefineResult r = RefineFromPerturbedTruth(s, {}, 12);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_FALSE(r.stations[9].used);
    EXPECT_NE(r.stations[9].reason.find("reprojection RMS"), std::string::npos);
    EXPECT_EQ(r.used_stations, 15);
    EXPECT_LT(Nees(r, s), kChi2_12_999);
    // Kept in (rejection and loss off), it spoils the estimate.
    RefineOptions keep;
    keep.reject_outlier_stations = false;
    keep.loss = RefineLoss::kNone;
    const RefineResult spoiled = RefineFromPerturbedTruth(s, keep, 12);
    ASSERT_TRUE(spoiled.ok());
    EXPECT_TRUE(spoiled.stations[9].used);
    EXPECT_GT(Nees(spoiled, s), 3.0 * kChi2_12_999);
  }
}

// Outlier stations are never left out when the rest would not determine X
// and Z: 6 stations of one flange orientation and 2 others, one of them
// with a wrong robot pose; leaving it out would leave 2 orientations.
TEST(RefineOnImages, NeverLeavesTheRestUndetermined) {
  SyntheticImagesOptions o;
  o.stations = 8;
  o.seed = 43;
  o.pixel_sigma = 0.3;
  o.motion.shared_stations = 6;
  o.motion.shared_orientations = 1;
  SyntheticImages s = MakeSyntheticImages(o);
  ASSERT_EQ(s.stations.size(), 8u);
  Rigid3& B = s.stations[7].base_from_flange;
  B.rotation = B.rotation * ExpSO3(Eigen::Vector3d(0.0, 1.5 * kRadPerDeg, 0.0));
  const RefineResult r = RefineFromPerturbedTruth(s, {}, 12);
  EXPECT_TRUE(r.stations[7].used) << r.stations[7].reason;
  EXPECT_EQ(r.used_stations, 8);
  bool warned = false;
  for (const std::string& w : r.warnings) warned = warned || w.find("but without them") != std::string::npos;
  EXPECT_TRUE(warned);
}

// A station the start puts behind the camera comes back once the estimate
// explains it (every station is judged again after every round).
TEST(RefineOnImages, AStationLeftOutByTheStartComesBack) {
  const SyntheticImages s = Scene(CameraSetup::kEyeInHand, 10, 45);
  Rng rng(3);
  const Rigid3 X0 = PerturbPose(s.X, 1.0 * kRadPerDeg, 5.0, rng);
  const Rigid3 Z0 = PerturbPose(s.Z, 1.0 * kRadPerDeg, 5.0, rng);
  // camera_from_target = X inv(B) inv(Z): moving inv(Z) by d (base frame)
  // moves the target by R_X R_B^T d in each camera, so along the optical
  // axis by v_i . d with v_i = R_B_i R_X^T e_z. Moving it against station
  // 0's v_0 less the stations' mean brings it towards station 0's camera
  // faster than towards the others'; stop at the first step that puts
  // points behind a camera.
  std::vector<Eigen::Vector3d> v;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const StationObservation& st : s.stations) {
    v.push_back(st.base_from_flange.rotation * X0.rotation.transpose() * Eigen::Vector3d::UnitZ());
    mean += v.back() / static_cast<double>(s.stations.size());
  }
  const Eigen::Vector3d d = -(v[0] - mean).normalized();
  const auto behind = [&](const Rigid3& Z) {
    std::vector<int> out;
    for (size_t i = 0; i < s.stations.size(); ++i) {
      const Rigid3 T = CameraFromTarget(s.setup, X0, Z, s.stations[i].base_from_flange);
      bool any = false;
      for (const Eigen::Vector3d& p : s.target.Points()) any = any || (T * p).z() <= 0.0;
      if (any) out.push_back(static_cast<int>(i));
    }
    return out;
  };
  const Rigid3 target_in_base = Z0.Inverse();
  Rigid3 Z_bad = Z0;
  for (double t = 0.0; t < 1000.0 && behind(Z_bad).empty(); t += 5.0) {
    Z_bad = Rigid3(target_in_base.rotation, target_in_base.translation + t * d).Inverse();
  }
  ASSERT_EQ(behind(Z_bad), std::vector<int>{0});
  const RefineResult r = RefineOnImages(s.setup, s.target, s.camera, s.stations, X0, Z_bad);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.stations[0].used) << r.stations[0].reason;
  EXPECT_EQ(r.used_stations, 10);
  EXPECT_LT(Nees(r, s), kChi2_12_999);
}

// A round stopped by the iteration limit is an error, never a result.
TEST(RefineOnImages, ARoundThatDoesNotConvergeIsNotOk) {
  const SyntheticImages s = Scene(CameraSetup::kEyeInHand, 10, 47);
  RefineOptions options;
  options.max_iterations = 1;
  const RefineResult r = RefineFromPerturbedTruth(s, options, 5);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status, Status::kNoConvergence);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("round 1 did not converge in 1 iterations"), std::string::npos) << r.message;
  // The same start with the default limit converges.
  const RefineResult converged = RefineFromPerturbedTruth(s, {}, 5);
  ASSERT_TRUE(converged.ok()) << converged.message;
  EXPECT_TRUE(converged.converged);
}

TEST(RefineOnImages, ReportsUndetectedStations) {
  SyntheticImages s = Scene(CameraSetup::kEyeInHand, 8, 41);
  s.stations[2].observation = {};
  // A partial view (ChArUco-like) is fine.
  s.stations[4].observation.ids.resize(7);
  s.stations[4].observation.pixels.resize(7);
  const RefineResult r = RefineFromPerturbedTruth(s, {}, 1);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.stations[2].used);
  EXPECT_EQ(r.stations[2].reason, "not detected");
  EXPECT_TRUE(std::isnan(r.stations[2].rms_px));
  EXPECT_TRUE(r.stations[4].used);
  EXPECT_EQ(r.stations[4].num_points, 7);
  EXPECT_EQ(r.used_stations, 7);
}

// ---------------------------------------------------------------- (d)

ImagePoints FirstImage(const SyntheticImages& s) {
  ImagePoints image;
  image.base_from_flange = s.stations[0].base_from_flange;
  image.target_points = s.target.Points();
  image.pixels = s.stations[0].observation.pixels;
  return image;
}

// Central differences of the residuals along `column` of a perturbation.
template <typename Perturb>
Eigen::VectorXd NumericColumn(const Perturb& residuals_at, double h) {
  return (residuals_at(h) - residuals_at(-h)) / (2.0 * h);
}

void ExpectColumnsMatch(const RowMatrixXd& analytic, const RowMatrixXd& numeric, const char* what) {
  ASSERT_EQ(analytic.rows(), numeric.rows());
  ASSERT_EQ(analytic.cols(), numeric.cols());
  for (Eigen::Index c = 0; c < analytic.cols(); ++c) {
    const double scale = std::max(1e-9, numeric.col(c).norm());
    EXPECT_LT((analytic.col(c) - numeric.col(c)).norm(), 1e-6 * scale)
        << what << " column " << c << "\nanalytic " << analytic.col(c).head(4).transpose()
        << "\nnumeric  " << numeric.col(c).head(4).transpose();
  }
}

TEST(RefineJacobians, MatchNumericDifferentiation) {
  // 5, 8, 12 and 14 coefficients, every one nonzero.
  const std::vector<std::vector<double>> lenses = {
      {-0.15, 0.09, 7e-4, -4e-4, -0.02},
      {-0.15, 0.09, 7e-4, -4e-4, -0.02, 0.01, -0.005, 0.003},
      {-0.15, 0.09, 7e-4, -4e-4, -0.02, 0.01, -0.005, 0.003, 1e-3, -2e-3, 5e-4, 1e-3},
      {-0.15, 0.09, 7e-4, -4e-4, -0.02, 0.01, -0.005, 0.003, 1e-3, -2e-3, 5e-4, 1e-3, 0.01, -0.02},
      {}};
  for (CameraSetup setup : kSetups) {
    const SyntheticImages s = Scene(setup, 1, 51);
    const ImagePoints image = FirstImage(s);
    for (const std::vector<double>& dist : lenses) {
      SCOPED_TRACE(std::string(SetupToString(setup)) + ", " + std::to_string(dist.size()) +
                   " coefficients");
      const Eigen::Matrix3d& K = s.camera.K;
      const ImageLinearization lin = LinearizeImage(setup, s.X, s.Z, K, dist, image, true);
      const int rows = static_cast<int>(lin.residuals.size());
      ASSERT_EQ(rows, 48);
      // Pose: X (+) (w, v), Z (+) (w, v).
      RowMatrixXd numeric(rows, 12);
      for (int c = 0; c < 12; ++c) {
        const double h = c % 6 < 3 ? 1e-6 : 1e-4;
        numeric.col(c) = NumericColumn(
            [&](double d) {
              Eigen::Matrix<double, 12, 1> delta = Eigen::Matrix<double, 12, 1>::Zero();
              delta(c) = d;
              const Rigid3 X(s.X.rotation * ExpSO3(delta.segment<3>(0)), s.X.translation + delta.segment<3>(3));
              const Rigid3 Z(s.Z.rotation * ExpSO3(delta.segment<3>(6)), s.Z.translation + delta.segment<3>(9));
              return LinearizeImage(setup, X, Z, K, dist, image, false).residuals;
            },
            h);
      }
      ExpectColumnsMatch(lin.pose, numeric, "pose");
      // Intrinsics (fx, fy, cx, cy).
      numeric.resize(rows, 4);
      const int entries[4][2] = {{0, 0}, {1, 1}, {0, 2}, {1, 2}};
      for (int c = 0; c < 4; ++c) {
        numeric.col(c) = NumericColumn(
            [&](double d) {
              Eigen::Matrix3d Kp = K;
              Kp(entries[c][0], entries[c][1]) += d;
              return LinearizeImage(setup, s.X, s.Z, Kp, dist, image, false).residuals;
            },
            1e-3);
      }
      ExpectColumnsMatch(lin.intrinsics, numeric, "intrinsics");
      // Distortion.
      numeric.resize(rows, dist.size());
      for (size_t c = 0; c < dist.size(); ++c) {
        numeric.col(c) = NumericColumn(
            [&](double d) {
              std::vector<double> dp = dist;
              dp[c] += d;
              return LinearizeImage(setup, s.X, s.Z, K, dp, image, false).residuals;
            },
            1e-4);
      }
      ExpectColumnsMatch(lin.distortion, numeric, "distortion");
    }
  }
}

// The Ceres residual blocks (through the cache) against numeric differences
// in the ambient coordinates of every parameter block.
TEST(RefineJacobians, ResidualBlocksMatchNumericDifferentiation) {
  for (CameraSetup setup : kSetups) {
    SCOPED_TRACE(SetupToString(setup));
    const SyntheticImages s = Scene(setup, 1, 53);
    const std::vector<ImagePoints> images = {FirstImage(s)};
    RefineParameters params = RefineParameters::From(s.X, s.Z, s.camera.K, s.camera.dist);
    ReprojectionCache cache(setup, images, params);
    const int point = 17;
    const PointCost cost(cache, 0, point, 5);
    double* blocks[4] = {params.x, params.z, params.intrinsics, params.distortion.data()};
    const int sizes[4] = {7, 7, 4, 5};
    const auto residual_at = [&](int block, int coordinate, double d) {
      const double saved = blocks[block][coordinate];
      blocks[block][coordinate] += d;
      cache.PrepareForEvaluation(false, true);
      Eigen::Vector2d r;
      EXPECT_TRUE(cost.Evaluate(blocks, r.data(), nullptr));
      blocks[block][coordinate] = saved;
      return r;
    };
    cache.PrepareForEvaluation(true, true);
    Eigen::Matrix<double, 2, 7, Eigen::RowMajor> jx, jz;
    Eigen::Matrix<double, 2, 4, Eigen::RowMajor> ji;
    Eigen::Matrix<double, 2, 5, Eigen::RowMajor> jd;
    double* jacobians[4] = {jx.data(), jz.data(), ji.data(), jd.data()};
    Eigen::Vector2d r;
    ASSERT_TRUE(cost.Evaluate(blocks, r.data(), jacobians));
    EXPECT_LT((r - residual_at(0, 0, 0.0)).norm(), 1e-12);
    for (int b = 0; b < 4; ++b) {
      const Eigen::Map<Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[b], 2, sizes[b]);
      for (int c = 0; c < sizes[b]; ++c) {
        const double h = b < 2 ? (c < 4 ? 1e-7 : 1e-4) : (b == 2 ? 1e-3 : 1e-6);
        const Eigen::Vector2d numeric = (residual_at(b, c, h) - residual_at(b, c, -h)) / (2 * h);
        EXPECT_LT((J.col(c) - numeric).norm(), 1e-6 * std::max(1.0, numeric.norm()))
            << "block " << b << " coordinate " << c << ": " << J.col(c).transpose() << " vs "
            << numeric.transpose();
      }
    }
  }
}

TEST(RefineManifolds, RigidIsTheRightPerturbation) {
  using namespace ceres;  // the matchers of manifold_test_utils.h
  const RigidManifold manifold;
  Rng rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    const Rigid3 T = PerturbPose(Rigid3(), 2.0, 100.0, rng);
    const Rigid3 U = PerturbPose(T, 0.3, 2.0, rng);
    const RefineParameters p = RefineParameters::From(T, U, Eigen::Matrix3d::Identity(), {});
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(p.x, 7);
    Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(p.z, 7);
    if (x.head<4>().dot(y.head<4>()) < 0.0) y.head<4>() *= -1.0;  // the same rotation
    Eigen::VectorXd delta(6);
    delta << 0.01, -0.02, 0.03, 0.5, -0.25, 1.0;
    Eigen::VectorXd x_plus(7);
    ASSERT_TRUE(manifold.Plus(x.data(), delta.data(), x_plus.data()));
    // ErrorVector (metrics.h) is the convention's own definition.
    const Eigen::Matrix<double, 12, 1> e =
        ErrorVector(ToRigid(x_plus.data(), x_plus.data() + 4), Rigid3(), T, Rigid3());
    EXPECT_LT((e.head<6>() - delta).norm(), 1e-12);
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-9);
  }
}

TEST(RefineManifolds, IntrinsicsInvariantsHold) {
  using namespace ceres;
  Eigen::VectorXd x(4);
  x << 600.0, 603.0, 322.5, 237.8;
  for (bool aspect : {false, true}) {
    for (bool pp : {false, true}) {
      SCOPED_TRACE(std::string(aspect ? "aspect held" : "aspect free") + (pp ? ", pp held" : ""));
      const IntrinsicsManifold manifold(aspect, pp);
      Eigen::VectorXd delta(manifold.TangentSize());
      delta.setLinSpaced(1.5, -2.0);
      Eigen::VectorXd y(4);
      ASSERT_TRUE(manifold.Plus(x.data(), delta.data(), y.data()));
      EXPECT_EQ(y(0), x(0) + delta(0));
      if (aspect) {
        EXPECT_NEAR(y(1) / y(0), x(1) / x(0), 1e-15);
      } else {
        EXPECT_EQ(y(1), x(1) + delta(1));
      }
      EXPECT_EQ(y(2) == x(2) && y(3) == x(3), pp);
      EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-9);
    }
  }
}

// ---------------------------------------------------------------- (e)

TEST(CrossValidate, HeldOutErrorIsTheNoiseOnNoiseOnlyData) {
  const double sigma = 0.3;
  const SyntheticImages s = Scene(CameraSetup::kEyeInHand, 20, 61, sigma);
  int calls = 0;
  const FitFunction fit = [&](const std::vector<int>& training) -> StatusOr<FittedCalibration> {
    ++calls;
    std::vector<StationObservation> subset;
    for (int i : training) subset.push_back(s.stations[i]);
    Rng rng(100 + calls);
    const RefineResult r = RefineOnImages(s.setup, s.target, s.camera, subset,
                                          PerturbPose(s.X, 0.01, 3.0, rng),
                                          PerturbPose(s.Z, 0.01, 3.0, rng));
    if (!r.ok()) return Check::Fail(r.status, r.message);
    return FittedCalibration{r.X, r.Z, r.camera};
  };
  CrossValidationOptions options;
  options.folds = 5;
  const CrossValidationResult cv = CrossValidate(s.setup, s.target, s.stations, fit, options);
  ASSERT_TRUE(cv.ok()) << cv.message;
  EXPECT_EQ(calls, 5);
  // Noise alone gives sqrt(2) sigma per point; the estimate from 16 stations
  // adds a few per cent.
  const double noise = std::sqrt(2.0) * sigma;
  std::printf("held-out RMS %.4f px = %.3f x sqrt(2) sigma\n", cv.rms_px, cv.rms_px / noise);
  EXPECT_GT(cv.rms_px, 0.95 * noise);
  EXPECT_LT(cv.rms_px, 1.15 * noise);
  EXPECT_EQ(cv.num_points, 20 * 24);
  // The folds partition the stations, 4 each.
  std::set<int> seen;
  for (const CrossValidationFold& f : cv.folds) {
    EXPECT_TRUE(f.ok);
    EXPECT_EQ(f.held_out.size(), 4u);
    EXPECT_TRUE(std::is_sorted(f.held_out.begin(), f.held_out.end()));
    seen.insert(f.held_out.begin(), f.held_out.end());
    EXPECT_GT(f.rms_px, 0.7 * noise);
    EXPECT_LT(f.rms_px, 1.4 * noise);
  }
  EXPECT_EQ(seen.size(), 20u);
  for (double e : cv.station_rms_px) EXPECT_TRUE(std::isfinite(e));

  // Deterministic in the seed; another seed deals other folds.
  const CrossValidationResult again = CrossValidate(s.setup, s.target, s.stations, fit, options);
  EXPECT_EQ(again.folds[0].held_out, cv.folds[0].held_out);
  options.seed = 2;
  const CrossValidationResult other = CrossValidate(s.setup, s.target, s.stations, fit, options);
  EXPECT_NE(other.folds[0].held_out, cv.folds[0].held_out);
}

TEST(CrossValidate, ReportsAFailedFold) {
  const SyntheticImages s = Scene(CameraSetup::kEyeToHand, 6, 63);
  int calls = 0;
  const FitFunction fit = [&](const std::vector<int>&) -> StatusOr<FittedCalibration> {
    if (calls++ == 1) return Check::Fail(Status::kNoConvergence, "no luck");
    return FittedCalibration{s.X, s.Z, s.camera};
  };
  CrossValidationOptions options;
  options.folds = 3;
  const CrossValidationResult cv = CrossValidate(s.setup, s.target, s.stations, fit, options);
  EXPECT_FALSE(cv.ok());
  EXPECT_EQ(cv.message, "cross-validation: fold 1: no luck");
  EXPECT_FALSE(cv.folds[1].ok);
  EXPECT_TRUE(std::isnan(cv.folds[1].rms_px));
  EXPECT_TRUE(cv.folds[0].ok);
  EXPECT_EQ(cv.num_points, 4 * 24);
}

TEST(PredictPixels, ReproducesExactObservations) {
  for (CameraSetup setup : kSetups) {
    const SyntheticImages s = Scene(setup, 4, 71, 0.0);
    for (const StationObservation& st : s.stations) {
      const StatusOr<std::vector<Eigen::Vector2d>> u =
          PredictPixels(setup, s.target, s.camera, s.X, s.Z, st.base_from_flange, {3, 0, 23});
      ASSERT_TRUE(u.ok()) << u.check.message;
      ASSERT_EQ(u.value.size(), 3u);
      EXPECT_LT((u.value[0] - st.observation.pixels[3]).norm(), 1e-8);
      EXPECT_LT((u.value[1] - st.observation.pixels[0]).norm(), 1e-8);
      EXPECT_LT((u.value[2] - st.observation.pixels[23]).norm(), 1e-8);
    }
    const StatusOr<std::vector<Eigen::Vector2d>> bad =
        PredictPixels(setup, s.target, s.camera, s.X, s.Z, s.stations[0].base_from_flange, {24});
    EXPECT_FALSE(bad.ok());
    EXPECT_EQ(bad.check.message, "predict: id 24 is outside the target (24 points)");
  }
}

// ---------------------------------------------------------------- (f)

TEST(RefineOnImages, BadInputGivesClearErrors) {
  const SyntheticImages good = Scene(CameraSetup::kEyeInHand, 5, 81);
  const auto run = [&](const SyntheticImages& s, const RefineOptions& options = {},
                       const Rigid3* X0 = nullptr) {
    return RefineOnImages(s.setup, s.target, s.camera, s.stations, X0 ? *X0 : s.X, s.Z, options);
  };
  ASSERT_TRUE(run(good).ok());

  RefineOptions options;
  options.max_rounds = 0;
  RefineResult r = run(good, options);
  EXPECT_EQ(r.status, Status::kInvalidOptions);
  EXPECT_EQ(r.message, "refine: max_rounds must be at least 1");

  SyntheticImages s = good;
  s.camera.K(0, 0) = -1.0;
  r = run(s);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.message, "camera: K: fx and fy must be > 0");

  Rigid3 X0 = good.X;
  X0.rotation *= 1.1;
  r = run(good, {}, &X0);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("initial X"), std::string::npos) << r.message;

  s = good;
  s.stations[3].observation.ids[2] = 24;
  r = run(s);
  EXPECT_EQ(r.message, "stations[3].observation: id 24 is outside the target (24 points)");

  s = good;
  s.stations[1].observation.ids[2] = 1;
  r = run(s);
  EXPECT_EQ(r.message, "stations[1].observation: id 1 appears twice");

  s = good;
  s.stations[4].observation.pixels[0].x() = std::nan("");
  r = run(s);
  EXPECT_EQ(r.message, "stations[4].observation: the pixel of id 0 is not finite");

  s = good;
  s.stations[2].observation.pixels.pop_back();
  r = run(s);
  EXPECT_EQ(r.message, "stations[2].observation: 24 ids but 23 pixels");

  s = good;
  s.stations[0].base_from_flange.translation.x() = INFINITY;
  r = run(s);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("stations[0].base_from_flange"), std::string::npos) << r.message;

  s = good;
  for (int i : {0, 2, 3}) s.stations[i].observation = {};
  r = run(s);
  EXPECT_EQ(r.status, Status::kTooFewPairs);
  EXPECT_EQ(r.message, "refine: 2 stations with detected points; at least 3 needed");

  // A start that turns the camera around.
  X0 = Rigid3(ExpSO3(Eigen::Vector3d(kPi, 0, 0)), Eigen::Vector3d::Zero()) * good.X;  // z -> -z
  r = run(good, {}, &X0);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.message,
            "refine: the start (X0, Z0) puts the target behind the camera at 5 of 5 stations; "
            "fewer than 3 usable");

  // Cross-validation.
  const FitFunction fit = [&](const std::vector<int>&) -> StatusOr<FittedCalibration> {
    return FittedCalibration{good.X, good.Z, good.camera};
  };
  CrossValidationOptions cv_options;
  cv_options.folds = 6;
  CrossValidationResult cv = CrossValidate(good.setup, good.target, good.stations, fit, cv_options);
  EXPECT_EQ(cv.status, Status::kTooFewPairs);
  EXPECT_EQ(cv.message, "cross-validation: 5 stations with detected points for 6 folds");
  cv_options.folds = 1;
  cv = CrossValidate(good.setup, good.target, good.stations, fit, cv_options);
  EXPECT_EQ(cv.status, Status::kInvalidOptions);
  s = good;
  s.stations[3].observation.ids[0] = -1;
  cv = CrossValidate(s.setup, s.target, s.stations, fit);
  EXPECT_EQ(cv.message, "stations[3].observation: id -1 is outside the target (24 points)");
  cv = CrossValidate(good.setup, good.target, good.stations, FitFunction());
  EXPECT_EQ(cv.message, "cross-validation: no fit function");
}

}  // namespace
}  // namespace axzb
