#include "axzb/candidates/named_plan_options.h"

#include <gtest/gtest.h>

#include "axzb/simulation/kinematics.h"

namespace axzb {
namespace {

PlanRequest RequestWithCandidates(int n) {
  PlanRequest request;
  request.candidates.assign(n, Rigid3());
  return request;
}

TEST(NamedPlanOptions, TheDefaultsAndTheRequestsCount) {
  const StatusOr<NamedPlan> plain = ApplyNamedPlanOptions(NamedPlanOptions(), RequestWithCandidates(3));
  ASSERT_TRUE(plain.ok()) << plain.check.message;
  EXPECT_EQ(plain.value.options.count, kDefaultPlanCount);
  EXPECT_EQ(plain.value.options.criterion, PlanCriterion::kA);
  EXPECT_EQ(plain.value.options.exchange_passes, PlanOptions().exchange_passes);
  EXPECT_EQ(plain.value.request.candidates.size(), 3u);
  // The request's count, unless the caller gives one.
  PlanRequest request = RequestWithCandidates(3);
  request.count = 7;
  EXPECT_EQ(ApplyNamedPlanOptions(NamedPlanOptions(), request).value.options.count, 7);
  NamedPlanOptions named;
  named.count = 4;
  named.criterion = "d";
  named.order_path = true;
  const StatusOr<NamedPlan> own = ApplyNamedPlanOptions(named, request);
  ASSERT_TRUE(own.ok()) << own.check.message;
  EXPECT_EQ(own.value.options.count, 4);
  EXPECT_EQ(own.value.options.criterion, PlanCriterion::kD);
  EXPECT_TRUE(own.value.options.order_path);
}

TEST(NamedPlanOptions, ARobotReplacesTheCandidatesAndSamplesAndSeedOverride) {
  NamedPlanOptions named;
  named.robot = "ur5";
  named.samples = 400;
  named.seed = 3;
  const StatusOr<NamedPlan> plan = ApplyNamedPlanOptions(named, RequestWithCandidates(5));
  ASSERT_TRUE(plan.ok()) << plan.check.message;
  ASSERT_TRUE(plan.value.request.robot.has_value());
  EXPECT_EQ(plan.value.request.robot->name, Ur5().name);
  EXPECT_TRUE(plan.value.request.candidates.empty());
  EXPECT_EQ(plan.value.request.samples, 400);
  EXPECT_EQ(plan.value.request.seed, 3u);
}

TEST(NamedPlanOptions, BadNamesAndValuesAreInvalidOptionsNamingTheOption) {
  const auto fails = [](const NamedPlanOptions& named, const std::string& expected) {
    const StatusOr<NamedPlan> plan = ApplyNamedPlanOptions(named, RequestWithCandidates(3));
    EXPECT_FALSE(plan.ok());
    EXPECT_EQ(plan.check.status, Status::kInvalidOptions);
    EXPECT_NE(plan.check.message.find(expected), std::string::npos) << plan.check.message;
  };
  NamedPlanOptions criterion;
  criterion.criterion = "e";
  fails(criterion, "criterion: 'e' is not a criterion (known: a, d)");
  NamedPlanOptions robot;
  robot.robot = "kuka";
  fails(robot, "robot: 'kuka' is not a built-in robot (known: " + RobotNames() + ")");
  NamedPlanOptions samples;
  samples.samples = 0;
  fails(samples, "samples: must be >= 1");
  NamedPlanOptions count;
  count.count = 0;
  fails(count, "count must be >= 1");
  NamedPlanOptions guard;
  guard.guard_rounds = -1;
  fails(guard, "guard_rounds must be >= 0");
}

}  // namespace
}  // namespace axzb
