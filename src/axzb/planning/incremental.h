// Incremental calibration: adding stations to an existing calibration
// without solving again from scratch.
//
// The state is the estimate (X, Z) and the information F of the stations
// already in (uncertainty.h), which stands for them as a Gaussian prior on
// the perturbation delta = (w_X, v_X, w_Z, v_Z) from the estimate
// (X' = R_X Exp(w_X), t_X + v_X; likewise Z). Adding stations j minimizes
//     delta^T F delta + sum_j |r_j(X (+) delta, Z (+) delta)|^2
// (r_j the whitened residual, WhitenPair) by Gauss-Newton from delta = 0,
// then F += sum_j G_j^T G_j at the new estimate: an extended information
// filter. One update costs O(new stations) and a 12 x 12 solve per step,
// whatever the number of stations already in. The result agrees with the
// batch `ml` estimate to first order (to a small fraction of its standard
// deviation: the old stations' linearization is not revisited); Polish()
// runs the batch refinement (RefineMl, ml.h) from the current estimate over
// every station kept, and then agrees with `ml` to its convergence.
#ifndef AXZB_PLANNING_INCREMENTAL_H_
#define AXZB_PLANNING_INCREMENTAL_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"
#include "axzb/core/status.h"
#include "axzb/model/uncertainty.h"
#include "axzb/solvers/ml.h"

namespace axzb {

struct IncrementalOptions {
  // Gauss-Newton steps per update; stops early once a step is below
  // step_tolerance (in units of the estimate's standard deviation).
  int max_iterations = 10;
  double step_tolerance = 1e-10;
  // The batch refinement of Polish() and of Start().
  MlOptions ml;

  bool IsValid(std::string* error) const;
};

class IncrementalCalibration {
 public:
  // A batch `ml` calibration of `problem` (which must carry a noise model
  // with a scale); fails as SolveMl fails.
  static StatusOr<IncrementalCalibration> Start(const Problem& problem,
                                                const IncrementalOptions& options = {});
  // From an existing calibration: its estimate, noise model and the
  // information of its stations (the inverse of its covariance; the pairs
  // themselves are not needed, but Polish() then only covers those added).
  static StatusOr<IncrementalCalibration> FromCalibration(
      const Rigid3& X, const Rigid3& Z, const NoiseModel& noise,
      const Eigen::Matrix<double, 12, 12>& information, const IncrementalOptions& options = {});
  // The same from the calibration's covariance C (uncertainty.h), its
  // information being F = C^-1 (numerics' InvertInformation, one threshold
  // for the library); kInvalidInput "covariance: singular" when C is not
  // invertible.
  static StatusOr<IncrementalCalibration> FromCovariance(
      const Rigid3& X, const Rigid3& Z, const NoiseModel& noise,
      const Eigen::Matrix<double, 12, 12>& covariance, const IncrementalOptions& options = {});

  // Adds stations (checked as calibrate checks pairs) and updates the
  // estimate (header). kInvalidInput on bad pairs; kDegenerate when the
  // information stays singular.
  Check Add(const std::vector<PosePair>& pairs);
  // The batch refinement over every pair kept (header); kInvalidInput for a
  // state started FromCalibration (its first pairs are not kept).
  Check Polish();

  const Rigid3& X() const { return X_; }
  const Rigid3& Z() const { return Z_; }
  const NoiseModel& noise() const { return noise_; }
  const Eigen::Matrix<double, 12, 12>& information() const { return information_; }
  const std::vector<PosePair>& pairs() const { return pairs_; }
  // The first-order covariance C = F^-1; kDegenerate while F is singular.
  StatusOr<Uncertainty> uncertainty() const { return UncertaintyFromInformation(information_); }
  int gauss_newton_steps() const { return steps_; }  // of the last Add

  IncrementalCalibration() = default;

 private:
  Rigid3 X_, Z_;
  NoiseModel noise_;
  Eigen::Matrix<double, 12, 12> information_ = Eigen::Matrix<double, 12, 12>::Zero();
  std::vector<PosePair> pairs_;
  bool has_all_pairs_ = true;
  IncrementalOptions options_;
  int steps_ = 0;
};

}  // namespace axzb

#endif  // AXZB_PLANNING_INCREMENTAL_H_
