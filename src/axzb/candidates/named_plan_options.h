// The plan's options as a user names them (the CLI's flags of `axzb plan`,
// the keywords of axzb.plan): the criterion and the robot by name, the
// count, samples and seed as overrides of the request's. One mapping onto
// PlanOptions and the PlanRequest, for both.
#ifndef AXZB_CANDIDATES_NAMED_PLAN_OPTIONS_H_
#define AXZB_CANDIDATES_NAMED_PLAN_OPTIONS_H_

#include <cstdint>
#include <optional>
#include <string>

#include "axzb/candidates/plan_request.h"
#include "axzb/core/status.h"
#include "axzb/planning/plan.h"

namespace axzb {

// The default number of stations when neither the caller nor the request
// gives one.
constexpr int kDefaultPlanCount = 10;

struct NamedPlanOptions {
  std::optional<int> count;          // absent: the request's count, else kDefaultPlanCount
  std::string criterion = PlanCriterionToString(PlanOptions().criterion);  // "a" or "d"
  // A built-in robot (StringToRobot, simulation/kinematics.h) whose
  // joint-space samples replace the request's candidates.
  std::optional<std::string> robot;
  std::optional<int> samples;        // absent: the request's
  std::optional<uint64_t> seed;      // absent: the request's
  int exchange_passes = PlanOptions().exchange_passes;
  int guard_rounds = PlanOptions().guard_rounds;
  bool order_path = false;
};

struct NamedPlan {
  PlanRequest request;  // with the overrides applied
  PlanOptions options;
};

// kInvalidOptions with a one-line message naming the option for an unknown
// criterion ("criterion: 'e' is not a criterion (known: a, d)") or robot
// ("robot: 'kuka' is not a built-in robot (known: puma560, ur5)"), samples
// below 1, or options that are not PlanOptions::IsValid.
StatusOr<NamedPlan> ApplyNamedPlanOptions(const NamedPlanOptions& named, PlanRequest request);

}  // namespace axzb

#endif  // AXZB_CANDIDATES_NAMED_PLAN_OPTIONS_H_
