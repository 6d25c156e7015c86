#include "axzb/candidates/plan_request.h"

#include <gtest/gtest.h>

#include "axzb/simulation/simulator.h"
#include "test_util.h"

namespace axzb {
namespace {

PlanRequest PaperRequest() {
  const Simulation sim = testing::PaperData(40, NoiseCase::kOnBoth, 3);
  PlanRequest request;
  request.X = sim.X_true;
  request.Z = sim.Z_true;
  request.noise = *sim.problem.noise;
  for (const PosePair& p : sim.problem.pairs) request.candidates.push_back(p.B);
  return request;
}

TEST(PlanFromRequest, ChoosesAmongTheGivenCandidates) {
  const PlanRequest request = PaperRequest();
  PlanOptions options;
  options.count = 6;
  const StatusOr<PlanOutcome> outcome = PlanFromRequest(request, options);
  ASSERT_TRUE(outcome.ok()) << outcome.check.message;
  EXPECT_EQ(outcome.value.usable, 40);
  EXPECT_TRUE(outcome.value.joints.empty());
  ASSERT_EQ(outcome.value.plan.stations.size(), 6u);
  for (const PlannedStation& s : outcome.value.plan.stations) {
    ASSERT_GE(s.index, 0);
    ASSERT_LT(s.index, 40);
    EXPECT_TRUE(s.base_from_flange.translation.isApprox(request.candidates[s.index].translation));
  }
}

TEST(PlanFromRequest, SamplesARobotsJointSpaceWhenThereAreNoCandidates) {
  PlanRequest request = PaperRequest();
  request.candidates.clear();
  request.robot = Puma560();
  request.samples = 300;
  PlanOptions options;
  options.count = 5;  // of the robot's samples
  const StatusOr<PlanOutcome> outcome = PlanFromRequest(request, options);
  ASSERT_TRUE(outcome.ok()) << outcome.check.message;
  EXPECT_EQ(outcome.value.candidates.size(), 300u);
  EXPECT_EQ(outcome.value.joints.size(), 300u);
  EXPECT_EQ(outcome.value.plan.stations.size(), 5u);
}

TEST(PlanFromRequest, FewerCandidatesThanStationsAndBadSamplesAreErrors) {
  PlanRequest request = PaperRequest();
  PlanOptions options;
  options.count = 41;
  const StatusOr<PlanOutcome> few = PlanFromRequest(request, options);
  EXPECT_FALSE(few.ok());
  EXPECT_EQ(few.check.message, "candidates: only 40 of 40 candidates, fewer than the 41 stations asked for");
  request.candidates.clear();
  request.robot = Puma560();
  request.samples = 0;
  options.count = 5;
  const StatusOr<PlanOutcome> none = PlanFromRequest(request, options);
  EXPECT_EQ(none.check.status, Status::kInvalidOptions);
}

}  // namespace
}  // namespace axzb
