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
//  - `ml` (the only one): the maximum-likelihood estimate of every unknown
//    at once (solvers/ml.h, internal/ml_objective.h), with the noise model
//    of each measurement (its labels' per-label levels, else the default;
//    without any model, each camera-target pair's noise estimated from its
//    residuals), under the strict model: one X per X label and one Z per Z
//    label bind every measurement exactly (`rigid_cell` in the report is
//    true, and the pooling spreads are 0). Partial pooling (each
//    camera-target pair's own X and Z deviating from the shared ones under a
//    zero-mean prior whose scale the data estimate) is not implemented.
//    Start: per component of the graph, `kronecker` (kronecker.h) on the
//    camera-target pair with most measurements that determines its X and Z
//    alone, then every unknown next to a known one by averaging A X B^-1 or
//    A^-1 Z B over their measurements (a spanning tree of the graph).
//  - Every other method solves one camera-target pair: with labelled input
//    it is refused with a message that says to use ml.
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

struct LabelledCalibrationReport : Outcome {
  using Outcome::Outcome;

  Method method = Method::kMl;
  std::vector<Rigid3> X, Z;  // by x_labels, z_labels index
  MeasurementGraph graph;
  // Per unknown, and the joint covariance over (w, v) of X_0..X_{Kx-1},
  // Z_0..Z_{Kz-1} (rotations in radians); empty when not computed.
  std::vector<UnknownUncertainty> X_uncertainty, Z_uncertainty;
  Eigen::MatrixXd covariance;
  // Partial pooling: the estimated per-axis spread of the pairs' own X and
  // Z about the shared ones (0 with rigid_cell).
  double pooling_rotation_deg = 0.0;
  double pooling_translation = 0.0;
  bool rigid_cell = false;
  // Every measurement's residual under the final estimate (its pair's own
  // X and Z with pooling), input order.
  std::vector<PairResidual> residuals;
  std::optional<std::vector<bool>> inliers;
  double solve_seconds = 0.0;
  std::vector<std::string> warnings;
};

// Validates once (CheckLabelledProblem, the options), inverts conventions
// (options.invert_A / invert_B), then solves (header). Uses options.method,
// solver, invert_A, invert_B, caller (for the messages); refuses robust,
// certify and repeat != 1.
LabelledCalibrationReport CalibrateLabelled(const LabelledProblem& problem,
                                            const CalibrateOptions& options = {});

}  // namespace axzb

#endif  // AXZB_CALIBRATION_LABELLED_H_
