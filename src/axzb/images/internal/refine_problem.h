// The Ceres pieces of the image refinement (refine.h): the manifolds of its
// parameter blocks, and the per-point residual blocks that read one shared
// evaluation of every image.
//
// Parameter blocks:
//   X, Z        7 doubles, Eigen quaternion (x, y, z, w) then translation, on
//               RigidManifold: Plus(x, (w, v)) = (R Exp(w), t + v), the
//               library's right perturbation (docs/formats.md). Ceres'
//               ProductManifold<EigenQuaternionManifold, EuclideanManifold<3>>
//               is not that: its quaternion Plus multiplies on the left,
//               Exp(delta) q with the angle 2 |delta|.
//   intrinsics  (fx, fy, cx, cy), Euclidean, or on IntrinsicsManifold when
//               the aspect ratio or the principal point is held.
//   distortion  OpenCV's coefficients, Euclidean or on ceres::SubsetManifold
//               (single coefficients held); absent when there are none.
// What is not refined is SetParameterBlockConstant.
//
// Evaluation: one residual block of 2 residuals per detected point, so that
// a robust loss acts per point. Projecting each point alone would call
// cv::projectPoints once per point; instead ReprojectionCache (a
// ceres::EvaluationCallback) projects every image's points in one call each
// time Ceres moves to a new point, and the residual blocks copy from it.
#ifndef AXZB_IMAGES_INTERNAL_REFINE_PROBLEM_H_
#define AXZB_IMAGES_INTERNAL_REFINE_PROBLEM_H_

#include <vector>

#include <ceres/ceres.h>

#include "axzb/images/internal/reprojection.h"
#include "axzb/images/setup.h"

namespace axzb {

// SE(3) as (q, t), q a unit quaternion in Eigen's order, with
// Plus(x, (w, v)) = (q (x) q(Exp(w)), t + v) and
// Minus(y, x) = (Log(R_x^T R_y), t_y - t_x).
class RigidManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  // [ 0.5 (w I + [v]x)  0 ]   with q = (v, w): d q(x) q(Exp(w)) / d w at 0
  // [ -0.5 v^T          0 ]
  // [ 0                 I ]
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  // [ QuaternionToTangent(q)  0 ; 0  I ]
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

// (fx, fy, cx, cy) with the aspect ratio fy / fx and/or the principal point
// held. Tangent: df (aspect held: fy moves by df fy / fx, keeping the ratio)
// or (dfx, dfy), then (dcx, dcy) unless the principal point is held. Linear:
// Plus(x, d) = x + P(x) d with P(x) the PlusJacobian.
class IntrinsicsManifold final : public ceres::Manifold {
 public:
  IntrinsicsManifold(bool fix_aspect_ratio, bool fix_principal_point)
      : fix_aspect_(fix_aspect_ratio), fix_pp_(fix_principal_point) {}
  int AmbientSize() const override { return 4; }
  int TangentSize() const override { return (fix_aspect_ ? 1 : 2) + (fix_pp_ ? 0 : 2); }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

 private:
  const bool fix_aspect_, fix_pp_;
};

// The parameter blocks' storage.
struct RefineParameters {
  double x[7];  // X: q (x, y, z, w), t
  double z[7];  // Z
  double intrinsics[4];  // fx, fy, cx, cy
  std::vector<double> distortion;

  static RefineParameters From(const Rigid3& X, const Rigid3& Z, const Eigen::Matrix3d& K,
                               const std::vector<double>& dist);
  Rigid3 X() const;
  Rigid3 Z() const;
  Eigen::Matrix3d K() const;
};

// Every image linearized at the parameters' current values, refreshed when
// Ceres moves (or first asks for Jacobians at a point).
class ReprojectionCache final : public ceres::EvaluationCallback {
 public:
  ReprojectionCache(CameraSetup setup, const std::vector<ImagePoints>& images,
                    const RefineParameters& parameters)
      : setup_(setup), images_(images), parameters_(parameters), lin_(images.size()) {}
  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override;
  const ImageLinearization& image(size_t i) const { return lin_[i]; }

 private:
  const CameraSetup setup_;
  const std::vector<ImagePoints>& images_;
  const RefineParameters& parameters_;
  std::vector<ImageLinearization> lin_;
  bool valid_ = false, has_jacobians_ = false;
};

// The 2 residuals of point `point` of image `image`, read from the cache.
// Parameter blocks: X (7), Z (7), intrinsics (4)[, distortion (n)]. Fails
// the evaluation (Ceres then shrinks the step) when the point is not in
// front of the camera.
class PointCost final : public ceres::CostFunction {
 public:
  PointCost(const ReprojectionCache& cache, size_t image, int point, int num_distortion);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const ReprojectionCache& cache_;
  const size_t image_;
  const int point_;
  const int num_distortion_;
};

}  // namespace axzb

#endif  // AXZB_IMAGES_INTERNAL_REFINE_PROBLEM_H_
