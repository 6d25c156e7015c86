#include "axzb/model/observability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/uncertainty.h"
#include "axzb/numerics/information.h"

namespace axzb {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxMotionStations = 200;

// A unit vector with its largest component positive, so that signs of
// eigenvectors do not depend on the eigen solver.
Eigen::Vector3d Canonical(const Eigen::Vector3d& v) {
  int k = 0;
  v.cwiseAbs().maxCoeff(&k);
  return v(k) < 0.0 ? Eigen::Vector3d(-v) : v;
}

std::string Printf(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), format, a, b, c);
  return buffer;
}

const char* PartName(PosePart part) {
  switch (part) {
    case PosePart::kRotationX: return "the rotation of X";
    case PosePart::kTranslationX: return "the translation of X";
    case PosePart::kRotationZ: return "the rotation of Z";
    case PosePart::kTranslationZ: return "the translation of Z";
  }
  return "";
}

bool IsRotation(PosePart part) {
  return part == PosePart::kRotationX || part == PosePart::kRotationZ;
}

}  // namespace

bool MotionOptions::IsValid(std::string* error) const {
  if (!(distinct_deg >= 0.0 && distinct_deg < 180.0 && min_rotation_deg > 0.0 &&
        min_axis_spread_deg > 0.0 && std::isfinite(min_rotation_deg) &&
        std::isfinite(min_axis_spread_deg))) {
    *error = "motion options: need 0 <= distinct_deg < 180 and finite thresholds > 0";
    return false;
  }
  return true;
}

bool ObservabilityLimits::IsValid(std::string* error) const {
  if (!(max_rotation_sigma_deg > 0.0 && max_translation_sigma > 0.0)) {
    *error = "observability limits: max_rotation_sigma_deg and max_translation_sigma must be > 0";
    return false;
  }
  return true;
}

MotionSummary SummarizeMotion(const std::vector<Eigen::Matrix3d>& rotations,
                              const MotionOptions& options) {
  MotionSummary motion;
  const size_t n = rotations.size();
  motion.stations = static_cast<int>(n);

  std::vector<const Eigen::Matrix3d*> representatives;
  const double distinct_rad = options.distinct_deg / kDegPerRad;
  for (const Eigen::Matrix3d& R : rotations) {
    const bool known = std::any_of(representatives.begin(), representatives.end(),
                                   [&](const Eigen::Matrix3d* first) {
                                     return LogSO3(first->transpose() * R).norm() <= distinct_rad;
                                   });
    if (!known) representatives.push_back(&R);
  }
  motion.distinct_orientations = static_cast<int>(representatives.size());
  if (n < 2) return motion;

  const size_t m = std::min<size_t>(n, kMaxMotionStations);
  std::vector<const Eigen::Matrix3d*> used;
  for (size_t k = 0; k < m; ++k) used.push_back(&rotations[k * n / m]);
  Eigen::Matrix3Xd w(3, m * (m - 1) / 2);
  double max_angle = 0.0, min_angle = kInf;
  int col = 0;
  for (size_t i = 0; i < m; ++i) {
    for (size_t j = i + 1; j < m; ++j) {
      const Eigen::Vector3d relative = LogSO3(used[i]->transpose() * *used[j]);
      w.col(col++) = relative;
      max_angle = std::max(max_angle, relative.norm());
      min_angle = std::min(min_angle, relative.norm());
    }
  }
  motion.max_relative_rotation_deg = kDegPerRad * max_angle;
  motion.min_relative_rotation_deg = kDegPerRad * min_angle;
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(w, Eigen::ComputeFullU);
  const Eigen::VectorXd s = svd.singularValues() / std::sqrt(double(w.cols()));
  for (int k = 0; k < 3; ++k) motion.rotation_spread_deg(k) = k < s.size() ? kDegPerRad * s(k) : 0.0;
  motion.axis_spread_deg =
      s(0) > 0.0 ? 2.0 * kDegPerRad * std::atan(s.size() > 1 ? s(1) / s(0) : 0.0) : 0.0;
  motion.dominant_axis = Canonical(svd.matrixU().col(0));
  return motion;
}

std::string MotionReason(const MotionSummary& motion, const MotionOptions& options) {
  if (motion.distinct_orientations < 3) {
    return "the stations have only " + std::to_string(motion.distinct_orientations) +
           " distinct flange orientation" + (motion.distinct_orientations == 1 ? "" : "s") +
           " (X and Z need relative rotations about two different axes)";
  }
  if (motion.max_relative_rotation_deg < options.min_rotation_deg) {
    return Printf("the flange rotates by at most %.2g deg between stations",
                  motion.max_relative_rotation_deg);
  }
  if (motion.axis_spread_deg < options.min_axis_spread_deg) {
    return Printf("the stations' flange rotations are about nearly one axis (axis spread %.2g deg)",
                  motion.axis_spread_deg);
  }
  return "";
}

Observability AssessObservability(const Eigen::MatrixXd& information, double scene_length,
                                  const ObservabilityLimits& limits) {
  Observability out;
  const int p = static_cast<int>(information.rows());
  const InformationInverse<Eigen::Dynamic> inverse = InvertInformation<Eigen::Dynamic>(information);
  const PosePart parts[4] = {PosePart::kRotationX, PosePart::kTranslationX, PosePart::kRotationZ,
                             PosePart::kTranslationZ};
  if (inverse.singular) {
    out.singular = true;
    out.worst_sigma.setConstant(kInf);
    // The null space is a subspace: report per part the direction of it
    // that lies most in that part, worst (largest share) first.
    const Eigen::MatrixXd& N = inverse.null_space;
    std::vector<std::pair<double, UndeterminedDirection>> found;
    if (N.cols() > 0 && p >= 12) {
      Eigen::MatrixXd scaled = N.topRows(12);
      for (int b : {1, 3}) scaled.middleRows(3 * b, 3) /= scene_length;
      // Orthonormal basis of the (scaled) null directions' X, Z parts.
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeThinU);
      for (int k = 0; k < svd.singularValues().size(); ++k) {
        if (!(svd.singularValues()(k) > 1e-6 * std::max(1.0, svd.singularValues()(0)))) break;
        const Eigen::VectorXd u = svd.matrixU().col(k);
        int best = 0;
        for (int b = 1; b < 4; ++b) {
          if (u.segment<3>(3 * b).norm() > u.segment<3>(3 * best).norm()) best = b;
        }
        UndeterminedDirection d;
        d.part = parts[best];
        d.axis = Canonical(u.segment<3>(3 * best).normalized());
        d.sigma = kInf;
        const bool duplicate = std::any_of(found.begin(), found.end(), [&](const auto& f) {
          return f.second.part == d.part && std::abs(f.second.axis.dot(d.axis)) > 0.99;
        });
        if (!duplicate) found.push_back({u.segment<3>(3 * best).norm(), d});
      }
    }
    std::stable_sort(found.begin(), found.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& f : found) out.undetermined.push_back(f.second);
    return out;
  }
  const Eigen::MatrixXd& C = inverse.covariance;
  std::vector<std::pair<double, UndeterminedDirection>> found;
  for (int b = 0; b < 4; ++b) {
    const Eigen::Matrix3d block = C.block<3, 3>(3 * b, 3 * b);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(block);
    const double sigma = std::sqrt(std::max(0.0, eig.eigenvalues()(2)));
    out.worst_sigma(b) = sigma;
    const double limit = IsRotation(parts[b]) ? limits.max_rotation_sigma_deg / kDegPerRad
                                              : limits.max_translation_sigma * scene_length;
    if (!(sigma <= limit)) {
      UndeterminedDirection d;
      d.part = parts[b];
      d.axis = Canonical(eig.eigenvectors().col(2));
      d.sigma = sigma;
      found.push_back({sigma / limit, d});
    }
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& f : found) out.undetermined.push_back(f.second);
  return out;
}

std::string DescribeUndetermined(const UndeterminedDirection& direction, double scene_length,
                                 const PoseFrames& frames, const std::string& reason) {
  const bool rotation = IsRotation(direction.part);
  const bool of_x =
      direction.part == PosePart::kRotationX || direction.part == PosePart::kTranslationX;
  // w is in the source frame of its transform, v in the target frame (header).
  const std::string& frame = of_x ? (rotation ? frames.x_from : frames.x_to)
                                  : (rotation ? frames.z_from : frames.z_to);
  std::string where;
  if (frame == "camera" && std::abs(direction.axis.z()) >= std::cos(15.0 / kDegPerRad)) {
    where = "the optical axis";
  } else {
    where = Printf("[%.2f, %.2f, %.2f]", direction.axis.x(), direction.axis.y(), direction.axis.z()) +
            " in the " + frame + " frame";
  }
  std::string text = std::string(PartName(direction.part)) + (rotation ? " about " : " along ") +
                     where + " is not determined";
  if (std::isinf(direction.sigma)) {
    text += " (the information matrix is singular there)";
  } else if (rotation) {
    text += Printf(" (standard deviation %.3g deg)", direction.sigma * kDegPerRad);
  } else {
    text += Printf(" (standard deviation %.3g, %.3gx the scene's size %.3g)", direction.sigma,
                   direction.sigma / scene_length, scene_length);
  }
  if (!reason.empty()) text += ": " + reason;
  return text;
}

namespace {

// The motion test of CheckDetermined (header): the singular values of
// the relative rotation vectors of one side against the level that noise
// alone reaches.
Check MotionBeyondNoise(const std::vector<PosePair>& pairs, const NoiseModel& noise) {
  for (bool use_A : {false, true}) {
    const double sigma = use_A ? noise.A.rotation_rad : noise.B.rotation_rad;
    const double level = kMotionNoiseSigmas * sigma * std::sqrt(2.0 * (static_cast<double>(pairs.size()) - 1.0));
    const Eigen::Vector3d s = RelativeRotationSpread(pairs, use_A);
    const char* side = use_A ? "A" : "B";
    char figures[200];
    if (s(0) <= level) {
      std::snprintf(figures, sizeof(figures),
                    "the %s_i do not rotate beyond their noise (singular value %.3g deg of their relative "
                    "rotation vectors, noise alone gives up to %.3g deg): X and Z are not determined; "
                    "rotate the robot between stations",
                    side, kDegPerRad * s(0), kDegPerRad * level);
      return Failure(Status::kDegenerate, figures);
    }
    if (s(1) <= level) {
      std::snprintf(figures, sizeof(figures),
                    "the %s_i rotate about one axis within their noise (second singular value %.3g deg of "
                    "their relative rotation vectors, noise alone gives up to %.3g deg): ",
                    side, kDegPerRad * s(1), kDegPerRad * level);
      return Failure(Status::kDegenerate, std::string(figures) +
                                              "the translations of X and Z along it are not determined; "
                                              "rotate the robot about a second axis");
    }
  }
  return Check::Ok();
}

}  // namespace

Check CheckDetermined(const std::vector<PosePair>& pairs, const Rigid3& X, const Rigid3& Z,
                      const NoiseModel& noise, const ObservabilityLimits& limits, const PoseFrames& frames) {
  if (const Check motion = MotionBeyondNoise(pairs, noise); !motion.ok()) return motion;
  const double scene_length = CharacteristicLength(pairs);
  const Observability o = AssessObservability(InformationMatrix(pairs, X, Z, noise), scene_length, limits);
  if (o.determined()) return Check::Ok();
  std::vector<Eigen::Matrix3d> flange_rotations;
  for (const PosePair& pair : pairs) flange_rotations.push_back(pair.B.rotation);
  return Failure(Status::kDegenerate, DescribeUndetermined(o.undetermined.front(), scene_length, frames,
                                                           MotionReason(SummarizeMotion(flange_rotations))));
}

}  // namespace axzb
