// The objective of `ml` (ml.h) and its minimization, over any number of
// unknowns: measurements A_m X_{x(m)} = Z_{z(m)} B_m, each naming its X
// and its Z (one of each for a single camera and target).
//
// The noise model (problem.h): A_m = A^_m (+) n_Am, B_m = B^_m (+) n_Bm with
// n ~ N(0, diag(sr^2 I, st^2 I)) per side and A^_m = Z B^_m X^-1. The
// negative log-likelihood, the true flange poses B^_m being nuisance
// parameters (errors in variables) when B is noisy, is
//     1/2 sum_m |n_Am|^2_A + |n_Bm|^2_B,
//     n_Am = A_m (-) Z B^_m X^-1 = e(A_m, B^_m),   n_Bm = B^_m (-) B_m
// (residual.h). The B^_m are eliminated per measurement (variable
// projection): for given unknowns, each B^_m is optimized by Gauss-Newton
// steps in the Woodbury form
//     e' = e - K r_B,  K = (d e / d B^) (d r_B / d B^)^-1,
//     S = Sigma_A + K Sigma_B K^T,  r_B <- -Sigma_B K^T S^-1 e',
// which stays well conditioned when one side is (nearly) exact; at its
// fixed point the measurement's cost is s_m = e'^T S^-1 e' exactly, and its
// gradient with respect to the unknowns is J^T S^-1 e' (envelope theorem).
// Without noise on B, B^_m = B_m and S = Sigma_A. A robust loss rho (ml.h)
// applies to each s_m; the objective is 1/2 sum_m rho(s_m).
//
// Ties (partial pooling, calibration/labelled.h): a tie makes one unknown,
// the member T_m, a Gaussian deviate of another of the same side, the
// centre T_c, in the perturbation convention of the noise model:
//     T_m = T_c (+) d,  d = (Log(R_c^T R_m), t_m - t_c) ~ N(0, diag(sr^2 I, st^2 I)),
// which adds 1/2 d^T Sigma^-1 d to the objective (the negative log of the
// prior; the robust loss applies to the measurements only). Its derivatives
// for right perturbations of the member and of the centre are
//     d d / d(w_m, v_m) = diag(Jr^-1(d_w), I),  d d / d(w_c, v_c) = -diag(Jr^-1(d_w)^T, I)
// (Jr^-1(w)^T = Jl^-1(w), so3.h). With ties the normal equations, sparse
// when each member is tied to one centre and measured only with its own
// pair, are factored sparsely (simplicial LDL^T, AMD ordering).
//
// Minimization: Levenberg-Marquardt on the unknowns (right perturbations
// (w, v) of each X and Z, docs/formats.md) over that profile, the normal
// equations sum_m rho'(s_m) J^T S^-1 J (iteratively reweighted with a
// loss), a step accepted only when it lowers the objective. Convergence is
// verified, not assumed: at the end, the Newton decrement g^T H^-1 g / 2 (the
// decrease a full Newton step would still give) must be below
// kMlDecrementTolerance (1 + objective), or, when no step lowers the
// objective any more, the Newton step itself below rounding of the
// parameters (1e-10 rad, 1e-10 of the data's length scale): exact data,
// whose objective is rounding noise.
#ifndef AXZB_SOLVERS_INTERNAL_ML_OBJECTIVE_H_
#define AXZB_SOLVERS_INTERNAL_ML_OBJECTIVE_H_

#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/model/residual.h"
#include "axzb/solvers/ml.h"

namespace axzb::internal {

constexpr double kMlDecrementTolerance = 1e-10;

// One measurement: its pair, the indices of its X and Z, its noise model
// (floored: FloorNoise) and whether B carries noise (B^ is then a nuisance
// parameter).
struct MlTerm {
  PosePair pair;
  int x = 0;
  int z = 0;
  NoiseModel noise;
  bool noisy_b = false;
};

struct MlUnknowns {
  std::vector<Rigid3> X, Z;
};

// A tie (header): unknowns[center] and unknowns[member] of X (x_side) or
// of Z, the deviation's per-axis deviations (both > 0).
struct MlTie {
  bool x_side = true;
  int center = 0;
  int member = 0;
  NoiseLevel spread;
};

// d of a tie and its derivatives (header).
struct MlTieLinearization {
  Vector6d deviation;
  Matrix6d d_member;
  Matrix6d d_center;
};
MlTieLinearization LinearizeTie(const MlTie& tie, const MlUnknowns& unknowns);

// The unknowns and, per term, the current B^_m.
struct MlState {
  MlUnknowns unknowns;
  std::vector<Rigid3> B_hat;
};

// rho and rho' of the loss (ml.h).
struct MlRho {
  MlLoss loss = MlLoss::kNone;
  double scale = 4.1;
  double Value(double s) const;
  double Derivative(double s) const;
};

// Terms with one X and one Z (indices 0) from a problem and one noise model
// (floored with the data's characteristic length).
std::vector<MlTerm> TermsOf(const std::vector<PosePair>& pairs, const NoiseModel& noise);

// A state at (X, Z) with B^_m = B_m.
MlState StartState(const std::vector<MlTerm>& terms, const MlUnknowns& unknowns);

// Optimizes every B^_m of `state` for its unknowns and returns the
// objective 1/2 sum rho(s_m); `s` (if given) receives each s_m.
double ProfileObjective(const std::vector<MlTerm>& terms, const MlRho& rho, MlState* state,
                        std::vector<double>* s = nullptr);

struct MlMinimization {
  MlState state;
  double objective = 0.0;
  double start_objective = 0.0;
  int iterations = 0;
  bool converged = false;
  double decrement = 0.0;  // g^T H^-1 g / 2 at the end
};

// The objective includes the ties' terms when `ties` is not empty. Without
// `polish`, it stops once converged instead of iterating on to rounding (an
// intermediate solve whose answer is refined later).
MlMinimization MinimizeMlObjective(const std::vector<MlTerm>& terms, const MlRho& rho,
                                   MlState start, int max_iterations,
                                   const std::vector<MlTie>& ties = {}, bool polish = true);

// Where one full Gauss-Newton step from `start` lands, on the first-order
// linearization at its B^ (not settled: a cheap probe of the basin).
MlUnknowns GaussNewtonLanding(const std::vector<MlTerm>& terms, const MlRho& rho, MlState start);

// sum_m J_m^T S_m^-1 J_m at the state (every term weighted 1), parameters
// (w_X0, v_X0, ..., w_Z0, v_Z0, ...): the information of the unknowns; with
// ties, plus each tie's D^T Sigma^-1 D (the prior's information).
Eigen::MatrixXd MlInformation(const std::vector<MlTerm>& terms, const MlState& state,
                              const std::vector<MlTie>& ties = {});

}  // namespace axzb::internal

#endif  // AXZB_SOLVERS_INTERNAL_ML_OBJECTIVE_H_
