// The cores of refine.h: RefineOnImages, PredictPixels and CrossValidate
// validate their input once and call these, which trust it; the image
// pipeline (pipeline.h), having validated its data set at its own entry,
// calls them directly. Trusted: valid options and camera, X0 and Z0 rigid,
// every station's robot pose rigid and its ids inside `points` (the
// target's Points()), each at most once, with finite pixels.
#ifndef AXZB_IMAGES_INTERNAL_REFINE_CORE_H_
#define AXZB_IMAGES_INTERNAL_REFINE_CORE_H_

#include <vector>

#include <Eigen/Core>

#include "axzb/core/rigid3.h"
#include "axzb/images/camera.h"
#include "axzb/images/refine.h"
#include "axzb/images/setup.h"

namespace axzb::internal {

RefineResult RefineCore(CameraSetup setup, const std::vector<Eigen::Vector3d>& points,
                        const CameraModel& camera, const std::vector<StationObservation>& stations,
                        const Rigid3& X0, const Rigid3& Z0, const RefineOptions& options);

std::vector<Eigen::Vector2d> PredictCore(CameraSetup setup, const std::vector<Eigen::Vector3d>& points,
                                         const CameraModel& camera, const Rigid3& X, const Rigid3& Z,
                                         const Rigid3& base_from_flange, const std::vector<int>& ids);

CrossValidationResult CrossValidateCore(CameraSetup setup, const std::vector<Eigen::Vector3d>& points,
                                        const std::vector<StationObservation>& stations,
                                        const FitFunction& fit, const CrossValidationOptions& options);

// The folds CrossValidate deals: the stations with points shuffled by
// `seed` and dealt round-robin into `folds` folds, each ascending.
std::vector<std::vector<int>> DealFolds(const std::vector<int>& with_points, int folds, uint64_t seed);

// A robust image cost of (X, Z, camera) on the stations' detections, to
// rank starts and compare refinements of one data set: the sum over every
// detected point of s^2 log(1 + |u^ - u|^2 / s^2) (Cauchy's loss, scale s
// px), a point behind the camera counting as an error of 100 s.
double RobustImageCost(CameraSetup setup, const std::vector<Eigen::Vector3d>& points,
                       const CameraModel& camera, const std::vector<StationObservation>& stations,
                       const Rigid3& X, const Rigid3& Z, double scale_px);

}  // namespace axzb::internal

#endif  // AXZB_IMAGES_INTERNAL_REFINE_CORE_H_
