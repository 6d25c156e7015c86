// The joint calibration of a whole cell: every X and Z of a labelled problem
// (core/labelled_problem.h) from all measurements together.
//
// The measurement graph. Unknowns are nodes, a measurement A_m X_x = Z_z B_m
// an edge between X_x and Z_z. Connected components are solved
// independently (a warning names them: nothing ties their frames together).
// An unknown is undetermined, and the calibration an error naming it, when
// it has fewer than 3 measurements, when its measurements hold no rotation
// (one flange orientation), or when the joint information matrix leaves a
// direction of it undetermined (model/observability.h, the same wording as
// the pose level).
//
// Methods:
//  - `ml` (the only one): the maximum-likelihood estimate (solvers/ml.h,
//    internal/ml_objective.h: the exact errors-in-variables objective) with
//    the noise model of each measurement (its labels' per-label levels, else
//    the default; without any model, each camera-target pair's noise
//    estimated from its residuals), under one of two models of the cell.
//    Start: per component of the graph, `kronecker` (kronecker.h) on the
//    camera-target pair with most measurements that determines its X and Z
//    alone, then every unknown next to a known one by averaging A X B^-1 or
//    A^-1 Z B over their measurements (a spanning tree of the graph).
//  - Every other method solves one camera-target pair: with labelled input
//    it is refused with a message that says to use ml.
//
// The strict model (options.rigid_cell): one X per X label and one Z per Z
// label bind every measurement exactly, A_m X_x(m) = Z_z(m) B_m; the
// report's `rigid_cell` is true, the pooling spreads 0, `pair_unknowns`
// empty.
//
// Partial pooling (the default): a real cell is not exactly rigid (time
// offsets, per-camera detection biases, mounts that flex), so each
// camera-target pair p = (x, z) has its own unknowns, deviating from the
// shared ones in the noise model's convention (R (+) w = R Exp(w),
// t (+) v = t + v; simulation/cell.h `nonrigid` draws them so):
//     X_p = X_x (+) dX_p,   Z_p = Z_z (+) dZ_p,
//     dX_p, dZ_p ~ N(0, diag(tau_r^2 I3, tau_t^2 I3)),
// and measurement m of pair p is A_m X_p = Z_p B_m, with the likelihood of
// the strict model (the same objective, the pair's own unknowns in place of
// the shared ones). The spreads tau_r (rad per axis) and tau_t (length per
// axis) are common to every pair and both sides. An unknown that is in one
// pair only has no deviation of its own (it could not be told apart from
// the shared one): that pair uses it directly.
//  - Given tau, the estimate is the mode of the posterior of the shared and
//    own unknowns (flat prior on the shared ones):
//        min 1/2 sum_m s_m(X_p(m), Z_p(m)) + 1/2 sum_p |dX_p|^2_T + |dZ_p|^2_T,
//    s_m the measurement's ml cost, T = diag(tau_r^2 I3, tau_t^2 I3) (the
//    ties of ml_objective.h), by Levenberg-Marquardt from the strict fit.
//  - tau is estimated by (restricted) maximum likelihood, the unknowns and
//    deviations integrated out under the Laplace approximation at that
//    mode (posterior covariance C = F^-1, F the Gauss-Newton information
//    with the prior, its change with the mode neglected): its stationary
//    point is the fixed point of the EM update of a
//    random-effects variance (Laird and Ware 1982, "Random-effects models
//    for longitudinal data", Biometrics 38; Dempster, Rubin and Tsutakawa
//    1981; the hierarchical normal model of Gelman et al., Bayesian Data
//    Analysis, ch. 5),
//        tau_r^2 = 1/(3 D) sum_d (|d_w|^2 + tr Cov(d_w)),
//        tau_t^2 = 1/(3 D) sum_d (|d_v|^2 + tr Cov(d_v)),
//    over the D deviations d = (d_w, d_v) at the mode, Cov(d) from C (the
//    Schur complement on the shared unknowns). The fixed point is found in
//    log tau^2 by secant steps on the EM map (which alone would crawl),
//    from 3x the measurements' RMS noise per axis, to a quarter of its
//    standard error sqrt(2 / gamma), gamma = sum (1 - Var(d) / tau^2) over
//    the deviations' axes (the number the data determine; MacKay 1992); the
//    noise (when estimated) is re-estimated per pair from its residuals
//    under its own unknowns each round; the last mode is iterated on to
//    rounding. A spread whose update still shrinks at 1e-2 of the noise is
//    at the boundary and reported as 0; when both are, the cell is rigid as
//    far as the data tell and the estimate is the strict one (tau -> 0
//    binds X_p = X_x, Z_p = Z_z).
//  - A pair with many well-spread measurements determines its own X_p and
//    Z_p nearly alone; a weak pair (little rotation) borrows the shared
//    unknowns through the prior, along the directions its data leave loose.
//  - Report: `rigid_cell` false, `pooling_rotation_deg` and
//    `pooling_translation` the estimated tau_r (degrees) and tau_t,
//    `pair_unknowns` each pair's own X_p and Z_p with their posterior
//    uncertainty, the residuals under each pair's own X_p and Z_p. X and Z
//    are the shared unknowns, the centres of the pairs' own ones; their
//    uncertainty and covariance are the posterior covariance of the centres
//    at the estimated tau (the deviations integrated out, tau's own
//    uncertainty not included), so an unknown seen in few pairs is
//    uncertain by about tau / sqrt(its pairs) at least. The observability of
//    every unknown is judged on the strict model.
//  - No unknown in two pairs or more: nothing tells the deviations apart
//    from the shared unknowns; the answer is the strict one, with a
//    warning (so too, naming the reason, when the pooled solve fails).
//
// Not available with labelled input, and refused with a message naming the
// option: `robust`, `certify`, `repeat` other than 1.
#ifndef AXZB_CALIBRATION_LABELLED_H_
#define AXZB_CALIBRATION_LABELLED_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/calibration/calibrate.h"
#include "axzb/core/labelled_problem.h"
#include "axzb/core/status.h"
#include "axzb/model/metrics.h"

namespace axzb {

// One camera-target pair of unknowns that shares measurements.
struct GraphEdge {
  int x = 0;
  int z = 0;
  int measurements = 0;
};

struct MeasurementGraph {
  std::vector<GraphEdge> edges;
  int components = 0;
  std::vector<int> x_component, z_component;  // per label index
};

// The expected RMS errors of one unknown (uncertainty.h convention).
struct UnknownUncertainty {
  double rotation_deg = 0.0;
  double translation = 0.0;
};

// One camera-target pair's own unknowns under partial pooling (header).
struct PairUnknowns {
  int x = 0;  // label indices
  int z = 0;
  Rigid3 X, Z;
  UnknownUncertainty X_uncertainty, Z_uncertainty;
};

struct LabelledCalibrationReport : Outcome {
  using Outcome::Outcome;

  Method method = Method::kMl;
  std::vector<Rigid3> X, Z;  // by x_labels, z_labels index
  MeasurementGraph graph;
  // Per unknown, and the joint covariance over (w, v) of X_0..X_{Kx-1},
  // Z_0..Z_{Kz-1} (rotations in radians); empty when not computed.
  std::vector<UnknownUncertainty> X_uncertainty, Z_uncertainty;
  Eigen::MatrixXd covariance;
  // Partial pooling (header): the estimated per-axis spreads tau_r (in
  // degrees) and tau_t of the pairs' own X and Z about the shared ones (0
  // with rigid_cell, or at the boundary), the rounds of their search, and
  // every pair's own unknowns (graph.edges order; empty with rigid_cell).
  double pooling_rotation_deg = 0.0;
  double pooling_translation = 0.0;
  int pooling_rounds = 0;
  bool rigid_cell = false;
  std::vector<PairUnknowns> pair_unknowns;
  // Every measurement's residual under the final estimate (its pair's own
  // X and Z with pooling), input order.
  std::vector<PairResidual> residuals;
  std::optional<std::vector<bool>> inliers;
  double solve_seconds = 0.0;
  std::vector<std::string> warnings;
};

// Validates once (CheckLabelledProblem, the options), inverts conventions
// (options.invert_A / invert_B), then solves (header). Uses options.method,
// solver, invert_A, invert_B, rigid_cell, caller (for the messages);
// refuses robust, certify and repeat != 1.
LabelledCalibrationReport CalibrateLabelled(const LabelledProblem& problem,
                                            const CalibrateOptions& options = {});

}  // namespace axzb

#endif  // AXZB_CALIBRATION_LABELLED_H_
