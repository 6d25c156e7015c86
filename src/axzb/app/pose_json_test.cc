#include "axzb/app/pose_json.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "axzb/app/text_files.h"
#include "axzb/calibration/labelled.h"
#include "axzb/simulation/cell.h"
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

// ------------------------------------------------------ labelled input ---

// ValidDoc with labels: pairs alternate between (tag_0, cam_0) and (tag_1, cam_0),
// the last pair unlabelled (X, Z).
json LabelledDoc() {
  json doc = ValidDoc(6);
  for (size_t m = 0; m + 1 < doc["pairs"].size(); ++m) {
    doc["pairs"][m]["x"] = m % 2 ? "tag_1" : "tag_0";
    doc["pairs"][m]["z"] = "cam_0";
  }
  return doc;
}

std::string PoseInputError(const json& doc) {
  const StatusOr<PoseInput> p = ParsePoseInputJson(doc.dump());
  EXPECT_FALSE(p.ok());
  EXPECT_EQ(p.check.message.find('\n'), std::string::npos) << p.check.message;
  return p.check.message;
}

TEST(LabelledJson, WithoutLabelsItIsTheProblemOfParseProblemJson) {
  json doc = ValidDoc();
  doc["noise"] = {{"A", {{"rotation_deg", 0.29}, {"translation", 0.58}}}};
  const StatusOr<PoseInput> p = ParsePoseInputJson(doc.dump());
  ASSERT_TRUE(p.ok()) << p.check.message;
  ASSERT_TRUE(std::holds_alternative<Problem>(p.value));
  const Problem& problem = std::get<Problem>(p.value);
  const StatusOr<Problem> q = ParseProblemJson(doc.dump());
  ASSERT_EQ(problem.pairs.size(), q.value.pairs.size());
  EXPECT_EQ(problem.pairs[2].A.ToMatrix(), q.value.pairs[2].A.ToMatrix());
  EXPECT_EQ(problem.noise->A.translation, 0.58);
  // The errors are ParseProblemJson's.
  doc["pairs"][1]["B"][3][0] = 0.5;
  EXPECT_EQ(PoseInputError(doc), ErrorOf(doc.dump()));
  // Per-label noise without labels is an error, not ignored.
  doc = ValidDoc();
  doc["noise"] = {{"per_label", {{"X", {{"A", {{"rotation_deg", 1}, {"translation", 1}}}}}}}};
  EXPECT_NE(PoseInputError(doc).find("noise.per_label: per-label noise needs labelled pairs"), std::string::npos);
}

TEST(LabelledJson, ReadsLabelsInOrderOfFirstUseAndPerLabelNoise) {
  json doc = LabelledDoc();
  doc["noise"] = {{"A", {{"rotation_deg", 0.1}, {"translation", 1.0}}},
                  {"per_label", {{"cam_0", {{"A", {{"rotation_deg", 0.2}, {"translation", 2.0}}}}},
                                 {"tag_1", {{"B", {{"rotation_deg", 0.3}, {"translation", 3.0}}}}}}}};
  const StatusOr<PoseInput> p = ParsePoseInputJson(doc.dump());
  ASSERT_TRUE(p.ok()) << p.check.message;
  ASSERT_TRUE(std::holds_alternative<LabelledProblem>(p.value));
  const LabelledProblem& l = std::get<LabelledProblem>(p.value);
  EXPECT_EQ(l.x_labels, (std::vector<std::string>{"tag_0", "tag_1", "X"}));
  EXPECT_EQ(l.z_labels, (std::vector<std::string>{"cam_0", "Z"}));
  ASSERT_EQ(l.pairs.size(), 6u);
  EXPECT_EQ(l.pairs[1].x, 1);
  EXPECT_EQ(l.pairs[5].x, 2);
  EXPECT_EQ(l.pairs[5].z, 1);
  ASSERT_TRUE(l.noise.has_value());
  EXPECT_EQ(l.noise->A.translation, 1.0);
  EXPECT_EQ(l.per_label.at("cam_0").A->translation, 2.0);
  EXPECT_FALSE(l.per_label.at("cam_0").B.has_value());
  EXPECT_EQ(NoiseOfPair(l, 1)->B.translation, 3.0);
  EXPECT_TRUE(CheckLabelledProblem(l).ok());
}

TEST(LabelledJson, BadLabelsNameThePlace) {
  json doc = LabelledDoc();
  doc["pairs"][3]["x"] = "";
  EXPECT_EQ(PoseInputError(doc), "pairs[3].x: must be a non-empty string (the label of the pair's X)");
  doc = LabelledDoc();
  doc["pairs"][2]["z"] = 7;
  EXPECT_EQ(PoseInputError(doc),
            "pairs[2].z: must be a non-empty string (the label of the pair's Z), got number");
  // A label used on one side and then the other names both places.
  doc = LabelledDoc();
  doc["pairs"][4]["z"] = "tag_1";
  EXPECT_EQ(PoseInputError(doc),
            "pairs[4].z: 'tag_1' is the X of pairs[1] (pairs[1].x); a label names one unknown, an X or a Z");
  doc = LabelledDoc();
  doc["pairs"][3]["x"] = "cam_0";
  EXPECT_NE(PoseInputError(doc).find("pairs[3].x: 'cam_0' is the Z of pairs[0]"), std::string::npos);
  // Per-label noise for no label, or with a key that is no side.
  doc = LabelledDoc();
  doc["noise"] = {{"per_label", {{"cam_9", {{"A", {{"rotation_deg", 1}, {"translation", 1}}}}}}}};
  EXPECT_EQ(PoseInputError(doc), "noise.per_label.cam_9: not the label of any pair");
  doc["noise"] = {{"per_label", {{"cam_0", {{"a", {{"rotation_deg", 1}, {"translation", 1}}}}}}}};
  EXPECT_EQ(PoseInputError(doc), "noise.per_label.cam_0: unknown key 'a' (known: A, B)");
  doc["noise"] = {{"per_label", {{"cam_0", {{"B", {{"rotation_deg", -1}, {"translation", 1}}}}}}}};
  EXPECT_EQ(PoseInputError(doc), "noise.per_label.cam_0.B.rotation_deg: must be a finite number >= 0");
  doc["noise"] = {{"per_label", 3}};
  EXPECT_NE(PoseInputError(doc).find("noise.per_label: must be an object"), std::string::npos);
  // The pose errors are the same as without labels.
  doc = LabelledDoc();
  doc["pairs"][2]["A"][0][0] = "x";
  EXPECT_EQ(PoseInputError(doc), "pairs[2].A[0][0]: must be a number, got string");
}

TEST(LabelPairs, CountsMustMatch) {
  const Simulation sim = testing::PaperData(3, NoiseCase::kNone);
  EXPECT_EQ(LabelPairs(sim.problem.pairs, {"a", "b"}, {}).check.message,
            "x has 2 labels for 3 pairs (one per pair)");
  const StatusOr<LabelledProblem> z_only = LabelPairs(sim.problem.pairs, {}, {"c0", "c1", "c0"});
  ASSERT_TRUE(z_only.ok());
  EXPECT_EQ(z_only.value.x_labels, (std::vector<std::string>{"X"}));
  EXPECT_EQ(z_only.value.z_labels, (std::vector<std::string>{"c0", "c1"}));
}

TEST(LabelledJson, TheOutputKeysEveryUnknownByLabel) {
  // A small cell, calibrated, written, and read back.
  CellOptions cell_options;
  cell_options.num_cameras = 2;
  cell_options.num_targets = 2;
  cell_options.num_stations = 15;
  const CellSimulation cell = SimulateCell(cell_options);
  const json sim = json::parse(CellSimulationToJson(cell, cell_options, 1000.0, "mm"));
  EXPECT_EQ(sim["units"], "mm");
  EXPECT_EQ(sim["pairs"].size(), cell.problem.pairs.size());
  EXPECT_EQ(sim["pairs"][0]["x"], cell.problem.x_labels[cell.problem.pairs[0].x]);
  EXPECT_NEAR(sim["truth"]["Z"]["cam_1"][0][3].get<double>(), 1000.0 * cell.Z_true[1].translation.x(), 1e-9);
  const StatusOr<PoseInput> read = ParsePoseInputJson(sim.dump());
  ASSERT_TRUE(read.ok()) << read.check.message;
  const LabelledProblem& problem = std::get<LabelledProblem>(read.value);
  const LabelledCalibrationReport report = CalibrateLabelled(problem);
  ASSERT_TRUE(report.ok()) << report.message;
  const json out = json::parse(LabelledReportToJson(report, problem));
  EXPECT_EQ(out["method"], "ml");
  EXPECT_EQ(out["status"], "ok");
  for (const char* side : {"X", "Z"}) {
    ASSERT_EQ(out[side].size(), 2u);
    ASSERT_EQ(out["uncertainty"][side].size(), 2u);
    for (const auto& [label, matrix] : out[side].items()) {
      EXPECT_EQ(matrix[3], json({0, 0, 0, 1}));
      EXPECT_GT(out["uncertainty"][side][label]["rotation_deg"].get<double>(), 0.0);
      EXPECT_GT(out["uncertainty"][side][label]["translation"].get<double>(), 0.0);
    }
  }
  ASSERT_EQ(out["uncertainty"]["covariance"].size(), 24u);
  ASSERT_EQ(out["uncertainty"]["covariance_blocks"].size(), 4u);
  EXPECT_EQ(out["uncertainty"]["covariance_blocks"][0], json({"X", problem.x_labels[0]}));
  EXPECT_EQ(out["uncertainty"]["covariance_blocks"][3], json({"Z", problem.z_labels[1]}));
  // The block of an unknown in the covariance gives its levels.
  const double c00 = out["uncertainty"]["covariance"][6][6].get<double>() +
                     out["uncertainty"]["covariance"][7][7].get<double>() +
                     out["uncertainty"]["covariance"][8][8].get<double>();
  EXPECT_NEAR(std::sqrt(c00) * kDegPerRad,
              out["uncertainty"]["X"][problem.x_labels[1]]["rotation_deg"].get<double>(), 1e-9);
  EXPECT_EQ(out["residuals"]["pairs"].size(), problem.pairs.size());
  EXPECT_EQ(out["graph"]["components"].size(), 1u);
  int measurements = 0;
  for (const json& e : out["graph"]["edges"]) measurements += e["measurements"].get<int>();
  EXPECT_EQ(measurements, static_cast<int>(problem.pairs.size()));
  // Partial pooling (the default): the spreads and every pair's own unknowns.
  EXPECT_EQ(out["pooling"]["rigid_cell"], false);
  EXPECT_EQ(out["pooling"]["rotation_deg"].get<double>(), report.pooling_rotation_deg);
  ASSERT_EQ(out["pooling"]["pairs"].size(), out["graph"]["edges"].size());
  ASSERT_EQ(report.pair_unknowns.size(), out["graph"]["edges"].size());
  const json& own = out["pooling"]["pairs"][1];
  EXPECT_EQ(own["x"], problem.x_labels[report.pair_unknowns[1].x]);
  EXPECT_EQ(own["z"], problem.z_labels[report.pair_unknowns[1].z]);
  EXPECT_NEAR(own["Z"][2][3].get<double>(), report.pair_unknowns[1].Z.translation.z(), 1e-12);
  EXPECT_GT(own["uncertainty"]["X"]["rotation_deg"].get<double>(), 0.0);
  EXPECT_TRUE(out["warnings"].is_array());
  // The strict model: rigid_cell, no own unknowns.
  CalibrateOptions rigid;
  rigid.rigid_cell = true;
  const LabelledCalibrationReport strict = CalibrateLabelled(problem, rigid);
  ASSERT_TRUE(strict.ok()) << strict.message;
  const json out_strict = json::parse(LabelledReportToJson(strict, problem));
  EXPECT_EQ(out_strict["pooling"], json({{"rigid_cell", true}, {"rotation_deg", 0.0}, {"translation", 0.0}}));
}

}  // namespace
}  // namespace axzb
