#include "axzb/app/pose_json.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "axzb/app/text_files.h"
#include "axzb/core/matrices.h"
#include "axzb/core/so3.h"
#include "test_util.h"

namespace axzb {
namespace {

using nlohmann::json;

json Matrix(const Rigid3& t) {
  json rows = json::array();
  const Eigen::Matrix4d m = t.ToMatrix();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

json ValidDoc(int n = 4) {
  const Simulation sim = testing::PaperData(n, NoiseCase::kOnBoth);
  json doc;
  doc["pairs"] = json::array();
  for (const PosePair& p : sim.problem.pairs) doc["pairs"].push_back({{"A", Matrix(p.A)}, {"B", Matrix(p.B)}});
  return doc;
}

std::string ErrorOf(const std::string& text) {
  const StatusOr<Problem> p = ParseProblemJson(text);
  EXPECT_FALSE(p.ok());
  EXPECT_EQ(p.check.message.find('\n'), std::string::npos) << "message must be one line";
  return p.check.message;
}

TEST(JsonIo, ParsesPairsAndNoiseAndIgnoresUnknownKeys) {
  json doc = ValidDoc();
  doc["noise"] = {{"A", {{"rotation_deg", 0.29}, {"translation", 0.58}}},
                  {"B", {{"rotation_deg", 0.0}, {"translation", 0.0}}}};
  doc["truth"] = {{"X", Matrix(PaperX())}};
  doc["units"] = "mm";
  const StatusOr<Problem> p = ParseProblemJson(doc.dump());
  ASSERT_TRUE(p.ok()) << p.check.message;
  EXPECT_EQ(p.value.pairs.size(), 4u);
  ASSERT_TRUE(p.value.noise.has_value());
  EXPECT_NEAR(p.value.noise->A.rotation_rad, 0.29 * kRadPerDeg, 1e-15);
  EXPECT_EQ(p.value.noise->A.translation, 0.58);
  EXPECT_EQ(p.value.noise->B.rotation_rad, 0.0);
}

TEST(JsonIo, NoNoiseKeyMeansNoModel) {
  const StatusOr<Problem> p = ParseProblemJson(ValidDoc().dump());
  ASSERT_TRUE(p.ok());
  EXPECT_FALSE(p.value.noise.has_value());
}

TEST(JsonIo, MalformedJson) {
  EXPECT_NE(ErrorOf("{\"pairs\": [").find("malformed JSON"), std::string::npos);
  EXPECT_NE(ErrorOf("").find("malformed JSON"), std::string::npos);
}

TEST(JsonIo, WrongTopLevel) {
  EXPECT_NE(ErrorOf("[1, 2]").find("top level"), std::string::npos);
  EXPECT_NE(ErrorOf("{\"pears\": []}").find("missing \"pairs\""), std::string::npos);
}

TEST(JsonIo, WrongShapesNameThePlace) {
  json doc = ValidDoc();
  doc["pairs"][2]["A"].erase(3);
  EXPECT_NE(ErrorOf(doc.dump()).find("pairs[2].A: must be a 4x4"), std::string::npos);
  doc = ValidDoc();
  doc["pairs"][1]["B"][2] = {1, 2, 3};
  EXPECT_NE(ErrorOf(doc.dump()).find("pairs[1].B: must be a 4x4 array of numbers (row-major, [[r11, r12, r13, t1], ...]), row 2 has 3 entries"),
            std::string::npos);
  doc = ValidDoc();
  doc["pairs"][0]["A"][1][3] = "12";
  EXPECT_NE(ErrorOf(doc.dump()).find("pairs[0].A[1][3]: must be a number"), std::string::npos);
  doc = ValidDoc();
  doc["pairs"][3].erase("B");
  EXPECT_NE(ErrorOf(doc.dump()).find("pairs[3]: missing \"B\""), std::string::npos);
  doc = ValidDoc();
  doc["pairs"][1] = 5;
  EXPECT_NE(ErrorOf(doc.dump()).find("pairs[1]: must be an object"), std::string::npos);
}

TEST(JsonIo, NonFiniteNumbers) {
  json doc = ValidDoc();
  std::string text = doc.dump();
  // JSON has no NaN; an overflowing literal is the way a non-finite number
  // arrives. Replace pair 1's first B translation.
  doc["pairs"][1]["B"][0][3] = 12345.678;
  text = doc.dump();
  const std::string needle = "12345.678";
  text.replace(text.find(needle), needle.size(), "1e999");
  const std::string message = ErrorOf(text);
  EXPECT_TRUE(message.find("pairs[1].B") != std::string::npos ||
              message.find("malformed JSON") != std::string::npos)
      << message;
}

TEST(JsonIo, BadBottomRowAndNonRotation) {
  json doc = ValidDoc();
  doc["pairs"][2]["B"][3] = {0, 0, 1, 1};
  EXPECT_NE(ErrorOf(doc.dump()).find("pairs[2].B: bottom row"), std::string::npos);
  doc = ValidDoc();
  doc["pairs"][0]["A"][0][0] = 3.0;
  EXPECT_NE(ErrorOf(doc.dump()).find("pairs[0].A: rotation block is not a rotation"), std::string::npos);
}

TEST(JsonIo, BadNoise) {
  json doc = ValidDoc();
  doc["noise"] = {{"A", {{"rotation_deg", -1.0}, {"translation", 0.5}}}};
  EXPECT_NE(ErrorOf(doc.dump()).find("noise.A.rotation_deg"), std::string::npos);
  doc["noise"] = {{"B", {{"rotation_deg", 0.1}}}};
  EXPECT_NE(ErrorOf(doc.dump()).find("noise.B.translation: missing"), std::string::npos);
  doc["noise"] = "loud";
  EXPECT_NE(ErrorOf(doc.dump()).find("noise: must be an object"), std::string::npos);
}

TEST(JsonIo, SimulationRoundTripsThroughTheInputFormat) {
  SimulationOptions o;
  o.num_stations = 6;
  const Simulation sim = Simulate(o);
  const std::string text = SimulationToJson(sim, o, 1e-3, "m");
  const StatusOr<Problem> p = ParseProblemJson(text);
  ASSERT_TRUE(p.ok()) << p.check.message;
  ASSERT_EQ(p.value.pairs.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_LT((p.value.pairs[i].A.translation - 1e-3 * sim.problem.pairs[i].A.translation).norm(), 1e-15);
    EXPECT_EQ(p.value.pairs[i].B.rotation, sim.problem.pairs[i].B.rotation);
  }
  const json doc = json::parse(text);
  EXPECT_EQ(doc["units"], "m");
  EXPECT_NEAR(doc["truth"]["Z"][2][3].get<double>(), -0.962841, 1e-12);
  EXPECT_NEAR(doc["noise"]["A"]["translation"].get<double>(), 1e-3 / std::sqrt(3.0), 1e-15);
}

TEST(JsonIo, ReadMissingFileSaysSo) {
  const StatusOr<std::string> t = ReadTextFile("/nonexistent/dir/in.json");
  EXPECT_FALSE(t.ok());
  EXPECT_NE(t.check.message.find("cannot read '/nonexistent/dir/in.json'"), std::string::npos);
}

// The messages are the JSON reader's: the same bad pair reads alike either way.
TEST(ProblemFromMatrices, NamesTheBadPairAsTheJsonReaderDoes) {
  Matrix4dList A = {PaperZ().ToMatrix(), PaperZ().ToMatrix()};
  Matrix4dList B = A;
  B[1](3, 0) = 0.5;
  const StatusOr<Problem> p = ProblemFromMatrices(A, B);
  ASSERT_FALSE(p.ok());
  const std::string json = "{\"pairs\": [{\"A\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], "
                           "\"B\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}, "
                           "{\"A\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], "
                           "\"B\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0.5,0,0,1]]}]}";
  const StatusOr<Problem> j = ParseProblemJson(json);
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(p.check.message, j.check.message);
  EXPECT_NE(p.check.message.find("pairs[1].B"), std::string::npos) << p.check.message;
}

TEST(ParseNoiseJson, GivesTheReadersMessages) {
  const StatusOr<NoiseModel> ok = ParseNoiseJson("{\"A\": {\"rotation_deg\": 0.5, \"translation\": 1}}");
  ASSERT_TRUE(ok.ok()) << ok.check.message;
  EXPECT_NEAR(ok.value.A.rotation_rad, 0.5 * kRadPerDeg, 1e-15);
  EXPECT_EQ(ok.value.B.translation, 0.0);
  EXPECT_EQ(ParseNoiseJson("{\"A\": {\"rotation_deg\": -1, \"translation\": 1}}").check.message,
            "noise.A.rotation_deg: must be a finite number >= 0");
  EXPECT_FALSE(ParseNoiseJson("[1]").ok());
}

}  // namespace
}  // namespace axzb
