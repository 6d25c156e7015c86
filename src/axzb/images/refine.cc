#include "axzb/images/refine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include <ceres/ceres.h>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/images/internal/refine_problem.h"
#include "axzb/images/internal/reprojection.h"
#include "axzb/model/metrics.h"
#include "axzb/numerics/information.h"
#include "axzb/numerics/statistics.h"

namespace axzb {

const char* RefineLossToString(RefineLoss loss) {
  return loss == RefineLoss::kHuber ? "huber" : "none";
}

std::optional<RefineLoss> StringToRefineLoss(const std::string& name) {
  if (name == "huber") return RefineLoss::kHuber;
  if (name == "none") return RefineLoss::kNone;
  return std::nullopt;
}

bool RefineOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& m) {
    *error = "refine: " + m;
    return false;
  };
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(loss_scale_sigmas)) return fail("loss_scale_sigmas must be a finite number > 0");
  if (!positive(min_pixel_sigma)) return fail("min_pixel_sigma must be a finite number > 0");
  if (!(std::isfinite(outlier_median_factor) && outlier_median_factor >= 1.0)) {
    return fail("outlier_median_factor must be a finite number >= 1");
  }
  if (!(outlier_probability > 0.0 && outlier_probability < 0.5)) {
    return fail("outlier_probability must be in (0, 0.5)");
  }
  if (max_rounds < 1) return fail("max_rounds must be at least 1");
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  return true;
}

bool CrossValidationOptions::IsValid(std::string* error) const {
  if (folds < 2) {
    *error = "cross-validation: folds must be at least 2";
    return false;
  }
  return true;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), format, a, b, c);
  return buffer;
}

std::string StationName(size_t i) { return "stations[" + std::to_string(i) + "]"; }

// Every station's robot pose and detections valid for `target`.
Check CheckStations(const Target& target, const std::vector<StationObservation>& stations) {
  std::string error;
  if (!target.IsValid(&error)) return Check::Fail(Status::kInvalidInput, error);
  const int n = target.NumPoints();
  std::vector<int> seen(n, -1);
  for (size_t i = 0; i < stations.size(); ++i) {
    const StationObservation& s = stations[i];
    Check check = CheckRigid(s.base_from_flange, StationName(i) + ".base_from_flange");
    if (!check.ok()) return check;
    const TargetObservation& o = s.observation;
    const std::string where = StationName(i) + ".observation";
    if (o.ids.size() != o.pixels.size()) {
      return Check::Fail(Status::kInvalidInput,
                         where + ": " + std::to_string(o.ids.size()) + " ids but " +
                             std::to_string(o.pixels.size()) + " pixels");
    }
    for (size_t k = 0; k < o.ids.size(); ++k) {
      const int id = o.ids[k];
      if (id < 0 || id >= n) {
        return Check::Fail(Status::kInvalidInput, where + ": id " + std::to_string(id) +
                                                      " is outside the target (" +
                                                      std::to_string(n) + " points)");
      }
      if (seen[id] == static_cast<int>(i)) {
        return Check::Fail(Status::kInvalidInput,
                           where + ": id " + std::to_string(id) + " appears twice");
      }
      seen[id] = static_cast<int>(i);
      if (!o.pixels[k].allFinite()) {
        return Check::Fail(Status::kInvalidInput,
                           where + ": the pixel of id " + std::to_string(id) + " is not finite");
      }
    }
  }
  return Check::Ok();
}

ImagePoints Gather(const std::vector<Eigen::Vector3d>& points, const StationObservation& s) {
  ImagePoints image;
  image.base_from_flange = s.base_from_flange;
  image.pixels = s.observation.pixels;
  image.target_points.reserve(s.observation.ids.size());
  for (int id : s.observation.ids) image.target_points.push_back(points[id]);
  return image;
}

// The standard normal quantile z with P(N > z) = p, by bisection on erfc.
double UpperNormalQuantile(double p) {
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// chi2_nu(1 - p) by Wilson-Hilferty: nu (1 - 2 / (9 nu) + z sqrt(2 / (9 nu)))^3.
double ChiSquareUpperQuantile(double nu, double p) {
  const double a = 2.0 / (9.0 * nu);
  const double c = 1.0 - a + UpperNormalQuantile(p) * std::sqrt(a);
  return nu * c * c * c;
}

// The refinement state of one round's problem.
struct Blocks {
  RigidManifold rigid;
  std::unique_ptr<IntrinsicsManifold> intrinsics;  // null: Euclidean
  std::unique_ptr<ceres::SubsetManifold> distortion;
  bool intrinsics_free = false;
  bool distortion_free = false;
  int intrinsics_tangent = 0;
  int distortion_tangent = 0;
};

Blocks MakeBlocks(const RefineOptions& options, int nd) {
  Blocks b;
  if (options.refine_intrinsics) {
    b.intrinsics_free = true;
    if (options.fix_aspect_ratio || options.fix_principal_point) {
      b.intrinsics = std::make_unique<IntrinsicsManifold>(options.fix_aspect_ratio,
                                                          options.fix_principal_point);
      b.intrinsics_tangent = b.intrinsics->TangentSize();
    } else {
      b.intrinsics_tangent = 4;
    }
  }
  if (options.refine_distortion && nd > 0) {
    std::vector<int> fixed;
    for (int c = 0; c < nd; ++c) {
      if ((options.fix_tangential && (c == 2 || c == 3)) || (options.fix_k3 && c == 4) ||
          (options.fix_higher_order && c >= 5)) {
        fixed.push_back(c);
      }
    }
    if (static_cast<int>(fixed.size()) < nd) {
      b.distortion_free = true;
      b.distortion_tangent = nd - static_cast<int>(fixed.size());
      if (!fixed.empty()) b.distortion = std::make_unique<ceres::SubsetManifold>(nd, fixed);
    }
  }
  return b;
}

// ambient x tangent: d ambient / d tangent of a linear manifold, or I.
Eigen::MatrixXd AmbientFromTangent(const ceres::Manifold* manifold, const double* x, int ambient) {
  if (manifold == nullptr) return Eigen::MatrixXd::Identity(ambient, ambient);
  RowMatrixXd P(manifold->AmbientSize(), manifold->TangentSize());
  manifold->PlusJacobian(x, P.data());
  return P;
}

// The robust pixel sigma of the header over the used stations' residuals.
double RobustSigma(const std::vector<Eigen::VectorXd>& residuals, const std::vector<bool>& used,
                   int num_parameters, double floor) {
  std::vector<double> a;
  for (size_t i = 0; i < residuals.size(); ++i) {
    if (!used[i]) continue;
    for (Eigen::Index k = 0; k < residuals[i].size(); ++k) a.push_back(std::abs(residuals[i](k)));
  }
  const double n = static_cast<double>(a.size());
  const double mad = 1.482602218505602 * Median(std::move(a));
  return std::max(floor, mad * std::sqrt(n / std::max(1.0, n - num_parameters)));
}

}  // namespace

RefineResult RefineOnImages(CameraSetup setup, const Target& target, const CameraModel& camera,
                            const std::vector<StationObservation>& stations, const Rigid3& X0,
                            const Rigid3& Z0, const RefineOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  RefineResult result;
  const auto fail = [&result](Status status, const std::string& message) {
    result.status = status;
    result.message = message;
    return result;
  };
  std::string error;
  if (!options.IsValid(&error)) return fail(Status::kInvalidOptions, error);
  if (!camera.IsValid(&error)) return fail(Status::kInvalidInput, error);
  Check check = CheckRigid(X0, "initial X");
  if (check.ok()) check = CheckRigid(Z0, "initial Z");
  if (check.ok()) check = CheckStations(target, stations);
  if (!check.ok()) return fail(check.status, check.message);

  const std::vector<Eigen::Vector3d> points = target.Points();
  const size_t n = stations.size();
  result.stations.resize(n);
  std::vector<int> with_points;
  for (size_t i = 0; i < n; ++i) {
    result.stations[i].num_points = static_cast<int>(stations[i].observation.size());
    result.stations[i].rms_px = kNaN;
    if (stations[i].observation.size() == 0) {
      result.stations[i].reason = "not detected";
    } else {
      with_points.push_back(static_cast<int>(i));
    }
  }
  if (with_points.size() < 3) {
    return fail(Status::kTooFewPairs, "refine: " + std::to_string(with_points.size()) +
                                          " stations with detected points; at least 3 needed");
  }
  // images[j] is station with_points[j].
  std::vector<ImagePoints> images;
  images.reserve(with_points.size());
  for (int i : with_points) images.push_back(Gather(points, stations[i]));

  Rigid3 X(ProjectToSO3(X0.rotation), X0.translation);
  Rigid3 Z(ProjectToSO3(Z0.rotation), Z0.translation);
  std::vector<double> dist = camera.dist;
  if (options.refine_distortion && dist.empty()) dist.assign(5, 0.0);  // k1 k2 p1 p2 k3 = 0
  const int nd = static_cast<int>(dist.size());
  Blocks blocks = MakeBlocks(options, nd);
  const int num_parameters = 12 + blocks.intrinsics_tangent + blocks.distortion_tangent;

  RefineParameters params = RefineParameters::From(X, Z, camera.K, dist);
  const auto evaluate = [&](bool jacobians) {
    std::vector<ImageLinearization> lin(images.size());
    for (size_t j = 0; j < images.size(); ++j) {
      lin[j] = LinearizeImage(setup, params.X(), params.Z(), params.K(), params.distortion,
                              images[j], jacobians);
    }
    return lin;
  };
  const auto all_in_front = [](const ImageLinearization& l) {
    return std::all_of(l.in_front.begin(), l.in_front.end(), [](bool b) { return b; });
  };

  // Stations the start puts behind the camera cannot enter the problem.
  std::vector<bool> used(images.size(), true);
  std::vector<ImageLinearization> lin = evaluate(false);
  int num_used = 0, points_used = 0;
  for (size_t j = 0; j < images.size(); ++j) {
    if (!all_in_front(lin[j])) {
      used[j] = false;
      result.stations[with_points[j]].reason =
          "the start (X0, Z0) puts target points behind the camera";
      continue;
    }
    ++num_used;
    points_used += static_cast<int>(images[j].pixels.size());
  }
  if (num_used < 3) {
    return fail(Status::kInvalidInput,
                "refine: the start (X0, Z0) puts the target behind the camera at " +
                    std::to_string(images.size() - num_used) + " of " +
                    std::to_string(images.size()) + " stations; fewer than 3 usable");
  }
  if (2 * points_used <= num_parameters) {
    return fail(Status::kTooFewPairs, "refine: " + std::to_string(points_used) +
                                          " points cannot determine " +
                                          std::to_string(num_parameters) + " parameters");
  }

  const auto residuals_of = [](const std::vector<ImageLinearization>& l) {
    std::vector<Eigen::VectorXd> r(l.size());
    for (size_t j = 0; j < l.size(); ++j) r[j] = l[j].residuals;
    return r;
  };
  double sigma = RobustSigma(residuals_of(lin), used, num_parameters, options.min_pixel_sigma);
  std::unique_ptr<ceres::LossFunction> loss;

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.function_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;

  for (int round = 1; round <= options.max_rounds; ++round) {
    result.rounds = round;
    std::vector<ImagePoints> round_images;
    for (size_t j = 0; j < images.size(); ++j) {
      if (used[j]) round_images.push_back(images[j]);
    }
    const double scale = options.loss_scale_sigmas * sigma;
    loss.reset();
    if (options.loss == RefineLoss::kHuber) loss = std::make_unique<ceres::HuberLoss>(scale);
    result.loss_scale_px = loss ? scale : 0.0;

    ReprojectionCache cache(setup, round_images, params);
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.evaluation_callback = &cache;
    ceres::Problem problem(problem_options);
    std::vector<double*> parameter_blocks = {params.x, params.z, params.intrinsics};
    if (nd > 0) parameter_blocks.push_back(params.distortion.data());
    for (size_t j = 0; j < round_images.size(); ++j) {
      for (int k = 0; k < static_cast<int>(round_images[j].pixels.size()); ++k) {
        problem.AddResidualBlock(new PointCost(cache, j, k, nd), loss.get(), parameter_blocks);
      }
    }
    problem.SetManifold(params.x, &blocks.rigid);
    problem.SetManifold(params.z, &blocks.rigid);
    if (!blocks.intrinsics_free) {
      problem.SetParameterBlockConstant(params.intrinsics);
    } else if (blocks.intrinsics) {
      problem.SetManifold(params.intrinsics, blocks.intrinsics.get());
    }
    if (nd > 0) {
      if (!blocks.distortion_free) {
        problem.SetParameterBlockConstant(params.distortion.data());
      } else if (blocks.distortion) {
        problem.SetManifold(params.distortion.data(), blocks.distortion.get());
      }
    }
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    if (summary.termination_type == ceres::FAILURE || !summary.IsSolutionUsable()) {
      return fail(Status::kNoConvergence, "refine: the solver failed: " + summary.message);
    }
    result.iterations += static_cast<int>(summary.iterations.size()) - 1;
    if (summary.termination_type == ceres::NO_CONVERGENCE) {
      result.warnings.push_back("refine: round " + std::to_string(round) + " stopped after " +
                                std::to_string(options.max_iterations) +
                                " iterations before converging");
    }

    // Statistics at the round's estimate, and the stations to leave out.
    lin = evaluate(false);
    sigma = RobustSigma(residuals_of(lin), used, num_parameters, options.min_pixel_sigma);
    std::vector<double> rms(images.size(), kNaN), used_rms;
    for (size_t j = 0; j < images.size(); ++j) {
      if (!all_in_front(lin[j])) continue;
      rms[j] = std::sqrt(lin[j].residuals.squaredNorm() / images[j].pixels.size());
      if (used[j]) used_rms.push_back(rms[j]);
    }
    const double median = Median(used_rms);
    std::vector<size_t> flagged;
    if (options.reject_outlier_stations && round < options.max_rounds) {
      for (size_t j = 0; j < images.size(); ++j) {
        if (!used[j]) continue;
        const double m = static_cast<double>(images[j].pixels.size());
        const double chi = sigma * std::sqrt(ChiSquareUpperQuantile(2.0 * m, options.outlier_probability) / m);
        if (rms[j] > std::max(options.outlier_median_factor * median, chi)) flagged.push_back(j);
      }
      const int remaining = num_used - static_cast<int>(flagged.size());
      if (!flagged.empty() && remaining < std::max(3, (num_used + 1) / 2)) {
        result.warnings.push_back(
            "refine: " + std::to_string(flagged.size()) + " of " + std::to_string(num_used) +
            " stations look like outliers; too many to leave out, all kept (the start, the "
            "robot poses or the camera model may be wrong)");
        flagged.clear();
      }
    }
    for (size_t j : flagged) {
      used[j] = false;
      --num_used;
      result.stations[with_points[j]].reason =
          Format("reprojection RMS %.3g px, %.3gx the median (%.3g px) of the used stations: left out",
                 rms[j], rms[j] / median, median) +
          " in round " + std::to_string(round);
    }
    const double new_scale = options.loss_scale_sigmas * sigma;
    const bool scale_settled = !loss || (new_scale > 0.8 * scale && new_scale < 1.25 * scale);
    if (flagged.empty() && scale_settled) break;
  }

  // The final estimate and its report.
  result.X = params.X();
  result.Z = params.Z();
  result.camera = camera;
  result.camera.K = params.K();
  result.camera.dist = params.distortion;
  if (!result.camera.IsValid(&error)) {
    return fail(Status::kNoConvergence, "refine: the refined camera is not valid (" + error + ")");
  }
  lin = evaluate(options.compute_uncertainty);
  double sum_squares = 0.0;
  result.used_stations = 0;
  result.used_points = 0;
  for (size_t j = 0; j < images.size(); ++j) {
    StationRefinement& s = result.stations[with_points[j]];
    s.used = used[j];
    if (all_in_front(lin[j])) {
      s.rms_px = std::sqrt(lin[j].residuals.squaredNorm() / images[j].pixels.size());
    }
    if (!used[j]) continue;
    ++result.used_stations;
    result.used_points += static_cast<int>(images[j].pixels.size());
    sum_squares += lin[j].residuals.squaredNorm();
  }
  result.rms_px = std::sqrt(sum_squares / result.used_points);
  const int dof = 2 * result.used_points - num_parameters;
  result.pixel_sigma = std::sqrt(sum_squares / dof);
  result.robust_pixel_sigma = sigma;

  if (options.compute_uncertainty) {
    // H = J^T J over the used points, tangent parameters (w_X, v_X, w_Z,
    // v_Z, free intrinsics, free distortion).
    const Eigen::MatrixXd P_int =
        blocks.intrinsics_free ? AmbientFromTangent(blocks.intrinsics.get(), params.intrinsics, 4)
                               : Eigen::MatrixXd(4, 0);
    const Eigen::MatrixXd P_dist =
        blocks.distortion_free
            ? AmbientFromTangent(blocks.distortion.get(), params.distortion.data(), nd)
            : Eigen::MatrixXd(nd, 0);
    const int p = num_parameters;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p, p);
    for (size_t j = 0; j < images.size(); ++j) {
      if (!used[j]) continue;
      Eigen::MatrixXd J(lin[j].residuals.size(), p);
      J.leftCols<12>() = lin[j].pose;
      J.middleCols(12, P_int.cols()) = lin[j].intrinsics * P_int;
      J.rightCols(P_dist.cols()) = lin[j].distortion * P_dist;
      H.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
    }
    H = H.selfadjointView<Eigen::Lower>();
    const InformationInverse<Eigen::Dynamic> inverse = InvertInformation<Eigen::Dynamic>(H);
    if (!inverse.singular) {
      const Eigen::MatrixXd C = (sum_squares / dof) * inverse.covariance;
      Uncertainty u;
      u.covariance = C.topLeftCorner<12, 12>();
      result.uncertainty = u;
      if (p > 12) {
        Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4 + nd, p - 12);
        A.topLeftCorner(4, P_int.cols()) = P_int;
        A.bottomRightCorner(nd, P_dist.cols()) = P_dist;
        result.camera_covariance = A * C.bottomRightCorner(p - 12, p - 12) * A.transpose();
      }
    } else {
      result.warnings.push_back(
          "refine: no uncertainty: the images do not determine X, Z and the free intrinsics "
          "(singular information matrix)");
    }
  }
  result.status = Status::kOk;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

namespace {

// PredictPixels without the checks.
std::vector<Eigen::Vector2d> Predict(CameraSetup setup, const std::vector<Eigen::Vector3d>& points,
                                     const CameraModel& camera, const Rigid3& X, const Rigid3& Z,
                                     const Rigid3& base_from_flange, const std::vector<int>& ids) {
  std::vector<Eigen::Vector3d> selected;
  selected.reserve(ids.size());
  for (int id : ids) selected.push_back(points[id]);
  return ProjectPoints(camera, CameraFromTarget(setup, X, Z, base_from_flange), selected);
}

}  // namespace

StatusOr<std::vector<Eigen::Vector2d>> PredictPixels(CameraSetup setup, const Target& target,
                                                     const CameraModel& camera, const Rigid3& X,
                                                     const Rigid3& Z,
                                                     const Rigid3& base_from_flange,
                                                     const std::vector<int>& ids) {
  std::string error;
  if (!target.IsValid(&error) || !camera.IsValid(&error)) {
    return Check::Fail(Status::kInvalidInput, error);
  }
  Check check = CheckRigid(X, "X");
  if (check.ok()) check = CheckRigid(Z, "Z");
  if (check.ok()) check = CheckRigid(base_from_flange, "base_from_flange");
  if (!check.ok()) return check;
  const int n = target.NumPoints();
  for (int id : ids) {
    if (id < 0 || id >= n) {
      return Check::Fail(Status::kInvalidInput, "predict: id " + std::to_string(id) +
                                                    " is outside the target (" +
                                                    std::to_string(n) + " points)");
    }
  }
  return Predict(setup, target.Points(), camera, X, Z, base_from_flange, ids);
}

CrossValidationResult CrossValidate(CameraSetup setup, const Target& target,
                                    const std::vector<StationObservation>& stations,
                                    const FitFunction& fit,
                                    const CrossValidationOptions& options) {
  CrossValidationResult result;
  std::string error;
  if (!options.IsValid(&error)) {
    result.status = Status::kInvalidOptions;
    result.message = error;
    return result;
  }
  const Check check = CheckStations(target, stations);
  if (!check.ok()) {
    result.status = check.status;
    result.message = check.message;
    return result;
  }
  if (!fit) {
    result.message = "cross-validation: no fit function";
    return result;
  }
  std::vector<int> with_points;
  for (size_t i = 0; i < stations.size(); ++i) {
    if (stations[i].observation.size() > 0) with_points.push_back(static_cast<int>(i));
  }
  if (static_cast<int>(with_points.size()) < options.folds) {
    result.status = Status::kTooFewPairs;
    result.message = "cross-validation: " + std::to_string(with_points.size()) +
                     " stations with detected points for " + std::to_string(options.folds) +
                     " folds";
    return result;
  }

  // Fisher-Yates with the platform-independent Rng, then dealt round-robin.
  std::vector<int> order = with_points;
  Rng rng(options.seed);
  for (size_t i = order.size(); i > 1; --i) {
    const size_t j = std::min(i - 1, static_cast<size_t>(rng.Uniform() * static_cast<double>(i)));
    std::swap(order[i - 1], order[j]);
  }
  const int K = options.folds;
  result.folds.resize(K);
  for (size_t p = 0; p < order.size(); ++p) result.folds[p % K].held_out.push_back(order[p]);

  const std::vector<Eigen::Vector3d> points = target.Points();
  result.station_rms_px.assign(stations.size(), kNaN);
  double total = 0.0;
  result.status = Status::kOk;
  for (int f = 0; f < K; ++f) {
    CrossValidationFold& fold = result.folds[f];
    std::sort(fold.held_out.begin(), fold.held_out.end());
    std::vector<int> training;
    for (int i : with_points) {
      if (!std::binary_search(fold.held_out.begin(), fold.held_out.end(), i)) training.push_back(i);
    }
    fold.rms_px = kNaN;
    const StatusOr<FittedCalibration> fitted = fit(training);
    std::string camera_error;
    if (fitted.ok() && !fitted.value.camera.IsValid(&camera_error)) {
      fold.message = "the fit returned an invalid " + camera_error;
    } else if (!fitted.ok()) {
      fold.message = fitted.check.message;
    } else {
      fold.ok = true;
    }
    if (!fold.ok) {
      if (result.ok()) {
        result.status = fitted.ok() ? Status::kInvalidInput : fitted.check.status;
        result.message = "cross-validation: fold " + std::to_string(f) + ": " + fold.message;
      }
      continue;
    }
    double fold_sum = 0.0;
    for (int i : fold.held_out) {
      const TargetObservation& o = stations[i].observation;
      const std::vector<Eigen::Vector2d> predicted =
          Predict(setup, points, fitted.value.camera, fitted.value.X, fitted.value.Z,
                  stations[i].base_from_flange, o.ids);
      double sum = 0.0;
      for (size_t k = 0; k < o.size(); ++k) sum += (predicted[k] - o.pixels[k]).squaredNorm();
      result.station_rms_px[i] = std::sqrt(sum / o.size());
      fold_sum += sum;
      fold.num_points += static_cast<int>(o.size());
    }
    fold.rms_px = std::sqrt(fold_sum / fold.num_points);
    total += fold_sum;
    result.num_points += fold.num_points;
  }
  result.rms_px = result.num_points > 0 ? std::sqrt(total / result.num_points) : kNaN;
  return result;
}

}  // namespace axzb
