// Accuracy metrics: against a ground truth, and against the data.
#ifndef AXZB_MODEL_METRICS_H_
#define AXZB_MODEL_METRICS_H_

#include <vector>

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"

namespace axzb {

// Residual of one pair in equation (1), split as in (3) and (4):
// rotation: the angle between R_A R_X and R_Z R_B, in degrees;
// translation: ||R_A t_X + t_A - R_Z t_B - t_Z||, in the data's unit.
struct PairResidual {
  double rotation_deg = 0.0;
  double translation = 0.0;
};

struct TruthError {
  // The paper's metric ||X^ - X||_F^2 + ||Z^ - Z||_F^2 on the 4x4 matrices.
  // It adds squared length units to unitless rotation entries, so with
  // translations in mm it is dominated by translation.
  double paper_error = 0.0;
  double rot_err_x_deg = 0.0;  // geodesic angle between R_X^ and R_X
  double trans_err_x = 0.0;    // ||t_X^ - t_X||
  double rot_err_z_deg = 0.0;
  double trans_err_z = 0.0;
};

TruthError CompareToTruth(const Rigid3& X, const Rigid3& Z,
                          const Rigid3& X_true, const Rigid3& Z_true);

// The 12-vector (w_X, v_X, w_Z, v_Z) with X = X_true (+) (w_X, v_X), i.e.
// R_X = R_X_true Exp(w_X), t_X = t_X_true + v_X (docs/formats.md convention),
// likewise Z. Its covariance is what Uncertainty estimates.
Eigen::Matrix<double, 12, 1> ErrorVector(const Rigid3& X, const Rigid3& Z,
                                         const Rigid3& X_true, const Rigid3& Z_true);

// Residual of every pair in A_i X = Z B_i (see PairResidual), input order.
std::vector<PairResidual> PairResiduals(const std::vector<PosePair>& pairs,
                                        const Rigid3& X, const Rigid3& Z);

// Root mean square of each component.
PairResidual RmsResidual(const std::vector<PairResidual>& residuals);

}  // namespace axzb

#endif  // AXZB_MODEL_METRICS_H_
