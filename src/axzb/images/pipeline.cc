#include "axzb/images/pipeline.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "axzb/calibration/calibrate.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/images/internal/cores.h"
#include "axzb/images/internal/refine_core.h"
#include "axzb/images/setup.h"
#include "axzb/model/metrics.h"
#include "axzb/numerics/statistics.h"

namespace axzb {

const char* CameraRefinementToString(CameraRefinement refinement) {
  switch (refinement) {
    case CameraRefinement::kAuto: return "auto";
    case CameraRefinement::kRefine: return "refine";
    case CameraRefinement::kRefineIntrinsics: return "refine-intrinsics";
    case CameraRefinement::kHold: return "hold";
  }
  return "";
}

std::optional<CameraRefinement> StringToCameraRefinement(const std::string& name) {
  for (CameraRefinement r : {CameraRefinement::kAuto, CameraRefinement::kRefine,
                             CameraRefinement::kRefineIntrinsics, CameraRefinement::kHold}) {
    if (name == CameraRefinementToString(r)) return r;
  }
  return std::nullopt;
}

std::string CameraRefinementNames() { return "auto, refine, refine-intrinsics, hold"; }

bool ImagePipelineOptions::IsValid(std::string* error) const {
  if (homography_threshold_px && !(std::isfinite(*homography_threshold_px) &&
                                   *homography_threshold_px >= 0.0)) {
    *error = "images: homography_threshold_px must be a finite number >= 0";
    return false;
  }
  if (holdout_folds != 0 && holdout_folds < 2) {
    *error = "images: holdout_folds must be 0 (none) or at least 2";
    return false;
  }
  if (selection_folds < 2) {
    *error = "images: selection_folds must be at least 2";
    return false;
  }
  if (!(selection_margin >= 0.0 && selection_margin < 1.0)) {
    *error = "images: selection_margin must be in [0, 1)";
    return false;
  }
  if (refined_starts < 1) {
    *error = "images: refined_starts must be at least 1";
    return false;
  }
  if (start_methods.empty() && !robust_start) {
    *error = "images: no pose-level start (start_methods empty and robust_start false)";
    return false;
  }
  if (threads < 0) {
    *error = "images: threads must be >= 0 (0: all cores)";
    return false;
  }
  if (calibration_max_views != 0 && calibration_max_views < kIntrinsicsMinViews) {
    *error = "images: calibration_max_views must be 0 (all) or at least " +
             std::to_string(kIntrinsicsMinViews);
    return false;
  }
  return detection.IsValid(error) && intrinsics.IsValid(error) && refine.IsValid(error);
}

namespace {

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();
constexpr int kMinStations = 3;
const CameraRefinement kCandidates[3] = {CameraRefinement::kRefine,
                                         CameraRefinement::kRefineIntrinsics, CameraRefinement::kHold};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string Printf(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[256];
  std::snprintf(text, sizeof(text), format, a, b, c);
  return text;
}

std::string Station(size_t i, const ImageDataset& dataset) {
  return "stations[" + std::to_string(i) + "] (" + dataset.stations[i].image + ")";
}

// ------------------------------------------------------------------ entry

// The checks both entry points share: options, target, stations, robot
// poses, the camera against the image size. Nothing after them checks
// these again.
Check CheckDataset(const ImageDataset& dataset, size_t inputs, const char* what, int width,
                   int height, const ImagePipelineOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Check::Fail(Status::kInvalidOptions, error);
  if (!dataset.target.IsValid(&error)) return Check::Fail(Status::kInvalidInput, error);
  const size_t n = dataset.stations.size();
  if (static_cast<int>(n) < kMinStations) {
    return Check::Fail(Status::kTooFewPairs, "need at least " + std::to_string(kMinStations) +
                                                 " stations, got " + std::to_string(n));
  }
  if (inputs != n) {
    return Check::Fail(Status::kInvalidInput, std::to_string(inputs) + " " + what + " for " +
                                                  std::to_string(n) + " stations");
  }
  for (size_t i = 0; i < n; ++i) {
    const Check pose = CheckRigid(dataset.stations[i].base_from_flange, Station(i, dataset) + ".robot");
    if (!pose.ok()) return pose;
  }
  if (!(width > 0 && height > 0)) return Check::Fail(Status::kInvalidInput, "the image size must be positive");
  if (dataset.camera) {
    CameraModel sized = *dataset.camera;
    if (sized.width == 0 && sized.height == 0) {
      sized.width = width;
      sized.height = height;
    }
    if (!sized.IsValid(&error)) return Check::Fail(Status::kInvalidInput, error);
    if (sized.width != width || sized.height != height) {
      return Check::Fail(Status::kInvalidInput,
                         "camera.image_size is " + std::to_string(sized.width) + " x " +
                             std::to_string(sized.height) + " but the images are " +
                             std::to_string(width) + " x " + std::to_string(height));
    }
  }
  return Check::Ok();
}

// Every image present and of the first one's size.
Check CheckImages(const ImageDataset& dataset, const std::vector<cv::Mat>& images) {
  for (size_t i = 0; i < images.size(); ++i) {
    if (images[i].empty()) return Check::Fail(Status::kInvalidInput, Station(i, dataset) + ": empty image");
    if (images[i].size() != images[0].size()) {
      return Check::Fail(Status::kInvalidInput,
                         Station(i, dataset) + ": image of " + std::to_string(images[i].cols) +
                             " x " + std::to_string(images[i].rows) + " pixels, but " +
                             Station(0, dataset) + " is " + std::to_string(images[0].cols) + " x " +
                             std::to_string(images[0].rows));
    }
  }
  return Check::Ok();
}

// Detections made elsewhere: ids inside the target, once each, ascending,
// finite pixels.
Check CheckDetections(const ImageDataset& dataset, const std::vector<Detection>& detections) {
  const int n = dataset.target.NumPoints();
  for (size_t i = 0; i < detections.size(); ++i) {
    const TargetObservation& o = detections[i].observation;
    if (!detections[i].found) continue;
    if (o.pixels.size() != o.ids.size()) {
      return Check::Fail(Status::kInvalidInput, Station(i, dataset) + ": ids and pixels differ in number");
    }
    for (size_t k = 0; k < o.ids.size(); ++k) {
      if (o.ids[k] < 0 || o.ids[k] >= n || !o.pixels[k].allFinite()) {
        return Check::Fail(Status::kInvalidInput, Station(i, dataset) + ": point " + std::to_string(k) +
                                                      " has an id outside the target or a non-finite pixel");
      }
      if (k > 0 && o.ids[k] <= o.ids[k - 1]) {
        return Check::Fail(Status::kInvalidInput, Station(i, dataset) + ": point " + std::to_string(k) +
                                                      ": ids must be ascending, each once");
      }
    }
  }
  return Check::Ok();
}

// ---------------------------------------------------------------- context

// The validated data set as every step sees it.
struct Context {
  Context(const ImageDataset& d, const ImagePipelineOptions& o) : dataset(d), options(o) {}
  const ImageDataset& dataset;
  const ImagePipelineOptions& options;
  std::vector<Eigen::Vector3d> points;  // the target's
  int width = 0, height = 0;
  std::optional<CameraModel> given;     // the data set's camera, sized
  CameraRefinement refinement = CameraRefinement::kHold;  // the option that applies
  std::vector<TargetObservation> found;  // per station; empty when not kept
};

// ------------------------------------------------------- steps 1 and 2

// The detection options of the pipeline: the camera (sized), the threads;
// the homography check is the pipeline's own (step 2), so it is off here.
DetectionOptions PipelineDetection(const Context& ctx) {
  DetectionOptions detection = ctx.options.detection;
  detection.threads = ctx.options.threads;
  detection.homography_threshold_px = 0.0;
  detection.camera = ctx.given;
  return detection;
}

// The views cv::calibrateCamera is given: those of `use` with enough
// points, all, or evenly spread when the camera is only the refinement's
// start.
std::vector<TargetObservation> CalibrationViews(const Context& ctx, const std::vector<int>& use) {
  std::vector<int> usable;
  for (int i : use) {
    if (static_cast<int>(ctx.found[i].size()) >= kIntrinsicsMinPointsPerView) usable.push_back(i);
  }
  const size_t m = usable.size();
  const bool capped = ctx.refinement != CameraRefinement::kHold && ctx.options.calibration_max_views > 0;
  const size_t k = capped ? std::min<size_t>(m, ctx.options.calibration_max_views) : m;
  std::vector<TargetObservation> views;
  for (size_t j = 0; j < k; ++j) views.push_back(ctx.found[usable[j * m / k]]);
  return views;
}

// The homography check on undistorted pixels (step 2): the user's threshold
// on the largest residual, or the data set's on the mean, or the detection
// options'; with the given camera, or a first calibration on every
// detection. Returns the stations kept; `reasons` gets why the others not.
std::vector<int> HomographyCheck(const Context& ctx, const std::vector<int>& detected,
                                 ImageCalibrationResult& result, std::vector<std::string>& reasons) {
  const ImagePipelineOptions& options = ctx.options;
  double threshold = options.detection.homography_threshold_px;
  HomographyStatistic statistic = options.detection.homography_statistic;
  if (options.homography_threshold_px) {
    threshold = *options.homography_threshold_px;
    statistic = HomographyStatistic::kMax;
  } else if (ctx.dataset.homography_threshold_px) {
    threshold = *ctx.dataset.homography_threshold_px;
    statistic = HomographyStatistic::kMean;
  }
  if (!(threshold > 0.0)) return detected;
  const bool mean = statistic == HomographyStatistic::kMean;
  std::optional<CameraModel> camera = ctx.given;
  if (!camera) {
    const IntrinsicsResult first = internal::CalibrateIntrinsicsCore(
        ctx.points, CalibrationViews(ctx, detected), ctx.width, ctx.height, options.intrinsics);
    if (!first.ok()) return detected;
    camera = first.camera;
  }
  std::vector<int> kept;
  for (int i : detected) {
    ImageStationReport& s = result.stations[i];
    if (!s.homography.valid || !ctx.given) {
      s.homography = ComputeHomographyResiduals(ctx.dataset.target, ctx.found[i], camera);
    }
    const double value = mean ? s.homography.mean_px : s.homography.max_px;
    if (!s.homography.valid) {
      reasons[i] = "homography check: " + s.homography.message;
      continue;
    }
    if (value > threshold) {
      char text[200];
      std::snprintf(text, sizeof(text),
                    "homography check: %s residual %.2f px (largest at point %d) exceeds %.2f px",
                    mean ? "mean" : "largest", value, s.homography.worst_id, threshold);
      reasons[i] = text;
      continue;
    }
    kept.push_back(i);
  }
  return kept;
}

// ---------------------------------------------------------- steps 3 and 4

struct CameraFit {
  CameraModel camera;
  bool calibrated = false;
  bool higher_order_fixed = false;
};

// Step 3: the given camera, or cv::calibrateCamera on the stations `use`.
StatusOr<CameraFit> FitCamera(const Context& ctx, const std::vector<int>& use) {
  CameraFit fit;
  if (ctx.given) {
    fit.camera = *ctx.given;
    return fit;
  }
  const IntrinsicsResult intrinsics = internal::CalibrateIntrinsicsCore(
      ctx.points, CalibrationViews(ctx, use), ctx.width, ctx.height, ctx.options.intrinsics);
  if (!intrinsics.ok()) return Failure(intrinsics.status, "camera calibration: " + intrinsics.message);
  fit.camera = intrinsics.camera;
  fit.calibrated = true;
  fit.higher_order_fixed = intrinsics.higher_order_fixed;
  return fit;
}

// The stations of a fit with a camera pose by PnP: one entry per data set
// station (observations only for `posed`), and the pairs (A_i, B_i).
struct Posed {
  std::vector<StationObservation> stations;
  std::vector<int> posed;
  std::vector<PnPResult> poses;  // per data set station
  Problem problem;
};

// Step 4: PnP on the stations `use`; a failure goes to `reasons` (when
// given) and the station is skipped.
StatusOr<Posed> PoseStations(const Context& ctx, const CameraModel& camera, const std::vector<int>& use,
                             std::vector<std::string>* reasons) {
  const size_t n = ctx.dataset.stations.size();
  Posed p;
  p.stations.resize(n);
  p.poses.resize(n);
  for (size_t i = 0; i < n; ++i) p.stations[i].base_from_flange = ctx.dataset.stations[i].base_from_flange;
  for (int i : use) {
    p.poses[i] = internal::PnPCore(ctx.points, ctx.found[i], camera);
    if (!p.poses[i].ok()) {
      if (reasons) (*reasons)[i] = "PnP failed: " + p.poses[i].message;
      continue;
    }
    p.problem.pairs.push_back({PoseA(ctx.dataset.setup, p.poses[i].camera_from_target),
                               ctx.dataset.stations[i].base_from_flange});
    p.stations[i].observation = ctx.found[i];
    p.posed.push_back(i);
  }
  if (static_cast<int>(p.posed.size()) < kMinStations) {
    return Failure(Status::kTooFewPairs, "the camera's pose was found in only " +
                                             std::to_string(p.posed.size()) + " images (need " +
                                             std::to_string(kMinStations) + ")");
  }
  return p;
}

// --------------------------------------------------------------- step 5

// The scale of the image cost: three times the median PnP RMS, at least
// 0.2 % of the image diagonal.
double CostScale(const Context& ctx, const Posed& p) {
  std::vector<double> rms;
  for (int i : p.posed) rms.push_back(p.poses[i].rms_px);
  return std::max(3.0 * Median(rms), 0.002 * std::hypot(ctx.width, ctx.height));
}

double ImageRms(const Context& ctx, const CameraModel& camera, const Posed& p, const Rigid3& X,
                const Rigid3& Z) {
  double sum = 0.0;
  int count = 0;
  for (int i : p.posed) {
    const TargetObservation& o = p.stations[i].observation;
    const Rigid3 T = CameraFromTarget(ctx.dataset.setup, X, Z, p.stations[i].base_from_flange);
    const std::vector<Eigen::Vector2d> u = internal::PredictCore(
        ctx.dataset.setup, ctx.points, camera, X, Z, p.stations[i].base_from_flange, o.ids);
    for (size_t k = 0; k < o.size(); ++k) {
      if (!((T * ctx.points[o.ids[k]]).z() > 0.0)) return kNoValue;
      sum += (u[k] - o.pixels[k]).squaredNorm();
      ++count;
    }
  }
  return std::sqrt(sum / std::max(count, 1));
}

// Step 5: every pose-level start, with its image cost.
std::vector<PoseStart> PoseStarts(const Context& ctx, const CameraModel& camera, const Posed& p) {
  std::vector<std::pair<std::string, CalibrateOptions>> runs;
  for (Method m : ctx.options.start_methods) {
    CalibrateOptions o;
    o.method = m;
    runs.push_back({MethodToString(m), o});
  }
  if (ctx.options.robust_start && static_cast<int>(p.posed.size()) >= kRobustMinPairs + 2) {
    CalibrateOptions o;
    o.robust = true;
    runs.push_back({"ml (robust)", o});
  }
  const double scale = CostScale(ctx, p);
  std::vector<PoseStart> starts;
  for (const auto& [name, o] : runs) {
    PoseStart s;
    s.method = name;
    const CalibrationReport r = Calibrate(p.problem, o);
    if (!r.result.ok()) {
      s.message = r.result.message;
      starts.push_back(s);
      continue;
    }
    s.ok = true;
    s.X = r.result.X;
    s.Z = r.result.Z;
    const PairResidual rms = RmsResidual(r.result.residuals);
    s.rms_rotation_deg = rms.rotation_deg;
    s.rms_translation = rms.translation;
    s.image_cost = internal::RobustImageCost(ctx.dataset.setup, ctx.points, camera, p.stations, s.X, s.Z, scale);
    s.image_rms_px = ImageRms(ctx, camera, p, s.X, s.Z);
    starts.push_back(s);
  }
  return starts;
}

// ----------------------------------------------------------- step 6

RefineOptions RefineOptionsFor(const Context& ctx, CameraRefinement refinement, bool higher_order_fixed) {
  RefineOptions r = ctx.options.refine;
  r.camera_from_these_images = !ctx.given;
  const IntrinsicsOptions& in = ctx.options.intrinsics;
  r.refine_intrinsics = refinement == CameraRefinement::kRefine || refinement == CameraRefinement::kRefineIntrinsics;
  r.refine_distortion = refinement == CameraRefinement::kRefine;
  r.fix_k3 = r.fix_k3 || in.fix_k3 || higher_order_fixed;
  r.fix_tangential = r.fix_tangential || in.zero_tangent;
  r.fix_aspect_ratio = r.fix_aspect_ratio || in.fix_aspect_ratio;
  r.fix_principal_point = r.fix_principal_point || in.fix_principal_point;
  return r;
}

// Two starts closer than 0.5 degree and 1 % of the scene in X and in Z are
// one start.
bool SameStart(const PoseStart& a, const PoseStart& b, double length) {
  const TruthError d = CompareToTruth(a.X, a.Z, b.X, b.Z);
  return d.rot_err_x_deg < 0.5 && d.rot_err_z_deg < 0.5 && d.trans_err_x < 0.01 * length &&
         d.trans_err_z < 0.01 * length;
}

// The message of a refinement that is not a calibration, as the pipeline
// gives it: an undetermined part is said without the layer's prefix.
std::string RefineFailure(const RefineResult& r) {
  const std::string prefix = "refine: ";
  if (r.status == Status::kDegenerate && r.message.rfind(prefix, 0) == 0) return r.message.substr(prefix.size());
  return r.message;
}

// Step 6 from the starts: the best `refined_starts` distinct ones by image
// cost are refined, the refinement of lowest image cost kept (an ok one
// before any failure). `starts` records what each did.
StatusOr<RefineResult> RefineFromStarts(const Context& ctx, const CameraFit& camera, const Posed& p,
                                        CameraRefinement refinement, std::vector<PoseStart>& starts,
                                        bool compute_uncertainty = true) {
  std::vector<size_t> order;
  for (size_t k = 0; k < starts.size(); ++k) {
    starts[k].refined = false;
    starts[k].chosen = false;
    if (starts[k].ok) order.push_back(k);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return starts[a].image_cost < starts[b].image_cost; });
  const double length = CharacteristicLength(p.problem.pairs);
  std::vector<size_t> chosen;
  for (size_t k : order) {
    if (static_cast<int>(chosen.size()) == ctx.options.refined_starts) break;
    const bool duplicate = std::any_of(chosen.begin(), chosen.end(),
                                       [&](size_t c) { return SameStart(starts[c], starts[k], length); });
    if (!duplicate) chosen.push_back(k);
  }
  RefineOptions options = RefineOptionsFor(ctx, refinement, camera.higher_order_fixed);
  options.compute_uncertainty = compute_uncertainty;
  std::vector<RefineResult> refined;
  for (size_t k : chosen) {
    refined.push_back(internal::RefineCore(ctx.dataset.setup, ctx.points, camera.camera, p.stations,
                                           starts[k].X, starts[k].Z, options));
    starts[k].refined = true;
    starts[k].refine_message = refined.back().ok() ? "" : refined.back().message;
  }
  // The lowest image cost at one scale for all: that of the best refinement.
  double scale = std::numeric_limits<double>::infinity();
  for (const RefineResult& r : refined) {
    if (r.ok()) scale = std::min(scale, options.loss_scale_sigmas * r.robust_pixel_sigma);
  }
  int best = -1;
  for (size_t j = 0; j < refined.size(); ++j) {
    if (!refined[j].ok()) continue;
    starts[chosen[j]].refined_cost = internal::RobustImageCost(
        ctx.dataset.setup, ctx.points, refined[j].camera, p.stations, refined[j].X, refined[j].Z, scale);
    if (best < 0 || starts[chosen[j]].refined_cost < starts[chosen[best]].refined_cost) best = static_cast<int>(j);
  }
  if (best >= 0) {
    starts[chosen[best]].chosen = true;
    return refined[best];
  }
  if (refined.empty()) return Failure(Status::kDegenerate, "no pose-level start");
  // Every refinement failed: the first's failure (the best start's), an
  // undetermined part before anything else.
  for (const RefineResult& r : refined) {
    if (r.status == Status::kDegenerate) return Failure(r.status, RefineFailure(r));
  }
  return Failure(refined.front().status, RefineFailure(refined.front()));
}

// When every pose-level start fails because the flange rotations cannot
// determine X and Z (the pose level's motion check), the part they leave
// undetermined, from the motion alone (Tsai and Lenz 1989; Shiu and Ahmad
// 1989): with one orientation the translation of X (in every direction);
// with relative rotations about one axis a (flange frame) the rotation of X
// about a and its translation along R_X a, which is the axis of the
// relative rotations of the A_i in X's target frame (the camera's
// eye-in-hand, the target's eye-to-hand). Empty when the motion is not
// the reason.
std::string MotionDegeneracy(const Context& ctx, const Posed& p) {
  std::vector<Eigen::Matrix3d> flange, a;
  for (int i : p.posed) flange.push_back(ctx.dataset.stations[i].base_from_flange.rotation);
  for (const PosePair& pair : p.problem.pairs) a.push_back(pair.A.rotation);
  const MotionOptions& mo = ctx.options.refine.motion;
  const MotionSummary motion = SummarizeMotion(flange, mo);
  const std::string reason = MotionReason(motion, mo);
  if (reason.empty()) return "";
  const double length = CharacteristicLength(p.problem.pairs);
  const PoseFrames frames = SetupFrames(ctx.dataset.setup);
  UndeterminedDirection translation;
  translation.part = PosePart::kTranslationX;
  translation.sigma = std::numeric_limits<double>::infinity();
  translation.axis = motion.distinct_orientations <= 1 ? Eigen::Vector3d::UnitZ()
                                                       : SummarizeMotion(a, mo).dominant_axis;
  std::string text = DescribeUndetermined(translation, length, frames);
  if (motion.distinct_orientations > 1) {
    UndeterminedDirection rotation;
    rotation.part = PosePart::kRotationX;
    rotation.sigma = translation.sigma;
    rotation.axis = motion.dominant_axis;
    text += "; " + DescribeUndetermined(rotation, length, frames);
  } else {
    text += " (nor along any other direction)";
  }
  return text + ": " + reason;
}

// ------------------------------------------------------ the choice (kAuto)

// One fold of kAuto's cross-validation: per candidate the held-out sum of
// squares and points (NaN: it did not fit, with the reason).
struct FoldScores {
  std::array<double, 3> sum;
  std::array<int, 3> count{};
  std::array<std::string, 3> failure;
};

// The three candidates fitted without the stations `held_out` (the camera
// calibrated from the others), each started from (X0, Z0), and scored on
// them.
FoldScores ScoreFold(const Context& ctx, const Posed& p, const Rigid3& X0, const Rigid3& Z0,
                     const std::vector<int>& held_out) {
  FoldScores scores;
  scores.sum.fill(kNoValue);
  std::vector<int> training;
  for (int i : p.posed) {
    if (!std::binary_search(held_out.begin(), held_out.end(), i)) training.push_back(i);
  }
  const StatusOr<CameraFit> camera = FitCamera(ctx, training);
  if (!camera.ok()) {
    scores.failure.fill(camera.check.message);
    return scores;
  }
  std::vector<StationObservation> stations = p.stations;
  for (int i : held_out) stations[i].observation = TargetObservation();
  for (int c = 0; c < 3; ++c) {
    RefineOptions options = RefineOptionsFor(ctx, kCandidates[c], camera.value.higher_order_fixed);
    options.compute_uncertainty = false;
    const RefineResult r =
        internal::RefineCore(ctx.dataset.setup, ctx.points, camera.value.camera, stations, X0, Z0, options);
    if (!r.ok()) {
      scores.failure[c] = RefineFailure(r);
      continue;
    }
    scores.sum[c] = 0.0;
    for (int i : held_out) {
      const TargetObservation& o = p.stations[i].observation;
      const std::vector<Eigen::Vector2d> u = internal::PredictCore(
          ctx.dataset.setup, ctx.points, r.camera, r.X, r.Z, p.stations[i].base_from_flange, o.ids);
      for (size_t k = 0; k < o.size(); ++k) scores.sum[c] += (u[k] - o.pixels[k]).squaredNorm();
      scores.count[c] += static_cast<int>(o.size());
    }
  }
  return scores;
}

// The candidates' held-out RMS over the folds every candidate fitted; a
// candidate that failed a fold another one fitted is out. Returns the
// number of folds compared.
int Tally(const std::vector<FoldScores>& folds, CameraRefinementChoice& choice) {
  double total[3] = {0.0, 0.0, 0.0};
  int points[3] = {0, 0, 0};
  int common = 0;
  for (size_t c = 0; c < 3; ++c) choice.candidates[c].ok = true;
  for (size_t f = 0; f < folds.size(); ++f) {
    const std::array<double, 3>& sum = folds[f].sum;
    const bool any = std::any_of(sum.begin(), sum.end(), [](double v) { return std::isfinite(v); });
    const bool all = std::all_of(sum.begin(), sum.end(), [](double v) { return std::isfinite(v); });
    for (int c = 0; c < 3; ++c) {
      CameraRefinementCandidate& candidate = choice.candidates[c];
      if (any && !std::isfinite(sum[c]) && candidate.ok) {
        candidate.ok = false;
        candidate.message = "fold " + std::to_string(f) + ": " + folds[f].failure[c];
      }
    }
    if (!all) continue;
    ++common;
    for (int c = 0; c < 3; ++c) {
      total[c] += sum[c];
      points[c] += folds[f].count[c];
    }
  }
  for (int c = 0; c < 3; ++c) {
    choice.candidates[c].num_points = points[c];
    if (common > 0) choice.candidates[c].holdout_rms_px = std::sqrt(total[c] / std::max(points[c], 1));
  }
  return common;
}

// kAuto's cross-validation (header) on the posed stations of a fit, each
// candidate started from (X0, Z0).
CameraRefinementChoice ChooseCameraRefinement(const Context& ctx, const Posed& p, const Rigid3& X0,
                                              const Rigid3& Z0) {
  CameraRefinementChoice choice;
  for (CameraRefinement c : kCandidates) {
    CameraRefinementCandidate candidate;
    candidate.refinement = c;
    candidate.holdout_rms_px = kNoValue;
    choice.candidates.push_back(candidate);
  }
  const auto fallback = [&](const std::string& why) {
    choice.chosen = CameraRefinement::kRefine;
    choice.cross_validated = false;
    choice.reason = "the fallback, as " + why;
    return choice;
  };
  const int n = static_cast<int>(p.posed.size());
  const int folds = std::min(ctx.options.selection_folds, n);
  if (n - (n + folds - 1) / folds < std::max(kMinStations, kIntrinsicsMinViews)) {
    return fallback(std::to_string(n) + " stations are too few to cross-validate the choice");
  }
  choice.folds = folds;
  std::vector<FoldScores> scores;
  for (const std::vector<int>& held_out : internal::DealFolds(p.posed, folds, ctx.options.holdout_seed)) {
    scores.push_back(ScoreFold(ctx, p, X0, Z0, held_out));
  }
  const int common = Tally(scores, choice);
  // The lowest held-out RMS; a candidate that refines less (later in
  // kCandidates) wins when within selection_margin of that lowest.
  int best = -1;
  for (int c = 0; c < 3 && common > 0; ++c) {
    if (!choice.candidates[c].ok) continue;
    if (best < 0 || choice.candidates[c].holdout_rms_px < choice.candidates[best].holdout_rms_px) best = c;
  }
  if (best < 0) return fallback("no fold of the cross-validation fitted all three candidates");
  const double lowest = choice.candidates[best].holdout_rms_px;
  for (int c = best + 1; c < 3; ++c) {
    if (choice.candidates[c].ok &&
        choice.candidates[c].holdout_rms_px <= (1.0 + ctx.options.selection_margin) * lowest) {
      best = c;
    }
  }
  choice.chosen = kCandidates[best];
  choice.cross_validated = true;
  std::string others;
  for (int c = 0; c < 3; ++c) {
    if (c == best) continue;
    const CameraRefinementCandidate& candidate = choice.candidates[c];
    others += std::string(others.empty() ? "" : ", ") + CameraRefinementToString(candidate.refinement) + " " +
              (candidate.ok ? Printf("%.3f px", candidate.holdout_rms_px) : "failed (" + candidate.message + ")");
  }
  const bool tie = choice.candidates[best].holdout_rms_px > lowest;
  choice.reason = (tie ? Printf("within %.3g %% of the lowest", 100.0 * ctx.options.selection_margin) +
                             std::string(" held-out RMS, refining less,")
                       : std::string("the lowest held-out RMS")) +
                  " in a " + std::to_string(folds) + "-fold cross-validation on " + std::to_string(n) +
                  " stations (" + std::string(CameraRefinementToString(choice.chosen)) + " " +
                  Printf("%.3f px", choice.candidates[best].holdout_rms_px) + "; " + others + ")";
  return choice;
}

// ----------------------------------------------------------------- a fit

// What one fit (the whole data set, or a cross-validation fold) produces.
struct Fit {
  CameraFit camera;
  Posed posed;
  std::vector<PoseStart> starts;
  RefineResult refined;
  CameraRefinement refinement = CameraRefinement::kHold;
  std::optional<CameraRefinementChoice> choice;
};

// Steps 3-6 on the stations `use` (indices of kept detections). Per-station
// failures (PnP) are written to `reasons` when given (the full fit).
StatusOr<Fit> FitStations(const Context& ctx, const std::vector<int>& use,
                          std::vector<std::string>* reasons = nullptr) {
  Fit fit;
  StatusOr<CameraFit> camera = FitCamera(ctx, use);
  if (!camera.ok()) return camera.check;
  fit.camera = camera.value;
  StatusOr<Posed> posed = PoseStations(ctx, fit.camera.camera, use, reasons);
  if (!posed.ok()) return posed.check;
  fit.posed = std::move(posed.value);
  fit.starts = PoseStarts(ctx, fit.camera.camera, fit.posed);
  if (std::none_of(fit.starts.begin(), fit.starts.end(), [](const PoseStart& s) { return s.ok; })) {
    const std::string motion = MotionDegeneracy(ctx, fit.posed);
    if (!motion.empty()) return Failure(Status::kDegenerate, motion);
    return Failure(Status::kDegenerate, "pose-level start: " + fit.starts.front().message);
  }
  fit.refinement = ctx.refinement;
  if (ctx.refinement == CameraRefinement::kAuto) {
    // The reference for the candidates' folds: the fit holding the camera
    // (else refining it, when holding does not converge).
    StatusOr<RefineResult> reference = RefineFromStarts(ctx, fit.camera, fit.posed, CameraRefinement::kHold,
                                                        fit.starts, false);
    if (!reference.ok() && reference.check.status != Status::kDegenerate) {
      reference = RefineFromStarts(ctx, fit.camera, fit.posed, CameraRefinement::kRefine, fit.starts, false);
    }
    if (!reference.ok()) return reference.check;
    fit.choice = ChooseCameraRefinement(ctx, fit.posed, reference.value.X, reference.value.Z);
    fit.refinement = fit.choice->chosen;
  }
  StatusOr<RefineResult> refined = RefineFromStarts(ctx, fit.camera, fit.posed, fit.refinement, fit.starts);
  if (!refined.ok()) return refined.check;
  fit.refined = std::move(refined.value);
  return fit;
}

// ----------------------------------------------------------- the report

// A fold's fit for the cross-validation (step 7): the whole procedure,
// kAuto's choice included, on the fold's training stations.
FitFunction FoldFit(const Context& ctx) {
  return [&ctx](const std::vector<int>& training) -> StatusOr<FittedCalibration> {
    const StatusOr<Fit> f = FitStations(ctx, training);
    if (!f.ok()) return f.check;
    return FittedCalibration{f.value.refined.X, f.value.refined.Z, f.value.refined.camera};
  };
}

// The option that refines the camera, as the caller writes it.
std::string RefineCameraOption(const Context& ctx) {
  const Caller caller = ctx.options.caller;
  if (ctx.given) {
    return caller == Caller::kCpp ? "given_camera = CameraRefinement::kRefine" : FlagName("refine_camera", caller);
  }
  return caller == Caller::kCpp ? "calibrated_camera = CameraRefinement::kRefine"
                                : OptionWithValue("intrinsics", "refine", caller);
}

void AddWarnings(const Context& ctx, ImageCalibrationResult& result) {
  // A camera held fixed that does not describe the lens (or robot poses
  // worse than the images) shows as residuals well above those of PnP,
  // which fits each image on its own.
  const double floor = result.pnp_median_rms_px;
  if (!result.camera_refined && floor > 0.0 && result.reprojection_rms_px > 2.0 * floor) {
    result.warnings.push_back(
        Printf("the reprojection RMS (%.2f px) is %.1fx that of PnP in each image alone (median %.2f px)",
               result.reprojection_rms_px, result.reprojection_rms_px / floor, floor) +
        ": the camera model held fixed may not describe the lens (refine it with X and Z: " +
        RefineCameraOption(ctx) + "), or the robot poses are less accurate than the images");
  }
  const size_t n = result.stations.size();
  const int not_detected = static_cast<int>(std::count_if(
      result.stations.begin(), result.stations.end(), [](const ImageStationReport& s) { return !s.detected; }));
  if (not_detected > 0) {
    result.warnings.push_back("the target was not found in " + std::to_string(not_detected) + " of " +
                              std::to_string(n) + " images (see stations[].reason)");
  }
}

// The result of the full fit, per station and overall.
void ReportFit(const Context& ctx, const Fit& fit, const std::vector<std::string>& reasons,
               ImageCalibrationResult& result) {
  const RefineResult& refined = fit.refined;
  result.X = refined.X;
  result.Z = refined.Z;
  result.camera = refined.camera;
  result.camera_calibrated = fit.camera.calibrated;
  result.camera_refinement = fit.refinement;
  result.camera_refined = fit.refinement != CameraRefinement::kHold;
  result.camera_choice = fit.choice;
  result.reprojection_rms_px = refined.rms_px;
  result.pixel_sigma = refined.pixel_sigma;
  result.used_stations = refined.used_stations;
  result.used_points = refined.used_points;
  result.uncertainty = refined.uncertainty;
  result.camera_covariance = refined.camera_covariance;
  result.observability = refined.observability;
  result.scene_length = refined.scene_length;
  result.refine_iterations = refined.iterations;
  result.refine_rounds = refined.rounds;
  result.starts = fit.starts;
  for (const PoseStart& s : fit.starts) {
    if (!s.chosen) continue;
    result.start_method = s.method;
    result.start_X = s.X;
    result.start_Z = s.Z;
    result.start_rms_rotation_deg = s.rms_rotation_deg;
    result.start_rms_translation = s.rms_translation;
  }
  result.warnings.insert(result.warnings.end(), refined.warnings.begin(), refined.warnings.end());
  std::vector<double> pnp;
  for (size_t i = 0; i < result.stations.size(); ++i) {
    ImageStationReport& s = result.stations[i];
    const StationRefinement& r = refined.stations[i];
    s.used = r.used && reasons[i].empty();
    s.reason = !reasons[i].empty() ? reasons[i] : r.used ? "" : r.reason;
    s.reprojection_rms_px = r.num_points > 0 ? r.rms_px : kNoValue;
    s.holdout_rms_px = kNoValue;
    const PnPResult& pose = fit.posed.poses[i];
    if (pose.ok()) {
      s.camera_from_target = pose.camera_from_target;
      s.pnp_rms_px = pose.rms_px;
      if (s.used) pnp.push_back(pose.rms_px);
    }
    result.observations[i] = ctx.found[i];
  }
  result.pnp_median_rms_px = pnp.empty() ? 0.0 : Median(pnp);
}

// Step 7.
void Holdout(const Context& ctx, ImageCalibrationResult& result) {
  const auto start = std::chrono::steady_clock::now();
  const size_t n = result.stations.size();
  std::vector<StationObservation> stations(n);
  for (size_t i = 0; i < n; ++i) {
    stations[i].base_from_flange = ctx.dataset.stations[i].base_from_flange;
    if (result.stations[i].used) stations[i].observation = ctx.found[i];
  }
  CrossValidationOptions cv;
  cv.folds = ctx.options.holdout_folds;
  cv.seed = ctx.options.holdout_seed;
  const CrossValidationResult holdout =
      internal::CrossValidateCore(ctx.dataset.setup, ctx.points, stations, FoldFit(ctx), cv);
  if (holdout.ok() || !holdout.folds.empty()) {
    result.holdout = holdout;
    for (size_t i = 0; i < n && i < holdout.station_rms_px.size(); ++i) {
      result.stations[i].holdout_rms_px = holdout.station_rms_px[i];
    }
    if (!holdout.ok()) result.warnings.push_back("cross-validation: " + holdout.message);
  } else {
    result.warnings.push_back("no cross-validation: " + holdout.message);
  }
  result.holdout_seconds = SecondsSince(start);
}

// "the target was found in only 2 of 10 images (need 3): stations[0] ...: why; ..."
Check TooFew(const ImageDataset& dataset, const std::vector<int>& kept,
             const std::vector<std::string>& reasons) {
  const size_t n = dataset.stations.size();
  std::string why;
  for (size_t i = 0; i < n && why.size() < 200; ++i) {
    if (!reasons[i].empty()) why += (why.empty() ? "" : "; ") + Station(i, dataset) + ": " + reasons[i];
  }
  return Failure(Status::kTooFewPairs, "the target was found in only " + std::to_string(kept.size()) +
                                           " of " + std::to_string(n) + " images (need " +
                                           std::to_string(kMinStations) + ")" +
                                           (why.empty() ? "" : ": " + why));
}

// Steps 2-7 on validated detections.
ImageCalibrationResult CalibrateValidated(Context& ctx, const std::vector<Detection>& detections,
                                          double detect_seconds) {
  const ImageDataset& dataset = ctx.dataset;
  const size_t n = dataset.stations.size();
  ImageCalibrationResult result;
  result.setup = dataset.setup;
  result.stations.resize(n);
  result.observations.resize(n);
  result.detect_seconds = detect_seconds;
  const auto calibrate_start = std::chrono::steady_clock::now();

  std::vector<std::string> reasons(n);
  std::vector<int> detected;
  ctx.found.assign(n, TargetObservation());
  for (size_t i = 0; i < n; ++i) {
    ImageStationReport& s = result.stations[i];
    s.image = dataset.stations[i].image;
    s.detected = detections[i].found;
    s.homography = detections[i].homography;
    s.num_points = static_cast<int>(detections[i].observation.size());
    s.reprojection_rms_px = kNoValue;
    s.holdout_rms_px = kNoValue;
    if (detections[i].found) {
      ctx.found[i] = detections[i].observation;
      detected.push_back(static_cast<int>(i));
    } else {
      reasons[i] = detections[i].reason.empty() ? "not detected" : detections[i].reason;
    }
  }
  if (static_cast<int>(detected.size()) < kMinStations) return TooFew(dataset, detected, reasons);
  const std::vector<int> kept = HomographyCheck(ctx, detected, result, reasons);
  if (static_cast<int>(kept.size()) < kMinStations) return TooFew(dataset, kept, reasons);

  const StatusOr<Fit> fit = FitStations(ctx, kept, &reasons);
  if (!fit.ok()) return fit.check;
  ReportFit(ctx, fit.value, reasons, result);
  result.calibrate_seconds = SecondsSince(calibrate_start);
  if (ctx.options.holdout_folds > 0) Holdout(ctx, result);
  AddWarnings(ctx, result);
  result.MarkOk();
  return result;
}

Context MakeContext(const ImageDataset& dataset, const ImagePipelineOptions& options, int width, int height) {
  Context ctx(dataset, options);
  ctx.points = dataset.target.Points();
  ctx.width = width;
  ctx.height = height;
  if (dataset.camera) {
    ctx.given = *dataset.camera;
    ctx.given->width = width;
    ctx.given->height = height;
  }
  ctx.refinement = dataset.camera ? options.given_camera : options.calibrated_camera;
  return ctx;
}

}  // namespace

ImageCalibrationResult CalibrateImages(const ImageDataset& dataset,
                                       const std::vector<cv::Mat>& images,
                                       const ImagePipelineOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const int width = images.empty() ? 0 : images[0].cols;
  const int height = images.empty() ? 0 : images[0].rows;
  Check check = CheckDataset(dataset, images.size(), "images", width, height, options);
  if (check.ok()) check = CheckImages(dataset, images);
  if (!check.ok()) return check;
  Context ctx = MakeContext(dataset, options, width, height);
  const std::vector<Detection> detections =
      internal::DetectTargetsCore(images, dataset.target, PipelineDetection(ctx));
  return CalibrateValidated(ctx, detections, SecondsSince(start));
}

ImageCalibrationResult CalibrateDetections(const ImageDataset& dataset,
                                           const std::vector<Detection>& detections, int width,
                                           int height, const ImagePipelineOptions& options) {
  Check check = CheckDataset(dataset, detections.size(), "detections", width, height, options);
  if (check.ok()) check = CheckDetections(dataset, detections);
  if (!check.ok()) return check;
  Context ctx = MakeContext(dataset, options, width, height);
  return CalibrateValidated(ctx, detections, 0.0);
}

}  // namespace axzb
