// The planner (planning/plan.h) on the candidates a user has: flange poses
// given, or sampled in a robot's joint space (SampleJointSpace), kept only
// where the camera would see the whole target (VisibleCandidates) when a
// view constraint is given. What `axzb plan` and axzb.plan run.
#ifndef AXZB_CANDIDATES_PLAN_REQUEST_H_
#define AXZB_CANDIDATES_PLAN_REQUEST_H_

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "axzb/candidates/candidates.h"
#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/planning/plan.h"
#include "axzb/simulation/kinematics.h"

namespace axzb {

struct PlanRequest {
  Rigid3 X;  // the current estimate, or a rough guess
  Rigid3 Z;
  NoiseModel noise;
  std::vector<PosePair> pairs;     // already measured; may be empty
  std::vector<Rigid3> candidates;  // base_from_flange; or empty, with `robot`
  // Sampled when there are no candidates: `samples` joint vectors of the
  // robot, seeded by `seed`.
  std::optional<Robot> robot;
  int samples = 10000;
  uint64_t seed = 1;
  // Only candidates with a usable view of the target (candidates.h).
  std::optional<ViewConstraint> view;
  // Stations to choose when the caller has no count of its own.
  std::optional<int> count;
};

struct PlanOutcome {
  Plan plan;  // station indices are into `candidates`
  // Every candidate before the view constraint (given or sampled), the
  // joints of sampled ones, and how many had a usable view.
  std::vector<Rigid3> candidates;
  std::vector<Eigen::VectorXd> joints;
  int usable = 0;
};

// Samples the candidates (robot), applies the view constraint, plans with
// PlanStations. kInvalidInput when fewer candidates remain than
// options.count ("candidates: only 12 of 50 candidates have a usable view
// of the target, fewer than the 20 stations asked for"); otherwise as
// PlanStations and VisibleCandidates fail.
StatusOr<PlanOutcome> PlanFromRequest(const PlanRequest& request, const PlanOptions& options);

}  // namespace axzb

#endif  // AXZB_CANDIDATES_PLAN_REQUEST_H_
