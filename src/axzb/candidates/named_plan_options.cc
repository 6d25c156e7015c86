#include "axzb/candidates/named_plan_options.h"

#include "axzb/simulation/kinematics.h"

namespace axzb {

StatusOr<NamedPlan> ApplyNamedPlanOptions(const NamedPlanOptions& named, PlanRequest request) {
  const auto invalid = [](const std::string& message) {
    return Failure(Status::kInvalidOptions, message);
  };
  const std::optional<PlanCriterion> criterion = StringToPlanCriterion(named.criterion);
  if (!criterion) return invalid("criterion: '" + named.criterion + "' is not a criterion (known: a, d)");
  if (named.robot) {
    std::optional<Robot> robot = StringToRobot(*named.robot);
    if (!robot) {
      return invalid("robot: '" + *named.robot + "' is not a built-in robot (known: " + RobotNames() + ")");
    }
    request.robot = std::move(robot);
    request.candidates.clear();
  }
  if (named.samples) {
    if (*named.samples < 1) return invalid("samples: must be >= 1");
    request.samples = *named.samples;
  }
  if (named.seed) request.seed = *named.seed;
  NamedPlan out;
  out.options.count = named.count ? *named.count : request.count.value_or(kDefaultPlanCount);
  out.options.criterion = *criterion;
  out.options.exchange_passes = named.exchange_passes;
  out.options.guard_rounds = named.guard_rounds;
  out.options.order_path = named.order_path;
  std::string error;
  if (!out.options.IsValid(&error)) return invalid(error);
  out.request = std::move(request);
  return out;
}

}  // namespace axzb
