#include "axzb/app/calibration_file.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "axzb/app/check_json.h"
#include "axzb/app/pose_json.h"
#include "axzb/simulation/simulator.h"
#include "test_util.h"

namespace axzb {
namespace {

using nlohmann::json;

Simulation CalibrationData(int n, uint64_t seed) { return testing::PaperData(n, NoiseCase::kOnBoth, seed); }

// update's output is a calibration file that check and update read back.
TEST(CalibrationFile, UpdatesOutputReadsBack) {
  StatusOr<IncrementalCalibration> state = IncrementalCalibration::Start(CalibrationData(15, 3).problem);
  ASSERT_TRUE(state.ok()) << state.check.message;
  const std::string text = IncrementalToJson(state.value, 15);
  const StatusOr<CalibrationFile> file = ParseCalibrationJson(text, "cal.json");
  ASSERT_TRUE(file.ok()) << file.check.message;
  EXPECT_LT((file.value.X.ToMatrix() - state.value.X().ToMatrix()).norm(), 1e-12);
  ASSERT_TRUE(file.value.noise.has_value());
  EXPECT_DOUBLE_EQ(file.value.noise->A.translation, state.value.noise().A.translation);
  ASSERT_TRUE(file.value.covariance.has_value());
  const StatusOr<UpdateInput> input =
      ParseUpdateInput(text, "cal.json", SimulationToJson(CalibrationData(4, 5), SimulationOptions()), "new.json");
  ASSERT_TRUE(input.ok()) << input.check.message;
  EXPECT_EQ(input.value.pairs.size(), 4u);
}

TEST(CalibrationFile, ErrorsNameTheFileAndTheKey) {
  json doc = json::parse(IncrementalToJson(IncrementalCalibration::Start(CalibrationData(10, 4).problem).value, 10));
  const auto update_fails = [](const json& d, const std::string& expected) {
    const StatusOr<UpdateInput> input = ParseUpdateInput(d.dump(), "cal.json", "{\"pairs\": []}", "new.json");
    EXPECT_FALSE(input.ok());
    EXPECT_NE(input.check.message.find(expected), std::string::npos) << input.check.message;
  };
  json no_covariance = doc;
  no_covariance["uncertainty"].erase("covariance");
  update_fails(no_covariance, "cal.json: uncertainty.covariance: missing");
  json no_noise = doc;
  no_noise.erase("noise");
  update_fails(no_noise, "cal.json: noise: missing");
  json bad_row = doc;
  bad_row["uncertainty"]["covariance"][3] = json::array({1, 2});
  update_fails(bad_row, "cal.json: uncertainty.covariance[3]: must have 12 numbers");
  update_fails(json::array(), "cal.json: the top level must be a JSON object");
  const StatusOr<UpdateInput> bad_data = ParseUpdateInput(doc.dump(), "cal.json", "{\"pairs\": 3}", "new.json");
  EXPECT_NE(bad_data.check.message.find("new.json: input: missing \"pairs\""), std::string::npos)
      << bad_data.check.message;
}

// check's input: DATA's noise model wins, else the calibration's; the unit
// is the calibration's, else DATA's; no covariance is a warning.
TEST(CheckInput, TheNoiseModelTheUnitAndTheWarning) {
  json calibration = json::parse(IncrementalToJson(IncrementalCalibration::Start(CalibrationData(10, 6).problem).value, 10));
  json data = json::parse(SimulationToJson(CalibrationData(5, 7), SimulationOptions()));
  DriftOptions options;
  options.alpha = 0.05;
  StatusOr<CheckInput> input = ParseCheckInput(calibration.dump(), "cal.json", data.dump(), "new.json", options);
  ASSERT_TRUE(input.ok()) << input.check.message;
  EXPECT_EQ(input.value.pairs.size(), 5u);
  EXPECT_DOUBLE_EQ(input.value.options.alpha, 0.05);
  EXPECT_EQ(input.value.options.length_unit, "mm");  // DATA's "units"
  EXPECT_TRUE(input.value.warnings.empty());
  data["noise"]["A"]["translation"] = 9.0;
  input = ParseCheckInput(calibration.dump(), "cal.json", data.dump(), "new.json");
  EXPECT_DOUBLE_EQ(input.value.calibration.noise.A.translation, 9.0);
  data.erase("noise");
  calibration["units"] = "m";
  calibration["uncertainty"].erase("covariance");
  input = ParseCheckInput(calibration.dump(), "cal.json", data.dump(), "new.json");
  ASSERT_TRUE(input.ok()) << input.check.message;
  EXPECT_DOUBLE_EQ(input.value.calibration.noise.A.translation,
                   json::parse(calibration.dump())["noise"]["A"]["translation"].get<double>());
  EXPECT_EQ(input.value.options.length_unit, "m");
  ASSERT_EQ(input.value.warnings.size(), 1u);
  EXPECT_EQ(input.value.warnings[0], "cal.json has no uncertainty.covariance; the calibration is taken as exact");
  calibration.erase("noise");
  input = ParseCheckInput(calibration.dump(), "cal.json", data.dump(), "new.json");
  EXPECT_EQ(input.check.message, "new.json: noise: missing, and cal.json has none (the check needs the noise model)");
}

}  // namespace
}  // namespace axzb
