#include "axzb/simulation/outliers.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace axzb {
namespace {

TEST(SimulateWithOutliers, FlagsTheFractionAndKeepsTheRestAsSimulated) {
  SimulationOptions options;
  options.num_stations = 20;
  OutlierOptions outliers;
  outliers.fraction = 0.2;
  const StatusOr<SimulationWithOutliers> sim = SimulateWithOutliers(options, outliers);
  ASSERT_TRUE(sim.ok()) << sim.check.message;
  ASSERT_EQ(sim.value.is_outlier.size(), 20u);
  EXPECT_EQ(std::count(sim.value.is_outlier.begin(), sim.value.is_outlier.end(), true), 4);
  const Simulation clean = Simulate(options);
  for (size_t i = 0; i < 20; ++i) {
    const PosePair& p = sim.value.simulation.problem.pairs[i];
    const bool same = p.A.translation == clean.problem.pairs[i].A.translation &&
                      p.B.translation == clean.problem.pairs[i].B.translation &&
                      p.A.rotation == clean.problem.pairs[i].A.rotation &&
                      p.B.rotation == clean.problem.pairs[i].B.rotation;
    EXPECT_EQ(same, !sim.value.is_outlier[i]) << "pair " << i;
  }
}

TEST(SimulateWithOutliers, NoneWithoutAFractionAndBadOptionsAreInvalid) {
  SimulationOptions options;
  OutlierOptions outliers;
  outliers.fraction = 0.0;
  const StatusOr<SimulationWithOutliers> none = SimulateWithOutliers(options, outliers);
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none.value.is_outlier.empty());
  outliers.fraction = 1.5;
  const StatusOr<SimulationWithOutliers> bad = SimulateWithOutliers(options, outliers);
  EXPECT_EQ(bad.check.status, Status::kInvalidOptions);
  EXPECT_NE(bad.check.message.find("outliers: the fraction must be in [0, 1]"), std::string::npos);
  outliers.fraction = 0.1;
  options.num_stations = 0;
  EXPECT_EQ(SimulateWithOutliers(options, outliers).check.status, Status::kInvalidOptions);
}

}  // namespace
}  // namespace axzb
