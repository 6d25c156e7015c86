#include "axzb/candidates/plan_request.h"

#include <string>

namespace axzb {

StatusOr<PlanOutcome> PlanFromRequest(const PlanRequest& request, const PlanOptions& options) {
  PlanOutcome out;
  out.candidates = request.candidates;
  if (out.candidates.empty() && request.robot) {
    if (request.samples < 1) return Failure(Status::kInvalidOptions, "samples: must be >= 1");
    JointSamples samples = SampleJointSpace(*request.robot, request.samples, request.seed);
    out.candidates = std::move(samples.base_from_flange);
    out.joints = std::move(samples.joints);
  }
  std::vector<int> usable(out.candidates.size());
  for (size_t i = 0; i < usable.size(); ++i) usable[i] = static_cast<int>(i);
  if (request.view) {
    StatusOr<std::vector<int>> visible =
        VisibleCandidates(out.candidates, request.X, request.Z, *request.view);
    if (!visible.ok()) return visible.check;
    usable = std::move(visible.value);
  }
  out.usable = static_cast<int>(usable.size());
  if (out.usable < options.count) {
    return Failure(Status::kInvalidInput,
                   "candidates: only " + std::to_string(usable.size()) + " of " +
                       std::to_string(out.candidates.size()) + " candidates" +
                       (request.view ? " have a usable view of the target" : "") +
                       ", fewer than the " + std::to_string(options.count) + " stations asked for");
  }
  PlanInput input;
  input.X = request.X;
  input.Z = request.Z;
  input.noise = request.noise;
  input.pairs = request.pairs;
  for (int i : usable) input.candidates.push_back(out.candidates[i]);
  StatusOr<Plan> plan = PlanStations(input, options);
  if (!plan.ok()) return plan.check;
  for (PlannedStation& s : plan.value.stations) s.index = usable[s.index];
  out.plan = std::move(plan.value);
  return out;
}

}  // namespace axzb
