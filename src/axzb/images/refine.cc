#include "axzb/images/refine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include <Eigen/QR>
#include <ceres/ceres.h>

#include "axzb/core/problem.h"
#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/images/internal/refine_core.h"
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
  std::string sub;
  if (!observability.IsValid(&sub) || !motion.IsValid(&sub)) return fail(sub);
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

// The manifolds of the camera's blocks and the sizes of their tangents.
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

bool AllInFront(const ImageLinearization& l) {
  return std::all_of(l.in_front.begin(), l.in_front.end(), [](bool b) { return b; });
}

// One refinement: the images (of the stations with points), the parameter
// blocks, which stations the current round uses.
struct Refinement {
  Refinement(CameraSetup s, const RefineOptions& o) : setup(s), options(o) {}
  CameraSetup setup;
  const RefineOptions& options;
  std::vector<int> with_points;    // image j is station with_points[j]
  std::vector<ImagePoints> images;
  RefineParameters params;
  Blocks blocks;
  int nd = 0;
  int num_parameters = 0;
  std::vector<bool> used;  // per image

  std::vector<ImageLinearization> Linearize(bool jacobians) const {
    std::vector<ImageLinearization> lin(images.size());
    for (size_t j = 0; j < images.size(); ++j) {
      lin[j] = LinearizeImage(setup, params.X(), params.Z(), params.K(), params.distortion, images[j],
                              jacobians);
    }
    return lin;
  }
  int NumUsed() const { return static_cast<int>(std::count(used.begin(), used.end(), true)); }
  int PointsUsed() const {
    int m = 0;
    for (size_t j = 0; j < images.size(); ++j) m += used[j] ? static_cast<int>(images[j].pixels.size()) : 0;
    return m;
  }
};

// The robust pixel sigma of the header over the used stations' residuals.
double RobustSigma(const std::vector<ImageLinearization>& lin, const std::vector<bool>& used,
                   int num_parameters, double floor) {
  std::vector<double> a;
  for (size_t j = 0; j < lin.size(); ++j) {
    if (!used[j]) continue;
    for (Eigen::Index k = 0; k < lin[j].residuals.size(); ++k) a.push_back(std::abs(lin[j].residuals(k)));
  }
  const double n = static_cast<double>(a.size());
  const double mad = 1.482602218505602 * Median(std::move(a));
  return std::max(floor, mad * std::sqrt(n / std::max(1.0, n - num_parameters)));
}

// Why the flange rotations of the images flagged in `use` leave X and Z
// undetermined (MotionReason), empty when they do not.
std::string MotionReasonOf(const Refinement& r, const std::vector<bool>& use) {
  std::vector<Eigen::Matrix3d> rotations;
  for (size_t j = 0; j < r.images.size(); ++j) {
    if (use[j]) rotations.push_back(r.images[j].base_from_flange.rotation);
  }
  return MotionReason(SummarizeMotion(rotations, r.options.motion), r.options.motion);
}

// One round: Levenberg-Marquardt on the used images with the loss at
// `scale` px; the parameters move in place.
ceres::Solver::Summary SolveRound(Refinement& r, double scale) {
  std::vector<ImagePoints> round_images;
  for (size_t j = 0; j < r.images.size(); ++j) {
    if (r.used[j]) round_images.push_back(r.images[j]);
  }
  std::unique_ptr<ceres::LossFunction> loss;
  if (r.options.loss == RefineLoss::kHuber) loss = std::make_unique<ceres::HuberLoss>(scale);

  ReprojectionCache cache(r.setup, round_images, r.params);
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.evaluation_callback = &cache;
  ceres::Problem problem(problem_options);
  std::vector<double*> parameter_blocks = {r.params.x, r.params.z, r.params.intrinsics};
  if (r.nd > 0) parameter_blocks.push_back(r.params.distortion.data());
  for (size_t j = 0; j < round_images.size(); ++j) {
    for (int k = 0; k < static_cast<int>(round_images[j].pixels.size()); ++k) {
      problem.AddResidualBlock(new PointCost(cache, j, k, r.nd), loss.get(), parameter_blocks);
    }
  }
  problem.SetManifold(r.params.x, &r.blocks.rigid);
  problem.SetManifold(r.params.z, &r.blocks.rigid);
  if (!r.blocks.intrinsics_free) {
    problem.SetParameterBlockConstant(r.params.intrinsics);
  } else if (r.blocks.intrinsics) {
    problem.SetManifold(r.params.intrinsics, r.blocks.intrinsics.get());
  }
  if (r.nd > 0) {
    if (!r.blocks.distortion_free) {
      problem.SetParameterBlockConstant(r.params.distortion.data());
    } else if (r.blocks.distortion) {
      problem.SetManifold(r.params.distortion.data(), r.blocks.distortion.get());
    }
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = r.options.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.jacobi_scaling = true;
  solver_options.function_tolerance = 1e-10;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  return summary;
}

// The next round's stations by the outlier rule of the header, judged on
// every image with points; `warnings` gets why a rejection was withheld.
std::vector<bool> NextUsed(const Refinement& r, const std::vector<ImageLinearization>& lin,
                           const std::vector<double>& rms, double sigma, std::string* warning,
                           std::vector<std::string>* reasons, int round) {
  const RefineOptions& o = r.options;
  std::vector<double> used_rms;
  std::vector<bool> in_front(r.images.size());
  for (size_t j = 0; j < r.images.size(); ++j) {
    in_front[j] = AllInFront(lin[j]);
    if (r.used[j] && in_front[j]) used_rms.push_back(rms[j]);
  }
  const double median = Median(used_rms);
  std::vector<bool> next = in_front;
  for (size_t j = 0; j < r.images.size(); ++j) {
    if (!in_front[j]) {
      (*reasons)[j] = "the estimate of round " + std::to_string(round) + " puts target points behind the camera";
      continue;
    }
    const double m = static_cast<double>(r.images[j].pixels.size());
    const double chi = sigma * std::sqrt(ChiSquareUpperQuantile(2.0 * m, o.outlier_probability) / m);
    if (o.reject_outlier_stations && rms[j] > std::max(o.outlier_median_factor * median, chi)) {
      next[j] = false;
      (*reasons)[j] =
          Format("reprojection RMS %.3g px, %.3gx the median (%.3g px) of the used stations: left out",
                 rms[j], rms[j] / median, median) +
          " in round " + std::to_string(round);
    }
  }
  const int n = static_cast<int>(r.images.size());
  const int kept = static_cast<int>(std::count(next.begin(), next.end(), true));
  const int front = static_cast<int>(std::count(in_front.begin(), in_front.end(), true));
  if (kept == front) return next;
  if (kept < std::max(3, (n + 1) / 2)) {
    *warning = "refine: " + std::to_string(front - kept) + " of " + std::to_string(front) +
               " stations look like outliers; too many to leave out, all kept (the robot poses or "
               "the camera model may be wrong)";
    return in_front;
  }
  const std::string reason = MotionReasonOf(r, next);
  if (!reason.empty() && MotionReasonOf(r, in_front).empty()) {
    *warning = "refine: " + std::to_string(front - kept) + " of " + std::to_string(front) +
               " stations look like outliers, but without them " + reason + ": all kept";
    return in_front;
  }
  return next;
}

// H = J^T J over the used points, tangent parameters (w_X, v_X, w_Z, v_Z,
// free intrinsics, free distortion), and the ambient-from-tangent maps of
// the camera's blocks.
struct Linearized {
  Eigen::MatrixXd H;
  Eigen::MatrixXd P_int, P_dist;
};

// An image's d r / d (tangent parameters).
Eigen::MatrixXd ImageJacobian(const ImageLinearization& l, const Eigen::MatrixXd& P_int,
                              const Eigen::MatrixXd& P_dist) {
  Eigen::MatrixXd J(l.residuals.size(), 12 + P_int.cols() + P_dist.cols());
  J.leftCols<12>() = l.pose;
  J.middleCols(12, P_int.cols()) = l.intrinsics * P_int;
  J.rightCols(P_dist.cols()) = l.distortion * P_dist;
  return J;
}

// The ambient-from-tangent maps of the camera's free blocks.
void CameraMaps(const Refinement& r, const Blocks& blocks, Eigen::MatrixXd* P_int, Eigen::MatrixXd* P_dist) {
  *P_int = blocks.intrinsics_free ? AmbientFromTangent(blocks.intrinsics.get(), r.params.intrinsics, 4)
                                  : Eigen::MatrixXd(4, 0);
  *P_dist = blocks.distortion_free
                ? AmbientFromTangent(blocks.distortion.get(), r.params.distortion.data(), r.nd)
                : Eigen::MatrixXd(r.nd, 0);
}

Linearized Information(const Refinement& r, const std::vector<ImageLinearization>& lin) {
  Linearized out;
  CameraMaps(r, r.blocks, &out.P_int, &out.P_dist);
  const int p = r.num_parameters;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p, p);
  for (size_t j = 0; j < r.images.size(); ++j) {
    if (!r.used[j]) continue;
    const Eigen::MatrixXd J = ImageJacobian(lin[j], out.P_int, out.P_dist);
    H.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
  }
  out.H = H.selfadjointView<Eigen::Lower>();
  return out;
}

// A symmetric positive semidefinite matrix's pseudo-inverse (eigenvalues
// below 1e-12 of the largest dropped).
Eigen::MatrixXd PseudoInverse(const Eigen::MatrixXd& S) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);
  const double top = eig.eigenvalues().size() ? eig.eigenvalues().maxCoeff() : 0.0;
  Eigen::VectorXd inv = eig.eigenvalues();
  for (Eigen::Index k = 0; k < inv.size(); ++k) inv(k) = inv(k) > 1e-12 * top ? 1.0 / inv(k) : 0.0;
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

// The covariance of the free parameters with the error of the held
// camera parameters that calibrateCamera estimated propagated (header);
// nullopt when nothing is held or A is singular.
std::optional<Eigen::MatrixXd> PropagatedCovariance(const Refinement& r,
                                                    const std::vector<ImageLinearization>& lin,
                                                    const Linearized& L, double sigma2) {
  RefineOptions all = r.options;
  all.refine_intrinsics = true;
  all.refine_distortion = true;
  const Blocks k_blocks = MakeBlocks(all, r.nd);
  Eigen::MatrixXd K_int, K_dist;
  CameraMaps(r, k_blocks, &K_int, &K_dist);
  const int qi = static_cast<int>(K_int.cols()), q = qi + static_cast<int>(K_dist.cols());
  std::vector<int> held;
  for (int k = 0; k < q; ++k) {
    if ((k < qi && !r.blocks.intrinsics_free) || (k >= qi && !r.blocks.distortion_free)) held.push_back(k);
  }
  if (held.empty()) return std::nullopt;
  const InformationInverse<Eigen::Dynamic> A_inverse = InvertInformation<Eigen::Dynamic>(L.H);
  if (A_inverse.singular) return std::nullopt;
  const int p = r.num_parameters;
  const int camera_block = r.setup == CameraSetup::kEyeInHand ? 0 : 6;  // X or Z moves the camera
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(q, q), M = Eigen::MatrixXd::Zero(p, q), Hk = Eigen::MatrixXd::Zero(p, q);
  for (size_t j = 0; j < r.images.size(); ++j) {
    if (!r.used[j]) continue;
    const Eigen::MatrixXd J = ImageJacobian(lin[j], L.P_int, L.P_dist);
    Eigen::MatrixXd Jk(J.rows(), q);
    Jk.leftCols(qi) = lin[j].intrinsics * K_int;
    Jk.rightCols(q - qi) = lin[j].distortion * K_dist;
    const Eigen::MatrixXd Jp = lin[j].pose.middleCols(camera_block, 6);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Jp);
    const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(Jp.rows(), 6);
    const Eigen::MatrixXd PJk = Jk - Q * (Q.transpose() * Jk);
    B += Jk.transpose() * PJk;
    M += J.transpose() * PJk;
    Hk += J.transpose() * Jk;
  }
  const Eigen::MatrixXd B_inverse = PseudoInverse(0.5 * (B + B.transpose()));
  const int h = static_cast<int>(held.size());
  Eigen::MatrixXd H_th(p, h), Binv_hh(h, h), Binv_kh(q, h);
  for (int a = 0; a < h; ++a) {
    H_th.col(a) = Hk.col(held[a]);
    Binv_kh.col(a) = B_inverse.col(held[a]);
    for (int b = 0; b < h; ++b) Binv_hh(a, b) = B_inverse(held[a], held[b]);
  }
  const Eigen::MatrixXd cross = M * Binv_kh * H_th.transpose();
  const Eigen::MatrixXd inner = L.H + H_th * Binv_hh * H_th.transpose() + cross + cross.transpose();
  const Eigen::MatrixXd C = sigma2 * A_inverse.covariance * inner * A_inverse.covariance;
  return Eigen::MatrixXd(0.5 * (C + C.transpose()));
}

// The marginal covariance of (w_X, v_X, w_Z, v_Z) from F, also when only
// the nuisance parameters are undetermined (header); nullopt otherwise.
std::optional<Eigen::Matrix<double, 12, 12>> MarginalCovariance(const Eigen::MatrixXd& F) {
  const InformationInverse<Eigen::Dynamic> inverse = InvertInformation<Eigen::Dynamic>(F);
  if (!inverse.singular) return Eigen::Matrix<double, 12, 12>(inverse.covariance.topLeftCorner<12, 12>());
  const int q = static_cast<int>(F.rows()) - 12;
  if (q <= 0) return std::nullopt;
  const Eigen::MatrixXd Fnn = F.bottomRightCorner(q, q);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Fnn);
  const double top = eig.eigenvalues().maxCoeff();
  Eigen::VectorXd inv = eig.eigenvalues();
  for (int k = 0; k < q; ++k) inv(k) = inv(k) > 1e-12 * top ? 1.0 / inv(k) : 0.0;
  const Eigen::MatrixXd pinv = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  const Eigen::Matrix<double, 12, 12> schur =
      F.topLeftCorner<12, 12>() - F.topRightCorner(12, q) * pinv * F.bottomLeftCorner(q, 12);
  const InformationInverse<12> marginal = InvertInformation<12>(schur);
  if (marginal.singular) return std::nullopt;
  return marginal.covariance;
}

// The scene's size: CharacteristicLength of the pairs (A_i, B_i) the
// estimate predicts at the used stations.
double SceneLength(const Refinement& r) {
  std::vector<PosePair> pairs;
  for (size_t j = 0; j < r.images.size(); ++j) {
    if (!r.used[j]) continue;
    const Rigid3& B = r.images[j].base_from_flange;
    pairs.push_back({PoseA(r.setup, CameraFromTarget(r.setup, r.params.X(), r.params.Z(), B)), B});
  }
  return CharacteristicLength(pairs);
}

// Uncertainty and observability at the final estimate (header); the
// result's status becomes kDegenerate when X or Z is not determined.
void Assess(const Refinement& r, const std::vector<ImageLinearization>& lin, double sigma2,
            RefineResult& result) {
  const Linearized L = Information(r, lin);
  Eigen::MatrixXd F = L.H / std::max(sigma2, 1e-300);
  // With held parameters from calibrateCamera, the covariance that counts
  // their error, and its information.
  std::optional<Eigen::MatrixXd> propagated;
  if (r.options.camera_from_these_images) propagated = PropagatedCovariance(r, lin, L, sigma2);
  if (propagated) {
    const InformationInverse<Eigen::Dynamic> inverse = InvertInformation<Eigen::Dynamic>(*propagated);
    if (inverse.singular) {
      propagated.reset();
    } else {
      F = inverse.covariance;
    }
  }
  result.scene_length = SceneLength(r);
  result.observability = AssessObservability(F, result.scene_length, r.options.observability);
  if (r.options.check_observability && !result.observability.determined()) {
    const std::string text = DescribeUndetermined(result.observability.undetermined.front(),
                                                  result.scene_length, SetupFrames(r.setup),
                                                  MotionReasonOf(r, r.used));
    result.status = Status::kDegenerate;
    result.message = "refine: " + text;
    return;
  }
  if (!r.options.compute_uncertainty) return;
  const int p = r.num_parameters;
  Eigen::MatrixXd camera_block;  // of the tangent parameters after X and Z
  if (propagated) {
    Uncertainty u;
    u.covariance = propagated->topLeftCorner<12, 12>();
    result.uncertainty = u;
    if (p > 12) camera_block = propagated->bottomRightCorner(p - 12, p - 12);
  } else {
    const std::optional<Eigen::Matrix<double, 12, 12>> C = MarginalCovariance(F);
    if (!C) {
      result.warnings.push_back(
          "refine: no uncertainty: the images do not determine X, Z and the free intrinsics "
          "(singular information matrix)");
      return;
    }
    Uncertainty u;
    u.covariance = *C;
    result.uncertainty = u;
    if (p == 12) return;
    const InformationInverse<Eigen::Dynamic> inverse = InvertInformation<Eigen::Dynamic>(F);
    if (inverse.singular) {
      result.warnings.push_back(
          "refine: the images do not determine every free intrinsic (singular information "
          "matrix outside X and Z): no covariance of the camera; hold the camera or its distortion");
      return;
    }
    camera_block = inverse.covariance.bottomRightCorner(p - 12, p - 12);
  }
  if (p == 12) return;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4 + r.nd, p - 12);
  A.topLeftCorner(4, L.P_int.cols()) = L.P_int;
  A.bottomRightCorner(r.nd, L.P_dist.cols()) = L.P_dist;
  result.camera_covariance = A * camera_block * A.transpose();
}

// The images of the stations with points, the parameter blocks, and the
// stations of the first round (not those the start puts behind the
// camera: they cannot enter it). `reasons` has one entry per image.
Check Prepare(Refinement& r, const std::vector<Eigen::Vector3d>& points, const CameraModel& camera,
              const std::vector<StationObservation>& stations, const Rigid3& X0, const Rigid3& Z0,
              RefineResult& result, std::vector<std::string>& reasons) {
  const RefineOptions& options = r.options;
  result.stations.resize(stations.size());
  for (size_t i = 0; i < stations.size(); ++i) {
    result.stations[i].num_points = static_cast<int>(stations[i].observation.size());
    result.stations[i].rms_px = kNaN;
    if (stations[i].observation.size() == 0) {
      result.stations[i].reason = "not detected";
    } else {
      r.with_points.push_back(static_cast<int>(i));
      r.images.push_back(Gather(points, stations[i]));
    }
  }
  if (r.with_points.size() < 3) {
    return Failure(Status::kTooFewPairs, "refine: " + std::to_string(r.with_points.size()) +
                                             " stations with detected points; at least 3 needed");
  }
  std::vector<double> dist = camera.dist;
  if (options.refine_distortion && dist.empty()) dist.assign(5, 0.0);  // k1 k2 p1 p2 k3 = 0
  r.nd = static_cast<int>(dist.size());
  r.blocks = MakeBlocks(options, r.nd);
  r.num_parameters = 12 + r.blocks.intrinsics_tangent + r.blocks.distortion_tangent;
  r.params = RefineParameters::From(Rigid3(ProjectToSO3(X0.rotation), X0.translation),
                                    Rigid3(ProjectToSO3(Z0.rotation), Z0.translation), camera.K, dist);
  const std::vector<ImageLinearization> lin = r.Linearize(false);
  r.used.assign(r.images.size(), true);
  reasons.assign(r.images.size(), "");
  for (size_t j = 0; j < r.images.size(); ++j) {
    if (!AllInFront(lin[j])) {
      r.used[j] = false;
      reasons[j] = "the start (X0, Z0) puts target points behind the camera";
    }
  }
  if (r.NumUsed() < 3) {
    return Failure(Status::kInvalidInput,
                   "refine: the start (X0, Z0) puts the target behind the camera at " +
                       std::to_string(r.images.size() - r.NumUsed()) + " of " +
                       std::to_string(r.images.size()) + " stations; fewer than 3 usable");
  }
  if (2 * r.PointsUsed() <= r.num_parameters) {
    return Failure(Status::kTooFewPairs, "refine: " + std::to_string(r.PointsUsed()) +
                                             " points cannot determine " +
                                             std::to_string(r.num_parameters) + " parameters");
  }
  return Check::Ok();
}

// The solve-and-judge rounds of the header. A round that does not
// converge ends them, with the result's status kNoConvergence; a failure
// of the solver or every station behind the camera is returned. `sigma`
// is the robust pixel sigma, at the start and then at each estimate.
Check Rounds(Refinement& r, RefineResult& result, std::vector<std::string>& reasons, double& sigma) {
  const RefineOptions& options = r.options;
  result.converged = true;
  for (int round = 1; round <= options.max_rounds; ++round) {
    result.rounds = round;
    const double scale = options.loss_scale_sigmas * sigma;
    result.loss_scale_px = options.loss == RefineLoss::kHuber ? scale : 0.0;
    const ceres::Solver::Summary summary = SolveRound(r, scale);
    result.iterations += static_cast<int>(summary.iterations.size()) - 1;
    if (summary.termination_type == ceres::FAILURE || !summary.IsSolutionUsable()) {
      return Failure(Status::kNoConvergence, "refine: the solver failed: " + summary.message);
    }
    if (summary.termination_type != ceres::CONVERGENCE) {
      result.converged = false;
      result.status = Status::kNoConvergence;
      result.message = "refine: round " + std::to_string(round) + " did not converge in " +
                       std::to_string(options.max_iterations) +
                       " iterations (the stations may not determine X and Z, or the start is far off)";
      return Check::Ok();
    }
    // Statistics at the round's estimate, and the stations of the next.
    const std::vector<ImageLinearization> lin = r.Linearize(false);
    sigma = RobustSigma(lin, r.used, r.num_parameters, options.min_pixel_sigma);
    if (round == options.max_rounds) break;
    std::vector<double> rms(r.images.size(), kNaN);
    for (size_t j = 0; j < r.images.size(); ++j) {
      if (AllInFront(lin[j])) rms[j] = std::sqrt(lin[j].residuals.squaredNorm() / r.images[j].pixels.size());
    }
    std::string warning;
    std::vector<std::string> next_reasons(r.images.size());
    const std::vector<bool> next = NextUsed(r, lin, rms, sigma, &warning, &next_reasons, round);
    const int kept = static_cast<int>(std::count(next.begin(), next.end(), true));
    if (kept < 3) {
      return Failure(Status::kInvalidInput, "refine: the estimate of round " + std::to_string(round) +
                                                " puts the target behind the camera at all but " +
                                                std::to_string(kept) + " stations");
    }
    if (!warning.empty()) result.warnings.push_back(warning);
    const double new_scale = options.loss_scale_sigmas * sigma;
    const bool scale_settled =
        options.loss != RefineLoss::kHuber || (new_scale > 0.8 * scale && new_scale < 1.25 * scale);
    const bool same = next == r.used;
    r.used = next;
    for (size_t j = 0; j < r.images.size(); ++j) reasons[j] = next[j] ? "" : next_reasons[j];
    if (same && scale_settled) break;
  }
  return Check::Ok();
}

// The final estimate, per station and overall, and (converged) its
// uncertainty and observability.
Check ReportRefinement(const Refinement& r, const CameraModel& camera, const std::vector<std::string>& reasons,
                       double sigma, RefineResult& result) {
  const RefineOptions& options = r.options;
  result.X = r.params.X();
  result.Z = r.params.Z();
  result.camera = camera;
  result.camera.K = r.params.K();
  result.camera.dist = r.params.distortion;
  std::string error;
  if (!result.camera.IsValid(&error)) {
    return Failure(Status::kNoConvergence, "refine: the refined camera is not valid (" + error + ")");
  }
  const bool jacobians = options.compute_uncertainty || options.check_observability;
  const std::vector<ImageLinearization> lin = r.Linearize(jacobians);
  double sum_squares = 0.0;
  for (size_t j = 0; j < r.images.size(); ++j) {
    StationRefinement& s = result.stations[r.with_points[j]];
    s.used = r.used[j];
    s.reason = reasons[j];
    if (AllInFront(lin[j])) s.rms_px = std::sqrt(lin[j].residuals.squaredNorm() / r.images[j].pixels.size());
    if (!r.used[j]) continue;
    ++result.used_stations;
    result.used_points += static_cast<int>(r.images[j].pixels.size());
    sum_squares += lin[j].residuals.squaredNorm();
  }
  result.rms_px = std::sqrt(sum_squares / result.used_points);
  const int dof = std::max(1, 2 * result.used_points - r.num_parameters);
  result.pixel_sigma = std::sqrt(sum_squares / dof);
  result.robust_pixel_sigma = sigma;
  if (result.converged) {
    result.status = Status::kOk;
    if (jacobians) Assess(r, lin, sum_squares / dof, result);
  }
  return Check::Ok();
}

}  // namespace

namespace internal {

RefineResult RefineCore(CameraSetup setup, const std::vector<Eigen::Vector3d>& points,
                        const CameraModel& camera, const std::vector<StationObservation>& stations,
                        const Rigid3& X0, const Rigid3& Z0, const RefineOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  RefineResult result;
  Refinement r(setup, options);
  std::vector<std::string> reasons;
  Check check = Prepare(r, points, camera, stations, X0, Z0, result, reasons);
  if (!check.ok()) return check;
  double sigma = RobustSigma(r.Linearize(false), r.used, r.num_parameters, options.min_pixel_sigma);
  check = Rounds(r, result, reasons, sigma);
  if (check.ok()) check = ReportRefinement(r, camera, reasons, sigma, result);
  if (!check.ok()) return check;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

std::vector<Eigen::Vector2d> PredictCore(CameraSetup setup, const std::vector<Eigen::Vector3d>& points,
                                         const CameraModel& camera, const Rigid3& X, const Rigid3& Z,
                                         const Rigid3& base_from_flange, const std::vector<int>& ids) {
  std::vector<Eigen::Vector3d> selected;
  selected.reserve(ids.size());
  for (int id : ids) selected.push_back(points[id]);
  return ProjectPoints(camera, CameraFromTarget(setup, X, Z, base_from_flange), selected);
}

double RobustImageCost(CameraSetup setup, const std::vector<Eigen::Vector3d>& points,
                       const CameraModel& camera, const std::vector<StationObservation>& stations,
                       const Rigid3& X, const Rigid3& Z, double scale_px) {
  const double s2 = scale_px * scale_px;
  double cost = 0.0;
  for (const StationObservation& station : stations) {
    const TargetObservation& o = station.observation;
    if (o.size() == 0) continue;
    const Rigid3 camera_from_target = CameraFromTarget(setup, X, Z, station.base_from_flange);
    const std::vector<Eigen::Vector2d> predicted =
        PredictCore(setup, points, camera, X, Z, station.base_from_flange, o.ids);
    for (size_t k = 0; k < o.size(); ++k) {
      const bool front = (camera_from_target * points[o.ids[k]]).z() > 0.0 && predicted[k].allFinite();
      const double e2 = front ? (predicted[k] - o.pixels[k]).squaredNorm() : 1e4 * s2;
      cost += s2 * std::log1p(std::min(e2, 1e4 * s2) / s2);
    }
  }
  return cost;
}

std::vector<std::vector<int>> DealFolds(const std::vector<int>& with_points, int folds, uint64_t seed) {
  // Fisher-Yates with the platform-independent Rng, then dealt round-robin.
  std::vector<int> order = with_points;
  Rng rng(seed);
  for (size_t i = order.size(); i > 1; --i) {
    const size_t j = std::min(i - 1, static_cast<size_t>(rng.Uniform() * static_cast<double>(i)));
    std::swap(order[i - 1], order[j]);
  }
  std::vector<std::vector<int>> out(folds);
  for (size_t p = 0; p < order.size(); ++p) out[p % folds].push_back(order[p]);
  for (std::vector<int>& f : out) std::sort(f.begin(), f.end());
  return out;
}

CrossValidationResult CrossValidateCore(CameraSetup setup, const std::vector<Eigen::Vector3d>& points,
                                        const std::vector<StationObservation>& stations,
                                        const FitFunction& fit, const CrossValidationOptions& options) {
  CrossValidationResult result;
  std::vector<int> with_points;
  for (size_t i = 0; i < stations.size(); ++i) {
    if (stations[i].observation.size() > 0) with_points.push_back(static_cast<int>(i));
  }
  if (static_cast<int>(with_points.size()) < options.folds) {
    return Failure(Status::kTooFewPairs, "cross-validation: " + std::to_string(with_points.size()) +
                                             " stations with detected points for " +
                                             std::to_string(options.folds) + " folds");
  }
  const int K = options.folds;
  const std::vector<std::vector<int>> dealt = DealFolds(with_points, K, options.seed);
  result.folds.resize(K);
  result.station_rms_px.assign(stations.size(), kNaN);
  double total = 0.0;
  result.status = Status::kOk;
  for (int f = 0; f < K; ++f) {
    CrossValidationFold& fold = result.folds[f];
    fold.held_out = dealt[f];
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
          PredictCore(setup, points, fitted.value.camera, fitted.value.X, fitted.value.Z,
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

}  // namespace internal

RefineResult RefineOnImages(CameraSetup setup, const Target& target, const CameraModel& camera,
                            const std::vector<StationObservation>& stations, const Rigid3& X0,
                            const Rigid3& Z0, const RefineOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Failure(Status::kInvalidOptions, error);
  if (!camera.IsValid(&error)) return Failure(Status::kInvalidInput, error);
  Check check = CheckRigid(X0, "initial X");
  if (check.ok()) check = CheckRigid(Z0, "initial Z");
  if (check.ok()) check = CheckStations(target, stations);
  if (!check.ok()) return check;
  return internal::RefineCore(setup, target.Points(), camera, stations, X0, Z0, options);
}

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
  return internal::PredictCore(setup, target.Points(), camera, X, Z, base_from_flange, ids);
}

CrossValidationResult CrossValidate(CameraSetup setup, const Target& target,
                                    const std::vector<StationObservation>& stations,
                                    const FitFunction& fit,
                                    const CrossValidationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Failure(Status::kInvalidOptions, error);
  const Check check = CheckStations(target, stations);
  if (!check.ok()) return check;
  if (!fit) return Failure(Status::kInvalidInput, "cross-validation: no fit function");
  return internal::CrossValidateCore(setup, target.Points(), stations, fit, options);
}

}  // namespace axzb
